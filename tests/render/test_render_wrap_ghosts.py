"""A wrapping body that straddles the border is drawn on both sides (Pop's WRAP), in the same draw call."""
import pytest

from popecs.camera import Camera
from popecs.ecs import World
from popecs.physics import Border
from popecs.render.components import Sprite, add_sprite_columns, sprite_row_values
from popecs.render.world_renderer import WorldRenderer

pytestmark = pytest.mark.gl


@pytest.mark.parametrize("edge", ["wrap", "bounce"])
def test_straddling_wrapper_shows_on_both_sides(make_target, edge):
    world = World(border=Border(0, 0, 20, 10))
    add_sprite_columns(world)
    red = Sprite(kind="circle", color=(1, 0, 0, 1))
    world.spawn(red, body=dict(position=(19.8, 5), radius=1.0, edge=edge, extra=sprite_row_values(red)))
    target = make_target(400, 200)
    camera = Camera((0, 0, 20, 10), target.size, show_fraction=1.0)
    renderer = WorldRenderer(target, world, camera, background=(0, 0, 0))
    stats = renderer.draw()
    pixels = target.read_pixels().astype(int)
    red_px = (pixels[..., 0] > 150) & (pixels[..., 1] < 80)
    left_edge = red_px[:, :8].sum()
    right_edge = red_px[:, -8:].sum()
    if edge == "wrap":
        assert left_edge > 20 and right_edge > 20  # the part past x = 20 shows at x = 0
    else:
        assert left_edge == 0 and right_edge > 20
    assert stats.by_kind.get("circles") == 1
