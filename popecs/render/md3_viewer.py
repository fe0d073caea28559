"""`popecs md3 view` (a window playing a player's animations) and `popecs md3 render` (an image, headless).

PATH is a player folder (lower/upper/head.md3, animation.cfg, skins) or one
.md3 file (a weapon, an item: drawn alone, with its surfaces' own shaders as
textures). Both load first, so a bad file prints its MD3Error and exits with
code 2 before any window opens. The player is shown centred, 2 units tall,
from an orbiting perspective camera; an animation.cfg animation plays on its
own part (a ``TORSO_*`` one over idle legs, a ``LEGS_*`` one under a
standing torso, a ``BOTH_*`` one on both).

Viewer keys: Space / N next animation, P previous, Left/Right and Up/Down
orbit (or drag with the mouse), +/- or the wheel zoom, F fullscreen, F12
screenshot, Esc quit.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from popecs.render.md2_viewer import attach_orbit_mouse, orbit_matrix, parse_size

if TYPE_CHECKING:
    from popecs.render.md3_plugin import PlayerEntry
    from popecs.render.md3_renderer import MD3Mesh, MD3Renderer, PlayerMesh

PROG = "popecs md3"
BACKGROUND = (0.15, 0.15, 0.2, 1.0)
Frames = tuple[np.ndarray, np.ndarray, np.ndarray]


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``view`` and ``render`` to the ``popecs md3`` sub-parsers."""
    view = commands.add_parser("view", help="open a window that plays an MD3 player's (or model's) animations")
    _common(view)
    view.add_argument("--size", default="960x720", help="window size WxH (default 960x720)")
    view.add_argument("--max-frames", type=int, default=0, help=argparse.SUPPRESS)
    view.add_argument("--screenshot", help=argparse.SUPPRESS)
    view.set_defaults(func=run_view)

    render = commands.add_parser("render", help="render an MD3 player (or model) to an image, headless")
    _common(render)
    render.add_argument("-o", "--out", "--output", dest="output", required=True,
                        help="the image to write: .png, .jpg or .webp")
    render.add_argument("--frame", type=int, default=0,
                        help="frame within --anim (a player) or of the model (one .md3); default 0")
    render.add_argument("--frames", type=int, default=1,
                        help="render this many frames of the animation side by side (default 1)")
    render.add_argument("--size", default="512x512", help="image size WxH of one frame (default 512x512)")
    render.add_argument("--yaw", type=float, default=30.0, help="orbit angle in degrees (default 30)")
    render.set_defaults(func=run_render)


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("path", help="a player folder (lower/upper/head.md3 + animation.cfg) or one .md3 file")
    p.add_argument("--skin", default="default", help="a player's skin name (lower_NAME.skin; default: default)")
    p.add_argument("--weapon", help="a weapon .md3 to hold on the torso's tag_weapon")
    p.add_argument("--anim", help="animation.cfg animation to show (default: LEGS_IDLE with TORSO_STAND)")


@dataclass
class Subject:
    """What the tools draw: a player (``entry``) or one model (``model`` with its GPU ``mesh``)."""

    path: str
    entry: PlayerEntry | None = None
    model: Any = None
    skin: str = "default"

    def animation_names(self) -> list[str]:
        """A player's animation.cfg names; a model's one pseudo-animation over all its frames."""
        return list(self.entry.rig.animations.names) if self.entry is not None else ["frames"]


def load_subject(args: argparse.Namespace, command: str) -> Subject | None:
    """The player folder or model file of ``args.path``; None (the message on stderr) when it cannot be read."""
    import popecs.md3 as md3
    from popecs.render.md3_plugin import load_rig

    path = Path(args.path)
    try:
        if path.is_dir():
            return Subject(str(path), entry=load_rig(path, args.skin, args.weapon))
        return Subject(str(path), model=md3.load(path), skin=args.skin)
    except md3.MD3Error as exc:
        print(f"{PROG} {command}: {args.path}: {exc}", file=sys.stderr)
    except OSError as exc:
        print(f"{PROG} {command}: {args.path}: {exc.strerror or exc}", file=sys.stderr)
    return None


def pose_for(entry: PlayerEntry, name: str | None, seconds: float) -> tuple[Frames, Frames]:
    """(legs, torso) frame pairs showing animation ``name`` at ``seconds`` (None: standing idle)."""
    rig = entry.rig
    anims = rig.animations
    idle, stand = rig.standing()
    legs_id = torso_id = None
    if name is not None:
        part = anims[name].part
        chosen = anims.index(name)
        legs_id = chosen if part in ("legs", "both") else None
        torso_id = chosen if part in ("torso", "both") else None
    legs = anims.frames([idle if legs_id is None else legs_id], [seconds])
    torso = anims.frames([stand if torso_id is None else torso_id], [seconds])
    return legs, torso


def model_placement(model: Any, frame_a: int, frame_b: int, blend: float, yaw: float = 0.0) -> Any:
    """A lone model's placement: centred on its frame-0 box, scaled so its largest half-size is 1."""
    from popecs.render.md3_rig import PartPlacement, base_placement

    points = [np.asarray(s.positions[0]) for s in model.surfaces if np.asarray(s.positions).shape[1]]
    allp = np.concatenate(points) if points else np.zeros((1, 3))
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    scale = 1.0 / max(float((hi - lo).max()) / 2, 1e-6)
    origin, matrix = base_placement(np.zeros((1, 3)), yaw, scale, -(lo + hi) / 2)
    return PartPlacement(origin, matrix, np.array([frame_a]), np.array([frame_b]), np.array([blend], np.float32))


@dataclass
class Drawn:
    """The GPU side of a Subject."""

    renderer: MD3Renderer
    player: PlayerMesh | None = None
    mesh: MD3Mesh | None = None

    def draw(self, subject: Subject, matrix: np.ndarray, anim: str | None, seconds: float, frame: int = 0) -> str:
        """Draw the subject's pose; returns a one-line description of it."""
        if subject.entry is not None and self.player is not None:
            anims = subject.entry.rig.animations
            legs, torso = pose_for(subject.entry, anim, seconds)
            self.renderer.draw_player(self.player, matrix, np.zeros((1, 3)), 0.0, subject.entry.rig.unit_scale,
                                      legs, torso)
            return f"legs {anims.names[_showing(anims, anim, 'legs', subject)]} frame {int(legs[0][0])}, " \
                   f"torso frame {int(torso[0][0])}"
        assert self.mesh is not None, "a model subject has its mesh"
        count = max(self.mesh.num_frames, 1)
        a = (frame + int(seconds * 10)) % count
        self.renderer.draw(self.mesh, matrix, model_placement(subject.model, a, a, 0.0))
        return f"frame {a} of {count}"


def _showing(anims: Any, anim: str | None, part: str, subject: Subject) -> int:
    if anim is not None and anims[anim].part in (part, "both"):
        return int(anims.index(anim))
    assert subject.entry is not None
    return subject.entry.rig.standing()[0 if part == "legs" else 1]


def upload(renderer: MD3Renderer, subject: Subject) -> Drawn:
    """Send the subject to the GPU (a model's textures: its shaders' images, found as a player's are).

    A model that is one part of a player (``lower.md3`` beside ``lower_default.skin``) takes its images
    from that skin, as the player would: a part's own shader names are often an exporter's material names.
    """
    if subject.entry is not None:
        return Drawn(renderer, player=renderer.upload_player(subject.entry.rig, subject.entry.skin_images()))
    from popecs.md3.skins import load_skin_file
    from popecs.md3.textures import surface_textures

    path = Path(subject.path).resolve()
    skin_file = path.with_name(f"{path.stem}_{subject.skin}.skin")
    skin = load_skin_file(skin_file) if skin_file.is_file() else None
    found = surface_textures(subject.model, path, skin)
    skins: dict[str, Any] = {s.name: path for s, path in zip(subject.model.surfaces, found, strict=True)}
    return Drawn(renderer, mesh=renderer.upload(subject.model, skins))


def _check_anim(subject: Subject, anim: str | None, command: str) -> bool:
    if anim is None:
        return True
    if subject.entry is None:
        print(f"{PROG} {command}: --anim needs a player folder; {subject.path} is one model", file=sys.stderr)
        return False
    if anim not in subject.entry.rig.animations:
        names = ", ".join(subject.entry.rig.animations.names)
        print(f"{PROG} {command}: no animation {anim!r}; {subject.path} has {names}", file=sys.stderr)
        return False
    return True


# -- render --------------------------------------------------------------------
def run_render(args: argparse.Namespace) -> int:
    """Render to ``args.output``; 2 for a bad player, animation, frame, format or size, 1 when no GL context."""
    from popecs.render.capture import screenshot_problem
    from popecs.render.context import RenderContextError, SurfaceSizeError, create_headless
    from popecs.render.md3_renderer import MD3Renderer

    problem = screenshot_problem(args.output)
    if problem:
        print(f"{PROG} render: -o {args.output}: {problem}", file=sys.stderr)
        return 2
    if not Path(args.output).resolve().parent.is_dir():
        print(f"{PROG} render: -o {args.output}: folder {Path(args.output).resolve().parent} does not exist",
              file=sys.stderr)
        return 2
    if args.frames < 1 or args.frame < 0:
        print(f"{PROG} render: --frames must be >= 1 and --frame >= 0 (got {args.frames}, {args.frame})",
              file=sys.stderr)
        return 2
    subject = load_subject(args, "render")
    if subject is None or not _check_anim(subject, args.anim, "render"):
        return 2
    try:
        width, height = parse_size(args.size)
        target = create_headless(width * args.frames, height)
    except ValueError as exc:
        print(f"{PROG} render: {exc}", file=sys.stderr)
        return 2
    except SurfaceSizeError as exc:
        print(f"{PROG} render: --size {args.size} x {args.frames} frames is too large: this OpenGL allows at most "
              f"{exc.largest[0]}x{exc.largest[1]}", file=sys.stderr)
        return 2
    except RenderContextError as exc:
        print(f"{PROG} render: {exc}", file=sys.stderr)
        return 1
    drawn = upload(MD3Renderer(target.ctx), subject)
    target.clear(BACKGROUND)
    matrix = orbit_matrix(math.radians(args.yaw), 0.15, 3.2, width / height)
    lines = []
    for k in range(args.frames):  # bounded by --frames: one viewport each
        target.ctx.viewport = (k * width, 0, width, height)
        seconds = _seconds(subject, args.anim, args.frame + k * _spacing(subject, args.anim, args.frames))
        lines.append(drawn.draw(subject, matrix, args.anim, seconds, args.frame + k))
    out = target.save_image(args.output)
    target.release()
    print(f"wrote {out} ({width * args.frames}x{height}: {args.anim or 'standing'}; {'; '.join(lines)})")
    return 0


def _seconds(subject: Subject, anim: str | None, frame: float) -> float:
    """Seconds into ``anim`` that show its ``frame``-th frame (a model: frame / 10)."""
    if subject.entry is None or anim is None:
        return frame / 10.0 if subject.entry is None else 0.0
    fps = float(subject.entry.rig.animations[anim].fps)
    return frame / max(fps, 1e-9)


def _spacing(subject: Subject, anim: str | None, count: int) -> float:
    """Frames between the pictures of a strip: the animation's frames spread over ``count`` pictures."""
    if count <= 1 or subject.entry is None or anim is None:
        return 1.0
    a = subject.entry.rig.animations[anim]
    return max((a.last - a.first) / (count - 1), 0.0)


# -- view ----------------------------------------------------------------------
def run_view(args: argparse.Namespace) -> int:
    """Open the viewer window; 2 for a bad player or animation, 1 when no window can be opened."""
    import glfw

    from popecs.render.capture import screenshot, screenshot_problem
    from popecs.render.context import GlfwWindow, RenderContextError, SurfaceSizeError
    from popecs.render.hud import Hud
    from popecs.render.md2_viewer import _ViewerState
    from popecs.render.md3_renderer import MD3Renderer

    subject = load_subject(args, "view")
    if subject is None or not _check_anim(subject, args.anim, "view"):
        return 2
    if args.screenshot and screenshot_problem(args.screenshot):
        print(f"{PROG} view: --screenshot {args.screenshot}: {screenshot_problem(args.screenshot)}", file=sys.stderr)
        return 2
    try:
        width, height = parse_size(args.size)
        window = GlfwWindow(width, height, f"popecs md3 view: {Path(args.path).name}")
    except SurfaceSizeError as exc:
        print(f"{PROG} view: --size {args.size} is too large: this OpenGL allows at most "
              f"{exc.largest[0]}x{exc.largest[1]}", file=sys.stderr)
        return 2
    except (ValueError, RenderContextError) as exc:
        print(f"{PROG} view: {exc}", file=sys.stderr)
        return 1
    renderer = MD3Renderer(window.ctx)
    drawn = upload(renderer, subject)
    hud = Hud(window.ctx, renderer.stats, font_size=18)
    names = subject.animation_names()
    state = _ViewerState(names, names.index(args.anim) if args.anim else 0)
    state.distance = 3.2

    def on_key(key: int, scancode: int, action: int, mods: int) -> None:
        if action not in (glfw.PRESS, glfw.REPEAT):
            return
        actions: dict[int, Callable[[], object]] = {
            glfw.KEY_ESCAPE: window.close, glfw.KEY_SPACE: lambda: state.pick(state.current + 1),
            glfw.KEY_N: lambda: state.pick(state.current + 1), glfw.KEY_P: lambda: state.pick(state.current - 1),
            glfw.KEY_F: window.toggle_fullscreen, glfw.KEY_F12: lambda: print(f"saved {screenshot(window)}"),
            glfw.KEY_LEFT: lambda: setattr(state, "yaw", state.yaw - 0.1),
            glfw.KEY_RIGHT: lambda: setattr(state, "yaw", state.yaw + 0.1),
            glfw.KEY_UP: lambda: setattr(state, "pitch", min(state.pitch + 0.1, 1.4)),
            glfw.KEY_DOWN: lambda: setattr(state, "pitch", max(state.pitch - 0.1, -1.4)),
            glfw.KEY_EQUAL: lambda: setattr(state, "distance", state.distance / 1.1),
            glfw.KEY_MINUS: lambda: setattr(state, "distance", state.distance * 1.1),
        }
        if key in actions:
            actions[key]()

    window.key_callback = on_key
    attach_orbit_mouse(window, state)
    frames, last = 0, time.perf_counter()
    try:
        while not window.should_close:
            now = time.perf_counter()
            state.elapsed += min(now - last, 0.1)
            last = now
            w, h = window.size
            window.clear(BACKGROUND)
            renderer.stats.begin_frame()
            matrix = orbit_matrix(state.yaw, state.pitch, state.distance, w / max(h, 1))
            anim = names[state.current] if subject.entry is not None else None
            text = drawn.draw(subject, matrix, anim, state.elapsed)
            hud.set_text("anim", f"{anim or Path(args.path).name}: {text}  ({renderer.stats.draw_calls} draws)")
            hud.set_text("keys", "Space/N/P animation  arrows/drag orbit  +/- zoom  F fullscreen  F12 shot",
                         (10, h - 10), anchor="lb", size=14)
            hud.draw((w, h))
            frames += 1
            if args.max_frames and frames >= args.max_frames:
                if args.screenshot:
                    screenshot(window, args.screenshot)
                window.close()
            window.swap()
            window.poll()
    finally:
        window.release()
    return 0
