"""Backdrop scenery: drawn behind everything, from its own seed, never touching the simulation."""
import numpy as np
import pytest

from popecs.camera import Camera
from popecs.ecs import World
from popecs.ecs.persist import state_digest
from popecs.physics import Border
from popecs.render.backdrop import Backdrop
from popecs.render.sprites import SpriteRenderer

pytestmark = pytest.mark.gl


def test_hills_sit_on_the_ground_and_clouds_up_high_reproducibly():
    border = Border.sized(100, 12)
    a, b = Backdrop(border, hills=20, clouds=6, seed=4), Backdrop(border, hills=20, clouds=6, seed=4)
    pos, radius, _ = a.hills
    assert len(radius) == 20 and np.array_equal(pos, b.hills[0])
    assert (pos[:, 1] < border.ymin).all() and (pos[:, 1] + radius > border.ymin).all()  # tops poke above ground
    cpos, _, _ = a.clouds
    assert len(cpos) == 6 * 5 and (cpos[:, 1] > border.ymin + 0.6 * border.height).all()


def test_backdrop_draws_in_two_calls_and_leaves_the_world_alone(make_target):
    world = World(seed=3, border=Border.sized(20, 12))
    world.spawn(body=dict(position=(5, 5)))
    before = state_digest(world)
    target = make_target(320, 192)
    camera = Camera((0, 0, 20, 12), target.size, show_fraction=1.0)
    sprites = SpriteRenderer(target.ctx)
    target.use()
    target.clear((0, 0, 0, 1))
    Backdrop(world.border, hills=6, clouds=3, seed=1, hill_color=(0.0, 1.0, 0.0)).draw(sprites, camera)
    pixels = target.read_pixels().astype(int)
    bottom, top = pixels[-20:], pixels[:20]
    assert ((bottom[..., 1] > 120) & (bottom[..., 0] < 80)).sum() > 100  # green hills at the bottom
    assert (top[..., :3].min(axis=2) > 120).sum() > 20                  # white clouds at the top
    assert sprites.stats.draw_calls == 2
    assert state_digest(world) == before
