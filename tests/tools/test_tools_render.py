"""The tools on pixels: a ring round the selected body (not its neighbour), rings round the pins, the panel text."""
from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from gl_check import headless_gl_problem
from tools_helpers import Rig

pytestmark = pytest.mark.gl

SIZE = (640, 360)


@pytest.fixture(scope="module")
def gl_ok():
    problem = headless_gl_problem()
    if problem:
        pytest.skip(f"no headless OpenGL: {problem}")


def near(pixels: np.ndarray, color: tuple[float, ...], tol: int = 40) -> np.ndarray:
    want = np.array([round(c * 255) for c in color[:3]])
    return (np.abs(pixels[..., :3].astype(int) - want) <= tol).all(axis=-1)


def ring_share(mask: np.ndarray, center: np.ndarray, radius_px: float) -> float:
    """The share of the points on a circle of ``radius_px`` round ``center`` (pixels) where ``mask`` holds."""
    a = np.linspace(0, 2 * math.pi, 90, endpoint=False)
    x = np.round(center[0] + radius_px * np.cos(a)).astype(int)
    y = np.round(center[1] + radius_px * np.sin(a)).astype(int)
    inside = (x >= 0) & (x < mask.shape[1]) & (y >= 0) & (y < mask.shape[0])
    return float(mask[y[inside], x[inside]].mean())


def frame(rig: Rig):
    from popecs.loop.runner import draw_frame, make_renderer
    from popecs.render.context import create_headless

    renderer = make_renderer(rig.game, create_headless(*SIZE))
    draw_frame(rig.game, renderer, 1.0, None, False)
    return renderer, renderer.surface.read_pixels()


def test_the_selection_and_the_pins_get_rings_and_the_panel_shows(gl_ok, tmp_path):
    from popecs.tools.panel import PINNED_COLOR, SELECTED_COLOR

    rig = Rig()
    left, right, crate = rig.entity("ball", 0), rig.entity("ball", 1), rig.entity("crate")
    rig.choose("pin")
    rig.click(rig.pos(crate))
    rig.choose("pick")
    rig.click(rig.pos(left))
    renderer, pixels = frame(rig)
    out = Path(os.environ.get("POPECS_TEST_IMAGES", tmp_path)) / "tools_panel.png"
    renderer.screenshot(out)
    camera = renderer.camera
    px = camera.pixel_size()
    yellow, cyan = near(pixels, SELECTED_COLOR), near(pixels, PINNED_COLOR)

    def at(entity: int) -> np.ndarray:
        return camera.world_to_screen(np.array(rig.pos(entity)))

    r = 0.5 / px
    assert ring_share(yellow, at(left), r + 6.5) > 0.8  # 5 px outside the body, 3 px wide
    assert ring_share(yellow, at(right), r + 6.5) < 0.1  # the neighbour has none
    assert ring_share(cyan, at(crate), 0.4 / px + 2.5) > 0.8  # the pin's ring hugs the crate
    # the tool lines (top right, light yellow) and the panel below them (near white)
    white = (pixels[..., :3].astype(int).min(axis=-1) > 225)
    light_yellow = near(pixels, (1.0, 0.925, 0.63), tol=20)
    assert light_yellow[40:90, SIZE[0] - 400:].sum() > 200
    assert white[90:300, SIZE[0] - 400:].sum() > 500
    renderer.surface.release()

    rig.click((5.0, 8.0))  # nothing there: the selection is cleared, the panel goes, the pin's ring stays
    renderer, pixels = frame(rig)
    assert not near(pixels, SELECTED_COLOR).any()
    assert ring_share(near(pixels, PINNED_COLOR), at(crate), 0.4 / px + 2.5) > 0.8
    white = (pixels[..., :3].astype(int).min(axis=-1) > 225)
    assert white[90:300, SIZE[0] - 400:].sum() < 20
    renderer.surface.release()


def test_a_game_without_tools_draws_no_tool_overlay(gl_ok):
    from popecs.tools.panel import SELECTED_COLOR, tools_view

    rig = Rig(tools=False)
    rig.click(rig.pos(rig.entity("ball", 0)))
    renderer, pixels = frame(rig)
    assert tools_view(rig.game, renderer) is None
    assert "tools" not in renderer.stats.by_kind and not near(pixels, SELECTED_COLOR, tol=20).any()
    renderer.surface.release()


def test_hud_text_over_a_background_box_is_padded_and_filled():
    from popecs.render.hud import BACKGROUND_PAD, load_font, rasterise

    font = load_font(15)
    plain = rasterise("Tools: [1 pick]", font)
    boxed = rasterise("Tools: [1 pick]", font, background=(10, 20, 30, 170))
    assert boxed.shape[0] == plain.shape[0] + 2 * BACKGROUND_PAD
    assert boxed.shape[1] == plain.shape[1] + 2 * BACKGROUND_PAD
    assert (boxed[0, :] == (10, 20, 30, 170)).all() and (boxed[:, -1] == (10, 20, 30, 170)).all()
    assert plain[0, 0, 3] == 0  # no background: clear round the text, as before
    inner = boxed[BACKGROUND_PAD:-BACKGROUND_PAD, BACKGROUND_PAD:-BACKGROUND_PAD]
    bright = (plain[..., :3].min(axis=-1) > 225) & (plain[..., 3] > 250)
    assert bright.sum() > 0 and (inner[..., :3].min(axis=-1) > 225)[bright].mean() > 0.9  # the same text on it
