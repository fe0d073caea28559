"""Below the ground is ground: every pixel row under the ground line is ground colour, whatever zoom or window.

Backdrop hills and clouds never show under the ground line, with or without
a ground colour.
"""
import numpy as np
import pytest

from popecs.camera import Camera
from popecs.ecs import World
from popecs.physics import Border
from popecs.render.backdrop import Backdrop
from popecs.render.world_renderer import WorldRenderer

pytestmark = pytest.mark.gl

SKY = (0.2, 0.4, 0.9)
GROUND = (0.1, 0.6, 0.1)
HILLS = (0.9, 0.1, 0.1)  # red hills: easy to tell from sky and ground


def render(make_target, size, zoom, ground=GROUND, projection="orthographic"):
    """An empty 100 x 12 x-scroller world with red hills drawn at ``zoom`` into a ``size`` target."""
    world = World(seed=1, border=Border.sized(100, 12))
    target = make_target(*size)
    camera = Camera((0, 0, 100, 12), size, zoom=zoom, track_axes="x", projection=projection)
    camera.track((30.0, 0.4), subject=(30.0, 0.4), radius=0.4)
    backdrop = Backdrop(world.border, hills=30, clouds=4, seed=2, hill_color=HILLS)
    renderer = WorldRenderer(target, world, camera, background=SKY, ground=ground, backdrop=backdrop)
    stats = renderer.draw(1.0)
    pixels = target.read_pixels()[..., :3].astype(int)
    line = camera.world_to_screen((0.0, world.border.ymin))[1]  # pixel row of the world's bottom
    return pixels, line, stats, renderer


def near(pixels, rgb, tol):
    return np.abs(pixels - np.array(rgb) * 255).max(axis=-1) <= tol


@pytest.mark.parametrize("size,zoom,projection", [((320, 480), 4.0, "orthographic"), ((320, 180), 0.5, "orthographic"),
                                                  ((480, 160), 0.3, "orthographic"), ((200, 400), 1.0, "orthographic"),
                                                  ((320, 480), 2.0, "perspective")],
                         ids=["tall", "zoomed-out", "wide-zoomed-out", "tall-zoom-1", "tall-perspective"])
def test_every_row_under_the_ground_line_is_ground(make_target, size, zoom, projection):
    pixels, line, stats, _ = render(make_target, size, zoom, projection=projection)
    h = pixels.shape[0]
    first = int(np.ceil(line)) + 1
    assert first < h - 10, f"the test needs ground on screen (ground line at row {line:.1f} of {h})"
    below = pixels[first:]
    assert near(below, GROUND, 2).all(), (
        f"{(~near(below, GROUND, 2)).sum()} pixels under the ground line are not ground, "
        f"{near(below, SKY, 8).sum()} of them sky and {near(below, HILLS, 40).sum()} hills")
    above = pixels[: max(1, int(line) - 2)]
    assert near(above, SKY, 8).any() and near(above, HILLS, 60).any()  # sky and hills above it, as before
    assert stats.by_kind.get("polygons", 0) == 3  # clouds, hills, ground: still one call each


def test_the_ground_is_one_flat_colour_and_covers_the_view_beyond_the_world_sides(make_target):
    pixels, _line, _, renderer = render(make_target, (480, 160), 0.3)
    view = renderer.camera.view_rect()
    assert view.xmin < 0 and view.xmax > 100  # zoomed out past the world's left and right ends
    bottom = pixels[-1]
    assert near(bottom, GROUND, 2).all()


@pytest.mark.parametrize("size,zoom", [((320, 480), 4.0), ((320, 180), 0.5)])
def test_backdrop_never_draws_under_the_ground_line_even_without_a_ground_colour(make_target, size, zoom):
    pixels, line, _, _ = render(make_target, size, zoom, ground=None)
    below = pixels[int(np.ceil(line)) + 1:]
    assert len(below) > 10
    assert near(below, SKY, 2).all(), f"{near(below, HILLS, 60).sum()} hill pixels under the ground line"
    assert near(pixels[: int(line) - 2], HILLS, 60).any()  # the hills still show above it
