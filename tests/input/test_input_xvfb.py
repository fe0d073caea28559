"""End to end under Xvfb: a real glfw window, real key presses from xdotool, the hopper player moves.

Skipped (with the reason) when Xvfb or xdotool is missing or no OpenGL
window can be opened. The keys are paced by the steps the game has seen
(tests/key_script.py), not by sleeps, so the assertions hold at any frame
rate. The framebuffer before and after is saved as PNG
(``tmp_path``; also copied to $POPECS_ARTIFACTS when that is set).
"""
from __future__ import annotations

import os
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

from popecs.input import GlfwKeyboard
from tests.input.conftest import DT, GROUND
from tests.key_script import StepKeyScript, focus_window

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


WALK_STEPS = 60     # steps the game sees Right down
HOP_AT = 20         # after this many steps of Right, Up is pressed
HOP_STEPS = 30      # steps Up is held: more than the hopper's whole thrust (0.2 s = 24 steps)
MAX_FRAMES = 100_000  # a hang guard in frames only; the key script gives up first (max_steps, in steps)


def script(keys):
    keys.down("Right")
    yield keys.seen("right", HOP_AT)
    keys.down("Up")
    yield keys.seen("hop", HOP_STEPS)
    keys.up("Up")
    yield keys.seen("right", WALK_STEPS)
    keys.up("Right")
    yield keys.released("right")
    yield keys.released("hop")


def test_real_key_presses_move_the_player(xvfb_display, rig_factory, tmp_path):
    window = open_window()
    try:
        trace = {"walk": 0, "max_y": -np.inf}

        def observe(world, actions):
            trace["max_y"] = max(trace["max_y"], rig.body.position.y)
            trace["walk"] += ("right" in actions and "left" not in actions)

        keys = StepKeyScript(GlfwKeyboard(window, latch_taps=True), script, observe=observe, max_steps=3000)
        rig = rig_factory(keys)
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

        focus_window(TITLE)
        # a real-time loop (frame time from the clock, as a game does); the script is paced by the steps
        last = time.perf_counter()
        frames = 0
        try:
            while not keys.done and frames < MAX_FRAMES:
                now = time.perf_counter()
                frame(now - last)
                last = now
                window.swap()
                frames += 1
        finally:
            keys.release_all()
        assert keys.stalled is None, keys.stalled
        assert keys.done, f"the key script did not finish in {frames} frames ({keys.stage})"
        landed = 0
        while rig.body.bottom > GROUND + 1e-9 and landed < 240:  # let the hop land: bounded by steps
            rig.game.step()
            landed += 1

        end = tuple(rig.body.position)
        frame(0.0)
        after = window.read_pixels()
        shot = window.save_png(tmp_path / "after.png")
        if os.environ.get("POPECS_ARTIFACTS"):
            out = Path(os.environ["POPECS_ARTIFACTS"])
            out.mkdir(parents=True, exist_ok=True)
            shutil.copy(tmp_path / "before.png", out / "input_e2e_before.png")
            shutil.copy(shot, out / "input_e2e_after.png")

        # state: the player walked walk_speed (6) * dt per step the keyboard reported Right, then stopped
        assert keys.counts["right"] >= WALK_STEPS and keys.counts["hop"] >= HOP_STEPS
        assert end[0] - start[0] == pytest.approx(6.0 * DT * trace["walk"], abs=2 * 6.0 * DT), \
            f"player went {start} -> {end} for {trace['walk']} steps of Right"
        assert rig.body.velocity.x == 0.0
        assert trace["max_y"] > start[1] + 1.0, "holding Up through a whole hop did not rise"
        assert end[1] == pytest.approx(start[1], abs=1e-9)
        # picture: the square left its start and is drawn where the player now is
        assert not lit(after, start)
        assert lit(after, end)
        assert not np.array_equal(before, after)
    finally:
        window.release()
