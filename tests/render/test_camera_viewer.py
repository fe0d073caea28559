"""Pop's viewer: what the camera shows, zoom steps, fov clamp, tracking, axis lock, mapping."""
import math

import numpy as np
import pytest

from popecs.camera import FOV_MAX, FOV_MIN, Camera, Rect


def test_default_view_shows_three_quarters_of_the_world_at_its_aspect():
    cam = Camera((0, 0, 16, 9), (1600, 900), clamp=False)
    r = cam.view_rect()
    assert r.width == pytest.approx(12.0) and r.height == pytest.approx(6.75)
    assert r.center == pytest.approx((8.0, 4.5))


def test_zoom_by_f_shows_one_over_f_as_much():
    cam = Camera((0, 0, 16, 9), (1600, 900))
    w0 = cam.view_rect().width
    cam.zoom_in()
    assert cam.view_rect().width == pytest.approx(w0 / 1.1)
    cam.zoom_out()
    cam.zoom_by(4)
    assert cam.view_rect().width == pytest.approx(w0 / 4)


def test_resize_keeps_aspect_instead_of_stretching():
    cam = Camera((0, 0, 16, 9), (1600, 900))
    cam.resize(800, 800)
    r = cam.view_rect()
    assert r.width / r.height == pytest.approx(1.0)
    assert max(r.width, r.height) == pytest.approx(12.0)


def test_world_screen_round_trip_and_corners():
    cam = Camera((0, 0, 14.4, 9.6), (640, 480), zoom=2.0)
    cam.look_at(4.0, 3.0)
    r = cam.view_rect()
    assert cam.world_to_screen((r.xmin, r.ymax)) == pytest.approx((0.0, 0.0))
    assert cam.world_to_screen((r.xmax, r.ymin)) == pytest.approx((640.0, 480.0))
    pts = np.random.default_rng(1).uniform(0, 9, size=(50, 2))
    assert cam.screen_to_world(cam.world_to_screen(pts)) == pytest.approx(pts)


@pytest.mark.parametrize("projection", ["orthographic", "perspective"])
def test_matrix_agrees_with_world_to_screen(projection):
    cam = Camera((0, 0, 14.4, 9.6), (640, 480), projection=projection, zoom=1.7)
    cam.look_at(6.0, 4.0)
    pts = np.array([[6.0, 4.0], [4.0, 2.5], [8.0, 5.5]])
    clip = np.c_[pts, np.zeros(3), np.ones(3)] @ cam.view_projection().T
    ndc = clip[:, :2] / clip[:, 3:]
    px = np.c_[(ndc[:, 0] + 1) / 2 * 640, (1 - ndc[:, 1]) / 2 * 480]
    assert px == pytest.approx(cam.world_to_screen(pts), abs=1e-3)


def test_perspective_fov_is_clamped():
    cam = Camera((0, 0, 10, 10), (500, 500), projection="perspective")
    assert cam.fov == pytest.approx(math.pi / 6)
    cam.zoom_by(1000)
    assert cam.fov == pytest.approx(FOV_MIN)
    cam.zoom_by(1e-6)
    assert cam.fov == pytest.approx(FOV_MAX)


def test_tracking_keeps_target_in_the_central_part():
    cam = Camera((0, 0, 100, 12), (1280, 720), zoom=4, track_fraction=0.85)
    cam.look_at(10, 6)
    hw, _ = cam.half_extents()
    cam.track((10 + hw * 0.5, 6))           # inside the central part: no move
    assert cam.center[0] == pytest.approx(10)
    cam.track((10 + hw, 6))                 # outside: view moves just enough
    assert cam.center[0] == pytest.approx(10 + hw - 0.85 * hw)
    x = cam.world_to_screen((10 + hw, 6))[0]
    assert x == pytest.approx(1280 * (0.5 + 0.85 / 2))


def test_xscroller_tracks_x_only_and_clamps_to_world():
    world = Rect(0, 0, 100, 12)
    cam = Camera(world, (1280, 720), zoom=4, track_axes="x")
    y0 = cam.center[1]
    cam.track((2, 0.4))
    for x, y in ((4, 2.0), (6, 3.5), (8, 0.4)):  # hops: the view never bobs
        cam.track((x, y))
        assert cam.center[1] == pytest.approx(y0)
    for x in [*range(8, 100, 5), 100]:
        cam.track((x, 0.4))
    assert cam.view_rect().xmax == pytest.approx(100)
    for x in range(100, -1, -5):
        cam.track((x, 0.4))
    assert cam.view_rect().xmin == pytest.approx(0)
    cam.track((-1.5, 0.4), radius=0.4)         # a subject outside the world still stays in view
    assert cam.contains((-1.5, 0.4), 0.4) and cam.view_rect().xmin == pytest.approx(-1.9)


def test_yscroller_tracks_y_only():
    cam = Camera((0, 0, 12, 100), (720, 1280), zoom=4, track_axes="y")
    x0 = cam.center[0]
    for y in range(50, 83, 5):
        cam.track((6.5, y))
    assert cam.center[0] == pytest.approx(x0) == pytest.approx(6.0)  # y-scroller: x rests at the middle
    assert cam.view_rect().ymax >= 80


def test_bad_arguments_say_what_was_expected():
    with pytest.raises(ValueError, match="projection"):
        Camera((0, 0, 1, 1), projection="fisheye")
    with pytest.raises(ValueError, match="anchor must be one of auto, ground, center, got 'top'"):
        Camera((0, 0, 1, 1), anchor="top")
    with pytest.raises(ValueError, match="xmax > xmin"):
        Rect(1, 0, 0, 1)
