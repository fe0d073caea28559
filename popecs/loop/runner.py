"""Running a configured game for people: a real-time window loop, or a headless run of N frames.

Both share one renderer and camera; the window samples the keyboard (and a
gamepad) once per fixed step, handles Pop's frame-level commands (pause,
restart, zoom, fullscreen, screenshot, quit) and shows a HUD. Headless
runs advance exactly 1/fps of game time per frame, so the same seed and
flags give the same result, and can record (GIF, WebP, APNG, PNG frames) or
take a screenshot (PNG, JPEG, WebP). The HUD's FPS is measured, never
nominal; long headless runs show a progress bar on a terminal.
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any
from collections.abc import Callable

from popecs.accel import compile_notice
from popecs.audio.run import finish_sound, start_sound

if TYPE_CHECKING:
    from popecs.config.game import ConfiguredGame
    from popecs.input.sources import InputSource
    from popecs.render.context import GlfwWindow, Surface
    from popecs.render.world_renderer import WorldRenderer

log = logging.getLogger(__name__)


@dataclass
class RunOptions:
    """What a run should do (the command-line flags of a game)."""

    headless: bool | None = None      # None: a window when a display exists
    frames: int | None = None         # stop after this many frames (headless default 600)
    seconds: float | None = None      # window runs: stop after this much real time
    fps: float = 60.0                 # frames per second of game time in headless runs
    size: tuple[int, int] = (1280, 720)
    record: str | None = None         # .gif / .webp / .png (APNG) path, or a folder ending in "/"
    record_every: int = 2             # keep every k-th frame in the recording
    record_scale: float = 1.0         # recording size relative to the window or image
    screenshot: str | None = None     # image of the last frame (.png, .jpg, .webp)
    profile: bool = False             # per-system timing overlay
    vsync: bool = True
    progress: bool | None = None      # headless progress bar on stderr (None: when a terminal, not --quiet)
    clock: Callable[[], float] = time.perf_counter  # real time, for the measured FPS
    mute: bool = False                # start with the sound off (the mute action turns it on)
    record_audio: str | None = None   # write the mixed sound, step-aligned, to this .wav file


#: frames over which the HUD's FPS is measured
FPS_WINDOW = 30


class FrameRate:
    """Frames per real second over the last ``window`` frames, measured with ``clock``."""

    def __init__(self, clock: Callable[[], float] = time.perf_counter, window: int = FPS_WINDOW) -> None:
        from collections import deque

        self.clock = clock
        self.stamps: deque[float] = deque([clock()], maxlen=window + 1)

    def tick(self) -> None:
        """One more frame finished now."""
        self.stamps.append(self.clock())

    @property
    def fps(self) -> float | None:
        """The measured rate, or None before the first frame finished."""
        if len(self.stamps) < 2:
            return None
        return (len(self.stamps) - 1) / max(1e-9, self.stamps[-1] - self.stamps[0])


def hud_update(game: ConfiguredGame, renderer: WorldRenderer, fps: float | None, profile: bool) -> None:
    """Put the game's status (score, health, ... as its [hud] says), FPS and messages on the HUD."""
    status = game.status()
    hud_cfg = game.config.hud
    parts = []
    for key in hud_cfg["fields"]:  # bounded by the HUD's configured fields
        value = status.get(key)
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        parts.append(f"{key.capitalize()} {value}")
    w, h = renderer.surface.size
    hud = renderer.hud
    status_text = "   ".join(parts)
    hud.set_text("status", status_text, (14, 10))
    if hud_cfg["show_fps"]:
        rate = f"{fps:5.1f}" if fps is not None else "  --"
        fps_text = f"{rate} FPS  {renderer.stats.draw_calls} draws"
        status_w, status_h = hud.text_size(status_text)
        y = 10 if 14 + status_w + 24 + hud.text_size(fps_text, 16)[0] <= w - 14 else 10 + status_h + 4
        hud.set_text("fps", fps_text, (w - 14, y), anchor="rt", size=16)  # below the status when both don't fit
    message = game.message or ("Paused - press P" if game.paused else "")
    renderer.hud.set_text("message", message, (w // 2, h // 2), anchor="mm", size=36,
                          color=(255, 240, 200, 255))
    renderer.hud.set_timings(game.profiler.medians() if profile or hud_cfg["show_profile"] else None, (14, 44))


def make_renderer(game: ConfiguredGame, surface: Surface) -> WorldRenderer:
    """A WorldRenderer for ``game`` on ``surface``, with the camera its configuration describes."""
    from popecs.render.backdrop import Backdrop
    from popecs.render.world_renderer import ModelEntry, WorldRenderer, camera_for

    cam_cfg = game.config.camera
    camera = camera_for(game.world, surface.size, zoom=cam_cfg["zoom"], projection=cam_cfg["projection"],
                        margin=cam_cfg["margin"], anchor=cam_cfg["anchor"])
    skins: dict[str, str] = {}
    for p in game.config.prefabs.values():
        if p["sprite"] and p["sprite"]["model"]:
            skins[p["sprite"]["model"]] = p["sprite"]["skin"]
    models = [ModelEntry(m, path, skins.get(path, ""), game.animation.animation_sets[i])
              for i, (m, path) in enumerate(zip(game.models, game.prefabs.model_index, strict=True))]
    ground = game.config.game["ground"]
    bd = game.config.backdrop
    backdrop = Backdrop(game.world.border, hills=bd["hills"], clouds=bd["clouds"], seed=bd["seed"],
                        hill_color=bd["hill_color"], cloud_color=bd["cloud_color"]) \
        if bd["hills"] or bd["clouds"] else None
    renderer = WorldRenderer(surface, game.world, camera, models, background=tuple(game.config.game["background"]),
                             ground=tuple(ground) if ground is not None else None, backdrop=backdrop,
                             book=game.prefabs.sprite_book, step=game.clock.step,
                             players=md3.entries if (md3 := getattr(game, "md3", None)) else None)
    follow(game, renderer, jump=True)
    return renderer


def follow(game: ConfiguredGame, renderer: WorldRenderer, alpha: float = 1.0, jump: bool = False) -> None:
    """Track the player (plus the configured lead) with the camera, keeping the player's body in view.

    The view snaps (``jump``, or on its own after a restart or a teleport:
    see :meth:`Camera.track`) instead of moving just enough. The camera is
    sized to the surface first, so a resized window never shows one frame
    with the player out of view.
    """
    player = game.player
    if player is None or not game.config.camera["track"]:
        return
    camera = renderer.camera
    camera.resize(*renderer.surface.size)
    cols = game.world.columns
    row = game.world.row_of(player)
    pos, prev = cols.pos[row], cols.prev_pos[row]
    b = game.world.border
    delta = pos - prev
    wrapped = abs(delta[0]) > 0.5 * b.width or abs(delta[1]) > 0.5 * b.height  # as drawn: no smearing a jump
    p = pos if wrapped or alpha >= 1.0 else prev + delta * alpha
    radius = float(cols.radius[row] * cols.sprite_scale[row])
    camera.track(p + game.config.camera["lead"], subject=p, radius=radius, key=(player, game.restarts), snap=jump)


def draw_frame(game: ConfiguredGame, renderer: WorldRenderer, alpha: float, fps: float | None, profile: bool) -> None:
    """Camera, HUD and drawing for one frame, each timed into ``game.profiler`` ("camera", "hud", "render").

    The HUD shows the draw calls of the frame before; the very first frame
    is drawn once unseen first, so its HUD counts real draws too (not 0).
    """
    from popecs.tools.panel import tools_view

    record = game.profiler.record
    tools = tools_view(game, renderer)  # None unless the game runs with --tools
    t0 = time.perf_counter()
    background = game.world.resources.get("background")  # a rules module may set it: [r, g, b(, a)]
    if background is not None:
        renderer.background = tuple(float(c) for c in background) + ((1.0,) if len(background) == 3 else ())
    follow(game, renderer, alpha)
    if renderer.stats.frames == 0:
        hud_update(game, renderer, fps, profile)
        renderer.draw(alpha)
    t1 = time.perf_counter()
    hud_update(game, renderer, fps, profile)
    if tools is not None:
        tools.update_hud()
    t2 = time.perf_counter()
    renderer.draw(alpha)
    if tools is not None:
        tools.draw(alpha)
    t3 = time.perf_counter()
    record("camera", (t1 - t0) * 1000.0)
    record("hud", (t2 - t1) * 1000.0)
    record("render", (t3 - t2) * 1000.0)


def _recorder(options: RunOptions) -> Any:
    """The Recorder for ``options.record`` (every ``record_every``-th frame, at most 1800 kept)."""
    from popecs.render.capture import Recorder

    assert options.record is not None, "only called when recording"
    return Recorder(options.record, fps=options.fps / max(1, options.record_every), max_frames=1800,
                    scale=options.record_scale)


def _save_recording(recorder: Any, result: dict[str, Any], end: float, progress: bool | None = None) -> None:
    """Write the recording (lasting until ``end`` seconds) and say in ``result`` where it went."""
    result["recording"] = str(recorder.save(end=end, progress=progress))
    result["recording_seconds"] = round(recorder.duration(end), 3)
    if recorder.dropped:
        result["recording_dropped"] = recorder.dropped


def run_headless(game: ConfiguredGame, options: RunOptions,
                 on_frame: Callable[[int], None] | None = None) -> dict[str, Any]:
    """Run ``options.frames`` frames offscreen; renders only when recording or taking a screenshot.

    Frame k shows game time k*t to (k+1)*t (t: the steps of one frame), so
    a recording's frame durations add up to the game time run. The HUD's FPS is frames per real
    second, measured; a progress bar (frames, game time, fps, ETA) shows on
    stderr as ``options.progress`` says.
    """
    from popecs.loop.progress import progress

    frames = options.frames if options.frames is not None else 600
    need_pixels = bool(options.record or options.screenshot)
    renderer = recorder = None
    if need_pixels:
        from popecs.render.context import create_headless

        renderer = make_renderer(game, create_headless(*options.size))
        if options.record:
            recorder = _recorder(options)
    frame_dt = 1.0 / options.fps
    steps_per_frame = max(1, round(frame_dt / game.dt))
    frame_dt = steps_per_frame * game.dt  # the game time one frame really advances
    rate = FrameRate(options.clock)
    sound = start_sound(game, record=options.record_audio, mute=options.mute)
    bar = progress(total=frames, desc="running", unit="frame", enabled=options.progress)
    try:
        for frame in range(frames):
            if frame == 0:
                with compile_notice(log.warning):  # a cold kernel cache compiles during the first step
                    game.run_steps(steps_per_frame)
            else:
                game.run_steps(steps_per_frame)
            if on_frame is not None:
                on_frame(frame)
            last = frame == frames - 1
            grab = recorder is not None and frame % options.record_every == 0
            if renderer is not None and (last or grab):
                draw_frame(game, renderer, 1.0, rate.fps, options.profile)
                if grab and recorder is not None:
                    recorder.add(renderer.surface, at=frame * frame_dt)
            rate.tick()
            if frame % 30 == 0 or last:
                bar.set_postfix_str(f"game time {(frame + 1) * frame_dt:.1f}s", refresh=False)
            bar.update(1)
    finally:
        bar.close()
    result: dict[str, Any] = {"frames": frames}  # the same every run: no measured rates in it
    finish_sound(sound, result)
    if recorder is not None:
        _save_recording(recorder, result, end=frames * frame_dt, progress=options.progress)
    if renderer is not None and options.screenshot:
        result["screenshot"] = str(renderer.screenshot(options.screenshot))
    if renderer is not None:
        result["draw_calls"] = renderer.stats.draw_calls
        renderer.surface.release()
    return result


def run_window(game: ConfiguredGame, surface: GlfwWindow, options: RunOptions, keyboard: InputSource,
               commands: dict[str, Callable[[], None]] | None = None) -> dict[str, Any]:
    """The real-time loop: poll events, advance the fixed-step clock, track, draw, swap, until closed.

    F12 saves ``screenshot-<date>-<time>.png`` in the current folder, never
    overwriting one (a second in the same second gets ``-2``); a recording's
    frames last the real time they were shown.
    """
    from popecs.input.commands import CommandWatcher
    from popecs.input.sources import attach_camera
    from popecs.render.capture import screenshot

    renderer = make_renderer(game, surface)
    attach_camera(keyboard, renderer.camera)  # the mouse turns window pixels into world positions with it
    attach_camera(getattr(getattr(game, "input", None), "source", None), renderer.camera)
    recorder = _recorder(options) if options.record else None
    shots = Path.cwd()
    handlers = {
        "pause": lambda: setattr(game, "paused", not game.paused),
        "zoom_in": renderer.camera.zoom_in,
        "zoom_out": renderer.camera.zoom_out,
        "fullscreen": surface.toggle_fullscreen,
        "screenshot": lambda: log.warning("screenshot saved to %s", screenshot(surface, folder=shots)),
        "quit": surface.close,
    }
    sound = start_sound(game, record=options.record_audio, mute=options.mute, live=True)
    if sound is not None:
        handlers["mute"] = sound.toggle_mute_quietly
    handlers.update(commands or {})
    watcher = CommandWatcher(keyboard, handlers)
    clock = options.clock
    frames, start = 0, clock()
    last = start
    stop_at = None if options.seconds is None else last + options.seconds
    rate = FrameRate(clock)
    while not surface.should_close:
        surface.poll()
        now = clock()
        frame_dt, last = now - last, now
        watcher.poll(game.world)
        if frames == 0:
            with compile_notice(log.warning):  # a cold kernel cache compiles during the first step
                alpha = game.advance(frame_dt)
        else:
            alpha = game.advance(frame_dt)
        draw_frame(game, renderer, alpha, rate.fps, options.profile)
        if recorder is not None and frames % options.record_every == 0:
            recorder.add(surface, at=now - start)
        surface.swap()
        rate.tick()
        frames += 1
        if options.frames is not None and frames >= options.frames:
            break
        if stop_at is not None and clock() >= stop_at:
            break
    result: dict[str, Any] = {"frames": frames}
    finish_sound(sound, result)
    if options.screenshot:
        result["screenshot"] = str(renderer.screenshot(options.screenshot))
    if recorder is not None:
        _save_recording(recorder, result, end=clock() - start, progress=options.progress)
    return result
