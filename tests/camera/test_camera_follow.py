"""The camera following a player: on screen in every frame, whatever the lead, zoom, window or world shape.

No OpenGL here: the runner's ``follow()`` only needs the renderer's camera
and surface size, so a stand-in renderer carries a real Camera. The pixel
side of the same cases is in tests/render/test_camera_ballworld.py.
"""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from games.arena import CONFIG as ARENA
from games.arena.rules import Rock
from games.ballworld import CONFIG as BALLWORLD
from games.ballworld.rules import Hoop
from popecs.camera import Camera
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.input import ScriptedInput
from popecs.loop.runner import follow
from popecs.render.world_renderer import camera_for

SIZES = [(1280, 720), (600, 900), (1920, 400), (320, 2000)]


class Script:
    """The actions the scripted player holds now."""

    def __init__(self) -> None:
        self.actions: set[str] = set()

    def __call__(self, world, step) -> set[str]:
        return set(self.actions)


def game_and_view(config, size=(1280, 720), **camera):
    """A game from ``config`` (with [camera] overrides), its script, and a stand-in renderer, followed once."""
    cfg = load_config(config)
    cfg.camera.update(camera)
    if "bump_damage" in cfg.rules:
        cfg.rules["bump_damage"] = 0.0
    script = Script()
    game = ConfiguredGame(cfg, input_source=ScriptedInput.autopilot(script))
    c = cfg.camera
    cam = camera_for(game.world, size, zoom=c["zoom"], projection=c["projection"], margin=c["margin"],
                     anchor=c["anchor"])
    renderer = SimpleNamespace(camera=cam, surface=SimpleNamespace(size=size))
    follow(game, renderer, jump=True)
    return game, script, renderer


def player(game):
    """(position, drawn radius) of the player."""
    cols = game.world.columns
    row = game.world.row_of(game.player)
    return cols.pos[row].copy(), float(cols.radius[row] * cols.sprite_scale[row])


def assert_in_view(view, pos, radius, where: str, world=None) -> None:
    """The body's square lies in ``view`` (clipped to ``world`` when given: a wrapping body drawn on both sides)."""
    lo, hi = np.asarray(pos) - radius, np.asarray(pos) + radius
    if world is not None:
        lo = np.maximum(lo, (world.xmin, world.ymin))
        hi = np.minimum(hi, (world.xmax, world.ymax))
    eps = 1e-6 * max(view.width, view.height)
    inside = (view.xmin - eps <= lo[0] and hi[0] <= view.xmax + eps and view.ymin - eps <= lo[1]
              and hi[1] <= view.ymax + eps)
    assert inside, (f"{where}: body {tuple(np.round(lo, 3))}-{tuple(np.round(hi, 3))} leaves the view "
                    f"x {view.xmin:.3f}-{view.xmax:.3f} y {view.ymin:.3f}-{view.ymax:.3f}")


def run(game, renderer, frames: int, where: str, steps: int = 2) -> None:
    """``frames`` frames of ``steps`` steps, following and checking the player every frame."""
    for i in range(frames):
        game.run_steps(steps)
        follow(game, renderer)
        pos, radius = player(game)
        assert_in_view(renderer.camera.view_rect(), pos, radius, f"{where}, frame {i}")


def teleport(game, x, y):
    body = game.world.body(game.player)
    body.position = (x, y)
    body.velocity = (0.0, 0.0)
    game.world.columns.prev_pos[body.row] = body.position


def fresh_view(game, size):
    """The view rectangle a game started just now (same state, same camera settings) would show."""
    _, _, renderer = game_and_view(BALLWORLD, size)
    renderer.camera.set_zoom(game.config.camera["zoom"])
    follow(game, renderer, jump=True)
    return renderer.camera.view_rect()


# -- Ballworld: the cases of the issue -----------------------------------------

@pytest.mark.parametrize("size", SIZES)
def test_restart_after_game_over_snaps_the_view_to_the_player(size):
    game, script, renderer = game_and_view(BALLWORLD, size)
    teleport(game, 60.0, 0.4)
    run(game, renderer, 5, "far right")
    game.player_health().value = 0.0
    run(game, renderer, 3, "game over")
    script.actions = {"restart"}
    run(game, renderer, 1, "Enter")
    assert game.restarts == 1
    view = renderer.camera.view_rect()
    expected = fresh_view(game, size)
    assert (view.xmin, view.xmax, view.ymin) == pytest.approx((expected.xmin, expected.xmax, expected.ymin))
    assert view.xmin == pytest.approx(0.0)  # lead [5, 0] at x = 2: the view starts at the world's left edge


@pytest.mark.parametrize("size", SIZES)
def test_the_hoop_sends_the_player_back_and_the_view_goes_with_it(size):
    game, script, renderer = game_and_view(BALLWORLD, size)
    hoop = next(game.world.body(e) for e, _ in game.world.query(Hoop))
    teleport(game, hoop.position.x - 1.5, hoop.position.y)
    run(game, renderer, 1, "near the hoop")
    script.actions = {"right"}
    for _ in range(120):
        run(game, renderer, 1, "into the hoop")
        if game.status()["hoops"]:
            break
    assert game.status()["hoops"] == 1
    assert renderer.camera.view_rect().xmin == pytest.approx(fresh_view(game, size).xmin)


@pytest.mark.parametrize("size,lead", [((1280, 720), (5.0, 0.0)), ((600, 900), (5.0, 0.0)),
                                       ((1920, 400), (5.0, 0.0)), ((1280, 720), (12.0, 0.0)),
                                       ((320, 2000), (-5.0, 0.0)), ((1920, 400), (5.0, 4.0))])
def test_walking_left_and_right_with_a_lead_keeps_the_player_on_screen(size, lead):
    game, script, renderer = game_and_view(BALLWORLD, size, lead=list(lead))
    teleport(game, 22.0, 0.4)
    run(game, renderer, 1, "placed")
    script.actions = {"left"}
    run(game, renderer, 240, f"walking left, lead {lead}")          # to the far left edge and pushing on
    assert player(game)[0][0] < 1.0
    teleport(game, 80.0, 0.4)
    script.actions = {"right", "up"}
    run(game, renderer, 240, f"hopping right, lead {lead}")         # to the right end
    assert player(game)[0][0] > 99.0
    script.actions = {"left", "up"}
    run(game, renderer, 120, f"hopping left, lead {lead}")


def test_zooming_in_keeps_the_player_and_the_ground_in_view():
    """+ pressed ten times: the view shrinks toward the player standing on the ground, not the world's middle."""
    game, _, renderer = game_and_view(BALLWORLD)
    cam = renderer.camera
    for press in range(25):
        cam.zoom_in()
        run(game, renderer, 1, f"zoom press {press}")
        view = cam.view_rect()
        assert view.ymin == pytest.approx(game.world.border.ymin), f"press {press}: the ground left the bottom"


def test_the_default_ballworld_zoom_shows_the_whole_height_at_16_9():
    game, _, renderer = game_and_view(BALLWORLD, (1280, 720))
    view = renderer.camera.view_rect()
    assert view.ymin <= game.world.border.ymin and view.ymax >= game.world.border.ymax


@pytest.mark.parametrize("size", [(1920, 400), (1280, 300)])
def test_a_player_flying_high_pulls_the_view_up_then_lets_it_down(size):
    game, _, renderer = game_and_view(BALLWORLD, size)
    cam, b = renderer.camera, game.world.border
    assert cam.view_rect().height < b.height / 2
    for y in np.r_[np.linspace(0.4, 11.6, 60), np.linspace(11.6, 0.4, 60)]:
        teleport(game, 30.0, float(y))
        follow(game, renderer)
        assert_in_view(cam.view_rect(), (30.0, y), 0.4, f"at y = {y:.2f}")
        assert cam.view_rect().ymin >= b.ymin - 1e-9  # clamped: never below the ground
    assert cam.view_rect().ymin == pytest.approx(b.ymin)


def test_a_resized_window_keeps_the_player_in_view_in_the_same_frame():
    game, _, renderer = game_and_view(BALLWORLD, (1280, 720))
    teleport(game, 2.0, 11.5)
    run(game, renderer, 1, "up high")
    renderer.surface.size = (1920, 300)
    follow(game, renderer)
    assert renderer.camera.viewport == (1920, 300)
    assert_in_view(renderer.camera.view_rect(), *player(game), "after the resize")


# -- Arena: a wrapping rect world ------------------------------------------------

@pytest.mark.parametrize("size,zoom", [((1280, 720), 1.3), ((600, 900), 1.3), ((1920, 400), 6.0),
                                       ((320, 2000), 0.6), ((1920, 400), 1.3)])
def test_arena_ship_stays_on_screen_while_it_flies_and_wraps(size, zoom):
    game, script, renderer = game_and_view(ARENA, size, zoom=zoom)
    for e, _ in list(game.world.query(Rock)):  # open space: the ship flies free and wraps
        game.world.delete(e)
    game.config.spawners["rocks"]["rate"] = 0.0
    world = game.world.border
    xs = []
    for actions, frames in (({"up"}, 360), ({"up", "left"}, 50), ({"up"}, 200), ({"up", "right"}, 30),
                            ({"up"}, 120)):
        script.actions = actions
        for i in range(frames):
            game.run_steps(2)
            follow(game, renderer)
            pos, radius = player(game)
            assert_in_view(renderer.camera.view_rect(), pos, radius, f"arena {actions} frame {i}", world)
            xs.append(pos[0])
    assert (np.abs(np.diff(xs)) > 0.5 * world.width).any(), "the ship never wrapped"


# -- the camera alone: a property over many combinations -------------------------

def _path(world, rng):
    """Player positions: sweeps right and left along the ground, hops, the four edges, and teleports."""
    w, h = world.width, world.height
    x = np.r_[np.linspace(0.2, 0.98, 30), np.linspace(0.98, 0.02, 30), rng.uniform(0, 1, 10), [0.0, 1.0, 0.5]]
    y = np.r_[np.full(60, 0.02), rng.uniform(0, 1, 10), [0.0, 1.0, 1.0]]
    y[::7] = rng.uniform(0.0, 1.0, len(y[::7]))  # hops and flights
    return np.c_[world.xmin + x * w, world.ymin + y * h]


def check_subject(cam, p, radius, where) -> None:
    """The subject's body is in the view; on an axis where the view is smaller than the body, centred on it."""
    hw, hh = cam.half_extents()
    if min(hw, hh) < radius:
        for axis, half in ((0, hw), (1, hh)):
            if half < radius:
                assert cam.center[axis] == pytest.approx(p[axis]), where
        return
    assert_in_view(cam.view_rect(), p, radius, where)


@pytest.mark.parametrize("axes,world", [("x", (0, 0, 100, 12)), ("xy", (-16, -9, 16, 9)), ("y", (0, 0, 12, 100)),
                                        ("x", (0, 0, 8, 30))])
@pytest.mark.parametrize("size", [*SIZES, (200, 200)])
def test_the_subject_is_inside_the_view_for_every_lead_zoom_and_window(axes, world, size):
    rng = np.random.default_rng(sum(size) + len(axes) + int(world[2]))
    radius = 0.4
    for lead in [(0.0, 0.0), (5.0, 0.0), (-5.0, 0.0), (30.0, 8.0)]:
        for zoom in [0.2, 1.0, 4.0, 40.0]:
            projection = "perspective" if zoom == 4.0 else "orthographic"
            cam = Camera(world, size, zoom=zoom, track_axes=axes, projection=projection)
            path = _path(cam.world, rng)
            path = np.clip(path, (cam.world.xmin + radius, cam.world.ymin + radius),
                           (cam.world.xmax - radius, cam.world.ymax - radius))
            for i, p in enumerate(path):
                cam.track(p + lead, subject=p, radius=radius, key="player")
                where = f"lead {lead} zoom {zoom} {projection} step {i}"
                check_subject(cam, p, radius, where)
                if i % 10 == 0:  # zooming and resizing keep it in view too
                    cam.zoom_in()
                    check_subject(cam, p, radius, where + " after +")
                    cam.zoom_out()
                    cam.resize(size[1], size[0])
                    check_subject(cam, p, radius, where + " after a resize")
                    cam.resize(*size)


def test_a_long_lead_shrinks_to_what_the_view_allows():
    cam = Camera((0, 0, 100, 12), (1280, 720), zoom=40, track_axes="x")
    for x in np.linspace(20, 30, 50):
        cam.track((x + 5.0, 0.4), subject=(x, 0.4), radius=0.4)
        hw, _ = cam.half_extents()
        offset = x - cam.center[0]
        assert abs(offset) <= 0.85 * hw - 0.4 + 1e-9  # the player stays in the band, the lead gives way
    assert cam.center[0] > x  # but the view still looks ahead as far as it can


def test_a_teleport_snaps_where_a_fresh_start_would_and_small_moves_do_not():
    make = lambda: Camera((0, 0, 100, 12), (1280, 720), zoom=4, track_axes="x")  # noqa: E731
    cam = make()
    cam.track((95 + 5, 0.4), subject=(95, 0.4), radius=0.4, key=1)
    cam.track((2 + 5, 0.4), subject=(2, 0.4), radius=0.4, key=1)          # 93 units in one call: a teleport
    fresh = make()
    fresh.track((2 + 5, 0.4), subject=(2, 0.4), radius=0.4, snap=True)
    assert cam.center == pytest.approx(fresh.center)
    cam.track((50 + 5, 0.4), subject=(50, 0.4), radius=0.4, key=1)        # 48 units: snaps, lead centred
    assert cam.center[0] == pytest.approx(55)
    cam.track((48.5 + 5, 0.4), subject=(48.5, 0.4), radius=0.4, key=1)    # an ordinary step: within the band
    assert cam.center[0] == pytest.approx(55)
    cam.track((48.5 + 5, 0.4), subject=(48.5, 0.4), radius=0.4, key=2)    # a new subject (a restart): snap
    assert cam.center[0] == pytest.approx(53.5)


def test_a_scrollers_resting_axis_is_anchored_to_the_ground_or_centred():
    tall = Camera((0, 0, 100, 12), (1920, 400), zoom=4, track_axes="x")   # world taller than the view
    assert tall.view_rect().ymin == pytest.approx(0.0)
    short = Camera((0, 0, 100, 12), (600, 900), zoom=4, track_axes="x")   # world shorter: centred
    assert short.view_rect().center[1] == pytest.approx(6.0)
    middle = Camera((0, 0, 100, 12), (1920, 400), zoom=4, track_axes="x", anchor="center")
    middle.track((10, 6), subject=(10, 6))
    assert middle.view_rect().center[1] == pytest.approx(6.0)
