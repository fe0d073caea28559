"""Ballworld played headless through the camera's hard cases: the player is on screen in every frame.

A scripted player walks right, is teleported by the test near the hoop,
reaches it (the hoop sends it back to the start), walks left, dies and
restarts with Enter, while the camera zooms in about 10x and back out,
in a 16:9, a tall and a very wide window. Every frame the player's body
must lie in the view (by projection), a teleport or restart must land the
view where a fresh start puts it, and a few frames are read back: the
player's skin near its projected position, ground colour (never sky or
hills) in every row under the ground line.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from games.ballworld import CONFIG
from games.ballworld.rules import Hoop
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.input import ScriptedInput

pytestmark = pytest.mark.gl

ARTIFACTS = Path(os.environ.get("POPECS_ARTIFACTS", "/tmp"))
ZOOM_PRESSES = 25  # 1.1 ** 25: about 10.8x


class Script:
    """The actions the scripted player holds now (the test changes them between frames)."""

    def __init__(self) -> None:
        self.actions: set[str] = set()

    def __call__(self, world, step) -> set[str]:
        return set(self.actions)


def ballworld(script: Script) -> ConfiguredGame:
    """Ballworld from its own world.toml, driven by ``script``; bumps do no harm (the test kills the player)."""
    cfg = load_config(CONFIG)
    cfg.rules.update(bump_damage=0.0)
    return ConfiguredGame(cfg, input_source=ScriptedInput.autopilot(script))


def player_state(game: ConfiguredGame) -> tuple[np.ndarray, float]:
    """The player's position and drawn radius."""
    cols = game.world.columns
    row = game.world.row_of(game.player)
    return cols.pos[row].copy(), float(cols.radius[row] * cols.sprite_scale[row])


def assert_on_screen(game, camera, frame: str) -> None:
    """The player's body lies inside the view on both axes (or is centred on an axis too small for it)."""
    pos, radius = player_state(game)
    view = camera.view_rect()
    for axis, lo, hi in ((0, view.xmin, view.xmax), (1, view.ymin, view.ymax)):
        eps = 1e-6 * (hi - lo)
        if 2 * radius <= hi - lo:
            assert lo - eps <= pos[axis] - radius and pos[axis] + radius <= hi + eps, (
                f"{frame}: player {tuple(pos)} r={radius} leaves the view x {view.xmin:.2f}-{view.xmax:.2f} "
                f"y {view.ymin:.2f}-{view.ymax:.2f} (zoom {camera.zoom:.2f}, viewport {camera.viewport})")
        else:
            assert pos[axis] == pytest.approx(0.5 * (lo + hi)), f"{frame}: a view too small is not centred"


def fresh_start_center(game, camera) -> np.ndarray:
    """Where a freshly made camera (same zoom and window) puts the view for the game as it stands."""
    from popecs.render.world_renderer import camera_for

    cfg = game.config.camera
    fresh = camera_for(game.world, camera.viewport, zoom=camera.zoom, projection=cfg["projection"],
                       margin=cfg["margin"], anchor=cfg["anchor"])
    pos, radius = player_state(game)
    fresh.track(pos + cfg["lead"], subject=pos, radius=radius, snap=True)
    return fresh.center.copy()


def check_pixels(game, renderer, label: str) -> None:
    """Read the frame back: the player's skin near it, and only ground colour below the ground line."""
    renderer.draw(1.0)
    pixels = renderer.surface.read_pixels()[..., :3].astype(int)
    renderer.surface.save_png(ARTIFACTS / f"camera_ballworld_{label}.png")
    cam = renderer.camera
    h, w = pixels.shape[:2]
    pos, radius = player_state(game)
    x, y = cam.world_to_screen(pos).astype(int)
    half = max(3, int(radius / cam.pixel_size()))
    patch = pixels[max(0, y - half): y + half, max(0, x - half): x + half].reshape(-1, 3)
    skin = (np.abs(patch - (240, 140, 20)).max(axis=1) < 60) | (np.abs(patch - (40, 70, 150)).max(axis=1) < 50)
    assert skin.any(), f"{label}: the player's skin is not drawn near its projection ({x}, {y})"
    ground = np.array(game.config.game["ground"]) * 255
    sky = np.array(game.config.game["background"]) * 255
    line = cam.world_to_screen((0.0, game.world.border.ymin))[1]
    below = pixels[min(h, int(np.ceil(line)) + 1):]
    if len(below):
        off = np.abs(below - ground).max(axis=2) > 3
        assert not off.any(), (f"{label}: {off.sum()} pixels under the ground line (row {line:.1f} of {h}) are "
                               f"not ground, e.g. {below[off][0]}")
    assert not (np.abs(below - sky).max(axis=2) < 8).any()
    if line <= h:  # the ground line is on screen: the bottom row is ground (but where the player's feet are)
        cols = np.ones(w, bool)
        cols[max(0, x - 2 * half): x + 2 * half] = False
        bottom = np.abs(pixels[-1][cols] - ground).max(axis=1) <= 3
        assert bottom.mean() > 0.95, f"{label}: the bottom row is not ground"


@pytest.mark.parametrize("size", [(1280, 720), (600, 900), (1920, 400)], ids=["16x9", "tall", "wide"])
def test_player_is_on_screen_every_frame_through_hoop_walk_left_restart_and_zoom(size):
    from popecs.loop.runner import follow, make_renderer
    from popecs.render.context import RenderContextError, create_headless

    try:
        surface = create_headless(*size)
    except RenderContextError as exc:
        pytest.skip(f"no headless OpenGL: {exc}")
    script = Script()
    game = ballworld(script)
    renderer = make_renderer(game, surface)
    cam = renderer.camera
    frames = 0
    label = f"{size[0]}x{size[1]}"

    def frame(note: str, n: int = 1) -> None:
        nonlocal frames
        for _ in range(n):
            game.run_steps(2)  # 60 fps of 1/120 s steps
            follow(game, renderer)
            frames += 1
            assert_on_screen(game, cam, f"frame {frames} ({note}, {label})")

    def teleport(x: float, y: float) -> None:
        body = game.world.body(game.player)
        body.position = (x, y)
        body.velocity = (0.0, 0.0)
        game.world.columns.prev_pos[body.row] = body.position

    assert_on_screen(game, cam, "start")
    assert cam.view_rect().ymin <= game.world.border.ymin + 1e-9  # the ground is in view, at the bottom
    check_pixels(game, renderer, f"start_{label}")

    script.actions = {"right"}
    frame("walk right", 60)
    teleport(80.0, 0.4)                           # a teleport by the test: the view snaps there
    frame("after the test's teleport")
    assert cam.center == pytest.approx(fresh_start_center(game, cam))
    frame("walk right near the hoop", 60)
    hoop = game.world.body(next(e for e, _ in game.world.query(Hoop)))
    teleport(hoop.position.x - 1.5, hoop.position.y)  # just short of the hoop, at its height: walk in
    hoops = game.status()["hoops"]
    for _ in range(120):                          # walk into the hoop, which sends the player back
        frame("to the hoop")
        if game.status()["hoops"] > hoops:
            break
    assert game.status()["hoops"] == hoops + 1, "the player never reached the hoop"
    assert player_state(game)[0][0] == pytest.approx(2.0, abs=0.2)
    assert cam.center == pytest.approx(fresh_start_center(game, cam)), "the hoop's teleport did not snap the view"
    check_pixels(game, renderer, f"after_hoop_{label}")

    teleport(40.0, 0.4)
    script.actions = {"left"}
    frame("walk left", 240)                       # 4 s at 6/s: well across the view
    assert player_state(game)[0][0] < 20.0
    script.actions = {"left", "up"}
    frame("hop left", 60)

    script.actions = {"right"}
    for _i in range(ZOOM_PRESSES):                 # + pressed while walking: the view keeps the player and ground
        cam.zoom_in()
        frame("zooming in", 3)
    script.actions = set()
    frame("zoomed in, standing", 60)
    if cam.view_rect().height > 4 * player_state(game)[1]:  # room for the player standing: the ground shows
        assert cam.view_rect().ymin == pytest.approx(game.world.border.ymin), \
            "zoomed in, the ground is not at the bottom"
    check_pixels(game, renderer, f"zoomed_in_{label}")
    for _i in range(ZOOM_PRESSES + 12):            # - pressed: far out
        cam.zoom_out()
        frame("zooming out")
    check_pixels(game, renderer, f"zoomed_out_{label}")
    for _i in range(12):
        cam.zoom_in()
    frame("back to the default zoom")

    teleport(55.0, 0.4)
    frame("far from the start")
    game.player_health().value = 0.0              # game over ...
    frame("game over", 5)
    assert game.game_over
    restarts = game.restarts
    script.actions = {"restart"}                  # ... and Enter
    frame("restart")
    script.actions = set()
    assert game.restarts == restarts + 1
    assert player_state(game)[0][0] == pytest.approx(2.0, abs=0.2)
    assert cam.center == pytest.approx(fresh_start_center(game, cam)), "the restart did not snap the view"
    check_pixels(game, renderer, f"after_restart_{label}")
    frame("after restart", 30)
    surface.release()


def test_flying_players_head_stays_in_a_wide_short_window():
    """1920x400 shows under half the 12-high world: a player high up is tracked vertically."""
    from popecs.loop.runner import follow, make_renderer
    from popecs.render.context import RenderContextError, create_headless

    try:
        surface = create_headless(1920, 400)
    except RenderContextError as exc:
        pytest.skip(f"no headless OpenGL: {exc}")
    script = Script()
    game = ballworld(script)
    renderer = make_renderer(game, surface)
    cam = renderer.camera
    assert cam.view_rect().height < 0.5 * game.world.border.height
    body = game.world.body(game.player)
    for y in np.linspace(0.4, 11.6, 40):          # up through the whole height, then back down
        body.position = (20.0, float(y))
        game.world.columns.prev_pos[body.row] = body.position
        follow(game, renderer)
        assert_on_screen(game, cam, f"flying at y={y:.2f}")
    check_pixels(game, renderer, "flying_1920x400")
    assert cam.view_rect().ymax == pytest.approx(game.world.border.ymax)
    for y in np.linspace(11.6, 0.4, 40):
        body.position = (20.0, float(y))
        game.world.columns.prev_pos[body.row] = body.position
        follow(game, renderer)
        assert_on_screen(game, cam, f"coming down at y={y:.2f}")
    assert cam.view_rect().ymin == pytest.approx(game.world.border.ymin)  # landed: the ground is back at the bottom
    surface.release()
