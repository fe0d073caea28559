"""Culling: the world renderer packs only what reaches into the view, and draws the same pixels as packing all.

Scenes mix circles, polygons and MD2 critters (a leaning box whose top
reaches well past its radius) in a world much wider than the view, with
bodies straddling every view edge, moving between steps (drawn at
alpha < 1) and, in a wrapping world, straddling the wrap edge so that only
their ghost shows.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from PIL import Image

from popecs.camera import Camera
from popecs.ecs import World
from popecs.physics import Border
from popecs.render.animation import AnimationSet
from popecs.render.components import Sprite, add_sprite_columns, sprite_row_values
from popecs.render.world_renderer import ModelEntry, WorldRenderer, interpolated_positions
from tests.render.conftest import lit_mask
from tests.render.md2_fixtures import BOX_TRIANGLES, LEAN, box_frame, two_colour_skin

pytestmark = pytest.mark.gl

SIZE = (320, 180)


def leaning_model():
    """Three upright poses and one ("lean") whose top leans 5 box heights over: its reach is ~4x its radius.

    Pop scales a model by its mean size over frames, so the one wide pose reaches far past the body's radius.
    """
    from popecs.md2.builder import build_model

    uv = np.tile([[16, 16], [48, 16], [48, 48], [16, 48]], (2, 1))
    frames = [(f"stand0{i}", box_frame(0.0)) for i in (1, 2, 3)] + [("lean01", box_frame(5 * LEAN))]
    return build_model(frames, BOX_TRIANGLES, texcoords_px=uv, skin_width=128, skin_height=64)


def models(tmp_path) -> list[ModelEntry]:
    """The leaning box with a two-colour skin on disk."""
    skin = tmp_path / "lean.png"
    Image.fromarray(two_colour_skin(), "RGBA").save(skin)
    model = leaning_model()
    return [ModelEntry(model, str(tmp_path / "lean.md2"), str(skin), AnimationSet.for_model(model))]


def scatter(world: World, n: int, seed: int, edge: str = "bounce") -> None:
    """``n`` random circles, polygons and MD2 critters over the whole world, each moved a little since the last step."""
    rng = np.random.default_rng(seed)
    b = world.border
    for _ in range(n):
        kind = rng.choice(["circle", "polygon", "md2"], p=[0.6, 0.3, 0.1])
        color = (*rng.uniform(0.2, 1.0, 3).tolist(), 1.0)
        sprite = Sprite(kind=str(kind), color=color, sides=int(rng.integers(3, 7)) if kind == "polygon" else 0,
                        scale=float(rng.uniform(0.5, 1.6)))
        world.spawn(sprite, body=dict(position=(rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax)),
                                      radius=float(rng.uniform(0.2, 1.2)), heading=float(rng.choice([0.0, math.pi])),
                                      edge=edge, extra=sprite_row_values(sprite)))
    cols = world.columns
    cols.prev_pos[:] = cols.pos - rng.normal(scale=0.6, size=cols.pos.shape)
    cols.prev_pos[rng.random(len(cols)) < 0.02] += (0.9 * b.width, 0.0)  # a few teleports / wraps: drawn at pos


def straddlers(world: World, view, edge: str = "bounce") -> None:
    """Bodies just outside each edge of ``view`` that still reach into it, and MD2 critters leaning in."""
    red = Sprite(kind="circle", color=(1, 0, 0, 1))
    cx, cy = view.center
    for x, y in ((view.xmin - 0.6, cy), (view.xmax + 0.6, cy + 1), (cx, view.ymin - 0.6), (cx + 2, view.ymax + 0.6)):
        world.spawn(red, body=dict(position=(x, y), radius=1.0, edge=edge, extra=sprite_row_values(red)))
    critter = Sprite(kind="md2", model="lean.md2")
    # its centre is off the right edge by twice its radius; facing -x in its lean pose, its top reaches in
    world.spawn(critter, body=dict(position=(view.xmax + 2.0, cy - 1), radius=1.0, heading=math.pi, edge=edge,
                                   extra=sprite_row_values(critter)))
    world.columns.anim_state[-1] = AnimationSet.for_model(leaning_model()).index("lean")
    world.columns.prev_pos[-5:] = world.columns.pos[-5:]


def render_both(target, world: World, camera: Camera, entries, alpha: float):
    """Pixels with culling and without, and the culled renderer."""
    out = []
    for cull in (False, True):
        renderer = WorldRenderer(target, world, camera, entries, background=(0, 0, 0), cull=cull)
        renderer.draw(alpha)
        out.append(target.read_pixels().copy())
        if cull:
            culled = renderer
        else:
            renderer.release()
    return out[0], out[1], culled


@pytest.mark.parametrize("projection", ["orthographic", "perspective"])
def test_culled_frame_is_pixel_identical_and_packs_a_fraction(make_target, tmp_path, projection):
    """A 200-wide world seen 40 wide: same pixels as packing every row, from well under half the rows."""
    world = World(border=Border(0, 0, 200, 20), capacity=2000)
    add_sprite_columns(world)
    target = make_target(*SIZE)
    camera = Camera((0, 0, 200, 20), SIZE, show_fraction=0.2, projection=projection)
    camera.look_at(70, 10)
    view = camera.view_rect()
    scatter(world, 1500, seed=4)
    straddlers(world, view)
    entries = models(tmp_path)
    full, culled, renderer = render_both(target, world, camera, entries, alpha=0.4)
    assert lit_mask(full).sum() > 0.2 * SIZE[0] * SIZE[1], "the scene fills the view"
    np.testing.assert_array_equal(culled, full)
    shown = renderer.instances(0.4)
    assert len(shown.src) < 0.4 * len(world.columns), f"{len(shown.src)} of {len(world.columns)} rows packed"
    critter = len(world.columns) - 1
    assert critter in shown.src.tolist(), "the critter leaning in from off screen is drawn"
    # drawn by its radius alone it would be culled and its lean lost
    renderer.model_reach[:] = 1.0
    assert critter not in renderer.instances(0.4).src.tolist()
    renderer.release()


def test_every_body_that_reaches_into_the_view_is_packed(make_target, tmp_path):
    """Brute force over all rows at alpha 0.7: each drawn disc touching the view is among the culled instances."""
    world = World(border=Border(0, 0, 300, 30), capacity=3000)
    add_sprite_columns(world)
    target = make_target(*SIZE)
    camera = Camera((0, 0, 300, 30), SIZE, show_fraction=0.15)
    camera.look_at(150, 15)
    view = camera.view_rect()
    scatter(world, 2500, seed=9)
    renderer = WorldRenderer(target, world, camera, models(tmp_path), background=(0, 0, 0))
    pos = interpolated_positions(world, 0.7)
    r = renderer.extents()
    touching = np.flatnonzero((pos[:, 0] + r >= view.xmin) & (pos[:, 0] - r <= view.xmax)
                              & (pos[:, 1] + r >= view.ymin) & (pos[:, 1] - r <= view.ymax))
    shown = renderer.instances(0.7)
    assert len(touching) > 100
    assert set(touching.tolist()) <= set(shown.src.tolist())
    np.testing.assert_array_equal(shown.pos, pos[shown.src])
    assert np.all(np.diff(shown.src) > 0), "instances keep row order"
    assert len(shown.src) < 0.3 * len(world.columns)
    renderer.release()


def test_wrapping_bodies_show_through_their_ghosts_when_culled(make_target, tmp_path):
    """View on the left half of a wrapping world: bodies straddling x = 40 are off screen, their ghosts are not."""
    world = World(border=Border(0, 0, 40, 10), capacity=600)
    add_sprite_columns(world)
    target = make_target(*SIZE)
    camera = Camera((0, 0, 40, 10), SIZE, show_fraction=0.45)
    camera.look_at(0, 5)
    view = camera.view_rect()
    assert view.xmin == pytest.approx(0.0) and view.xmax < 20
    scatter(world, 400, seed=2, edge="wrap")
    red = Sprite(kind="circle", color=(1, 0, 0, 1))
    for y in (2.0, 5.0, 8.0):  # centres just inside the right edge: only their ghosts reach x = 0
        world.spawn(red, body=dict(position=(39.5, y), radius=1.0, edge="wrap", extra=sprite_row_values(red)))
    world.columns.prev_pos[-3:] = world.columns.pos[-3:]
    full, culled, renderer = render_both(target, world, camera, models(tmp_path), alpha=0.5)
    np.testing.assert_array_equal(culled, full)
    shown = renderer.instances(0.5)
    ghosts = len(shown.src) - len(np.unique(shown.src))
    assert ghosts >= 3, "the straddlers' ghosts are packed"
    assert len(np.unique(shown.src)) < 0.75 * len(world.columns)
    renderer.release()


def test_model_constants_are_computed_once_not_per_frame(make_target, tmp_path, monkeypatch):
    """Drawing frames does not recompute a model's mean radius (it scans every frame's vertices)."""
    world = World(border=Border(0, 0, 40, 10))
    add_sprite_columns(world)
    critter = Sprite(kind="md2", model="lean.md2")
    world.spawn(critter, body=dict(position=(20, 5), radius=3.0, extra=sprite_row_values(critter)))
    entries = models(tmp_path)
    renderer = WorldRenderer(make_target(*SIZE), world, Camera((0, 0, 40, 10), SIZE, show_fraction=1.0), entries,
                             background=(0, 0, 0))
    model = entries[0].model
    calls = []
    monkeypatch.setattr(type(model), "mean_radius", lambda self: calls.append(1) or 1.0)
    for _ in range(3):
        renderer.draw(1.0)
    assert calls == []
    assert lit_mask(renderer.surface.read_pixels()).sum() > 100
    renderer.release()
