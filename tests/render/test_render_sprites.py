"""Sprite batches read back from the framebuffer: where the camera says, one draw per batch."""
import numpy as np
import pytest

from popecs.camera import Camera
from popecs.render.sprites import PolygonMesh, SpriteRenderer, TextureArray
from tests.render.conftest import lit_mask, red_mask

pytestmark = pytest.mark.gl

RED = (1.0, 0.0, 0.0, 1.0)


@pytest.fixture
def sprites(gl_context):
    return SpriteRenderer(gl_context)


def red_centroid_and_extent(target):
    pixels = target.read_pixels()
    assert red_mask(pixels).any(), "no red pixels at all"
    mask = lit_mask(pixels)  # the whole ball, its shaded side included
    ys, xs = np.nonzero(mask)
    return np.array([xs.mean() + 0.5, ys.mean() + 0.5]), (xs.max() - xs.min() + 1), mask


def draw_red_circle(target, sprites, cam, pos, radius):
    target.clear((0, 0, 0, 1))
    sprites.draw_circles(cam, np.array([pos]), np.array([radius]), np.array([RED], dtype=np.float32))


@pytest.mark.parametrize("projection", ["orthographic", "perspective"])
def test_red_circle_is_where_world_to_screen_says(make_target, sprites, projection):
    target = make_target(320, 180)
    cam = Camera((0, 0, 16, 9), target.size, projection=projection)
    draw_red_circle(target, sprites, cam, (5.0, 6.0), 0.5)
    centre, width, mask = red_centroid_and_extent(target)
    expected = cam.world_to_screen((5.0, 6.0))
    assert centre == pytest.approx(expected, abs=1.0)
    assert width == pytest.approx(2 * 0.5 / cam.pixel_size(), abs=2.0)
    sx, sy = expected.astype(int)
    assert red_mask(target.read_pixels())[sy, sx], "the ball's centre is red"
    mask[max(0, sy - 20):sy + 20, max(0, sx - 20):sx + 20] = False
    assert not mask.any(), "red pixels away from the circle"


def test_ball_is_shaded_not_flat(make_target, sprites):
    target = make_target(200, 200)
    cam = Camera((0, 0, 10, 10), target.size, show_fraction=1.0)
    draw_red_circle(target, sprites, cam, (5, 5), 4)
    px = target.read_pixels()
    (cx, cy) = cam.world_to_screen((5, 5)).astype(int)
    upper_left = px[cy - 40, cx - 30].astype(int)
    lower_right = px[cy + 50, cx + 50].astype(int)
    assert lit_mask(px)[[cy - 40, cy + 50], [cx - 30, cx + 50]].all(), "both samples are on the ball, not background"
    assert upper_left[0] > lower_right[0] + 40, "light from the upper left"


def test_ball_rim_is_antialiased(make_target, sprites):
    """A rim pixel the disc's edge cuts through its centre is about half covered: between ball and background."""
    target = make_target(200, 200)
    cam = Camera((0, 0, 10, 10), target.size, show_fraction=1.0)  # 20 px per unit, centre on a pixel corner
    radius_px = 80.5  # the edge passes through the centres of the pixels 80 right (and 81 left) of the centre
    draw_red_circle(target, sprites, cam, (5, 5), radius_px * cam.pixel_size())
    px = target.read_pixels()[..., :3].astype(int)
    cx, cy = cam.world_to_screen((5, 5)).astype(int)
    for fringe, inward in ((cx + 80, -1), (cx - 81, +1)):
        inner, rim, outer = px[cy, fringe + inward], px[cy, fringe], px[cy, fringe - inward]
        assert outer.tolist() == [0, 0, 0], f"the pixel past the rim at x={fringe - inward} is background"
        assert inner[0] > 60 and red_mask(inner[None, :]).all(), f"x={fringe + inward} is on the ball: {inner}"
        assert 0.25 * inner[0] < rim[0] < 0.8 * inner[0], \
            f"the rim pixel x={fringe} ({rim}) is partly covered, between its neighbours {inner} and {outer}"


def test_zoom_moves_and_grows_the_circle_as_computed(make_target, sprites):
    target = make_target(320, 180)
    cam = Camera((0, 0, 16, 9), target.size)
    draw_red_circle(target, sprites, cam, (6.0, 5.0), 0.4)
    _, w0, _ = red_centroid_and_extent(target)
    for _ in range(3):
        cam.zoom_in()
    draw_red_circle(target, sprites, cam, (6.0, 5.0), 0.4)
    centre, w1, _ = red_centroid_and_extent(target)
    assert centre == pytest.approx(cam.world_to_screen((6.0, 5.0)), abs=1.0)
    assert w1 / w0 == pytest.approx(1.1 ** 3, rel=0.1)


def test_tracking_moves_the_circle_as_computed(make_target, sprites):
    target = make_target(320, 180)
    cam = Camera((0, 0, 100, 12), target.size, zoom=4, track_axes="x")
    cam.look_at(10, 6)
    player = (25.0, 3.0)
    cam.track(player)
    draw_red_circle(target, sprites, cam, player, 0.4)
    centre, _, _ = red_centroid_and_extent(target)
    assert centre == pytest.approx(cam.world_to_screen(player), abs=1.0)
    assert centre[0] == pytest.approx(320 * (0.5 + 0.85 / 2), abs=1.5)


def test_draw_calls_stay_flat_from_10_to_10000_sprites(make_target, sprites):
    target = make_target(320, 180)
    cam = Camera((0, 0, 16, 9), target.size)
    rng = np.random.default_rng(0)
    counts = []
    for n in (10, 10_000):
        sprites.stats.begin_frame()
        pos = rng.uniform(0, 16, size=(n, 2))
        sprites.draw_circles(cam, pos, 0.05, rng.uniform(0, 1, (n, 4)).astype(np.float32))
        sprites.draw_polygons(cam, 6, pos, 0.05, (0, 1, 0, 1))
        counts.append((sprites.stats.draw_calls, sprites.stats.instances))
    assert counts[0][0] == counts[1][0] == 2
    assert counts[1][1] == 20_000


def test_per_entity_path_draws_the_same_picture_with_n_draw_calls(make_target, sprites):
    a, b = make_target(160, 90), make_target(160, 90)
    cam = Camera((0, 0, 16, 9), a.size)
    pos = np.array([[3.0, 3.0], [8.0, 4.0], [12.0, 6.0]])
    colors = np.array([[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]], dtype=np.float32)
    a.clear((0, 0, 0, 1))
    sprites.draw_circles(cam, pos, 0.8, colors)
    b.clear((0, 0, 0, 1))
    sprites.stats.begin_frame()
    sprites.draw_circles_per_entity(cam, pos, 0.8, colors)
    assert sprites.stats.draw_calls == 3
    diff = np.abs(a.read_pixels().astype(int) - b.read_pixels().astype(int))
    assert diff.max() <= 2


def test_polygons_custom_meshes_and_textures_draw_their_colours(make_target, sprites, gl_context):
    target = make_target(320, 180)
    cam = Camera((0, 0, 16, 9), target.size, show_fraction=1.0)
    sprites.draw_polygons(cam, 4, np.array([[3.0, 4.5]]), 1.0, (0, 1, 0, 1), rotations=np.array([np.pi / 4]))
    tri = PolygonMesh.from_outline(np.array([[1.0, 0], [-0.5, 0.8], [-0.5, -0.8]]))
    sprites.draw_mesh(cam, tri, np.array([[8.0, 4.5]]), 1.0, (0, 0, 1, 1))
    tex = TextureArray(gl_context, [np.full((4, 4, 4), (255, 255, 0, 255), np.uint8),
                                    np.full((4, 4, 4), (0, 255, 255, 255), np.uint8)])
    sprites.draw_textured(cam, tex, np.array([[12.0, 4.5], [14.5, 1.5]]), 0.8, np.array([0, 1]))
    px = target.read_pixels()

    def at(x, y):
        sx, sy = cam.world_to_screen((x, y)).astype(int)
        return tuple(px[sy, sx, :3])

    g = at(3.0, 4.5)
    assert g[1] > 150 and g[0] < 40 and g[2] < 40
    assert at(8.0, 4.5)[2] > 150
    assert at(12.0, 4.5) == (255, 255, 0)
    assert at(14.5, 1.5) == (0, 255, 255)
    assert at(5.5, 8.0) == (0, 0, 0)
    with pytest.raises(ValueError, match="at least 3 sides"):
        PolygonMesh.regular(2)


def test_instance_buffer_grows_and_shrinks_between_frames(make_target, sprites):
    target = make_target(64, 64)
    cam = Camera((0, 0, 10, 10), target.size)
    for n in (1, 5000, 3):
        target.clear((0, 0, 0, 1))
        pos = np.tile([[5.0, 5.0]], (n, 1))
        assert sprites.draw_circles(cam, pos, 1.0, RED) == n
        assert lit_mask(target.read_pixels()).any()
