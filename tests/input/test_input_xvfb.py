"""End to end under Xvfb: a real glfw window, real key presses from xdotool, the hopper player moves.

Skipped (with the reason) when Xvfb or xdotool is missing or no OpenGL
window can be opened. The framebuffer before and after is saved as PNG
(``tmp_path``; also copied to $POPECS_ARTIFACTS when that is set).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from popecs.input import GlfwKeyboard

pytestmark = [pytest.mark.xvfb, pytest.mark.fresh_process]

TITLE = "popecs-input-e2e"
W, H = 400, 120          # window pixels
WORLD_W, WORLD_H = 40.0, 12.0
PX = W / WORLD_W         # 10 pixels per world unit


VERT = """
#version 330
in vec2 corner;
uniform vec2 center;   // pixels
uniform float half_px;
uniform vec2 size;
void main() {
    vec2 p = center + corner * half_px;
    gl_Position = vec4(p / size * 2.0 - 1.0, 0.0, 1.0);
}
"""
FRAG = """
#version 330
out vec4 color;
void main() { color = vec4(1.0, 0.9, 0.2, 1.0); }
"""


class SquareDrawer:
    """Draws the player as a filled square (its bounding box) on a dark background."""

    def __init__(self, ctx):
        self.ctx = ctx
        self.prog = ctx.program(vertex_shader=VERT, fragment_shader=FRAG)
        quad = np.array([-1, -1, 1, -1, -1, 1, 1, 1], dtype="f4")
        self.vbo = ctx.buffer(quad.tobytes())
        self.vao = ctx.vertex_array(self.prog, [(self.vbo, "2f", "corner")])

    def draw(self, surface, pos, radius):
        surface.clear((0.05, 0.05, 0.15, 1.0))
        self.prog["center"].value = (pos[0] * PX, pos[1] * PX)
        self.prog["half_px"].value = radius * PX
        self.prog["size"].value = (float(W), float(H))
        self.vao.render(mode=self.ctx.TRIANGLE_STRIP)


def lit(pixels, pos):
    """Whether the pixel at world position ``pos`` is the player's colour (pixels top row first)."""
    col, row = int(pos[0] * PX), int(H - 1 - pos[1] * PX)
    r, g, b, _ = pixels[row, col]
    return r > 200 and g > 150 and b < 120


def open_window():
    try:
        from popecs.render.context import GlfwWindow, RenderContextError
    except ImportError as exc:  # the renderer is optional for this test
        pytest.skip(f"popecs.render.context.GlfwWindow unavailable: {exc}")
    try:
        return GlfwWindow(W, H, TITLE, vsync=False, resizable=False)
    except RenderContextError as exc:
        pytest.skip(f"no OpenGL window under Xvfb: {exc}")


def test_real_key_presses_move_the_player(xvfb_display, rig_factory, tmp_path):
    window = open_window()
    try:
        rig = rig_factory(GlfwKeyboard(window, latch_taps=True))
        drawer = SquareDrawer(window.ctx)
        start = tuple(rig.body.position)

        def frame(dt):
            window.poll()
            rig.game.advance(dt)
            drawer.draw(window, tuple(rig.body.position), rig.body.radius)

        frame(0.0)
        before = window.read_pixels()
        window.save_png(tmp_path / "before.png")
        window.swap()
        assert lit(before, start)

        found = subprocess.run(["xdotool", "search", "--sync", "--name", TITLE, "windowfocus", "--sync"],
                               capture_output=True, text=True, timeout=10)
        assert found.returncode == 0, f"xdotool could not focus the window: {found.stderr}"
        keys = subprocess.Popen(["xdotool", "keydown", "Right", "sleep", "0.6", "keydown", "Up",
                                 "sleep", "0.15", "keyup", "Up", "sleep", "0.1", "keyup", "Right"])
        max_y, last = start[1], time.perf_counter()
        deadline = last + 10.0
        settle_until = None
        while time.perf_counter() < deadline:
            now = time.perf_counter()
            frame(now - last)
            last = now
            max_y = max(max_y, rig.body.position.y)
            window.swap()
            if settle_until is None and keys.poll() is not None:
                settle_until = now + 1.0  # let the hop land
            if settle_until is not None and now > settle_until:
                break
            time.sleep(0.005)
        assert keys.wait(timeout=5) == 0

        end = tuple(rig.body.position)
        frame(0.0)
        after = window.read_pixels()
        shot = window.save_png(tmp_path / "after.png")
        if os.environ.get("POPECS_ARTIFACTS"):
            out = Path(os.environ["POPECS_ARTIFACTS"])
            out.mkdir(parents=True, exist_ok=True)
            shutil.copy(tmp_path / "before.png", out / "input_e2e_before.png")
            shutil.copy(shot, out / "input_e2e_after.png")

        # state: held Right for ~0.85 s at walk speed 6, then stopped; the Up press hopped
        assert end[0] - start[0] > 2.0, f"player did not move right: {start} -> {end}"
        assert rig.body.velocity.x == 0.0
        assert max_y > start[1] + 0.3, "the Up key press did not hop"
        assert end[1] == pytest.approx(start[1], abs=1e-9)
        # picture: the square left its start and is drawn where the player now is
        assert not lit(after, start)
        assert lit(after, end)
        assert not np.array_equal(before, after)
    finally:
        window.release()
