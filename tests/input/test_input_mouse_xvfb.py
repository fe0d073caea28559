"""End to end under Xvfb: the real mouse (xdotool mousemove, click, wheel buttons 4/5) in a real game window.

The README's controls fragment (docs/_readme_snippets/controls.toml) runs
through the games' own command line (``game_main``, with
``--record-input``). A mouse script, paced by the game's steps (not by
sleeps), moves the pointer over a world point, clicks, scrolls both ways
and leaves the window; at each stage it waits until the game has *seen* it:
the sampled world position is the camera's conversion of the pixel, the
cursor critter stands there, the click is ``mouse_left`` and the bound
``fire``, the wheel reads +1 then -1, and off the window there is no
position. The recorded inputs, replayed headless, reproduce the window
run's state digest.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from tests.key_script import xdotool
from tests.xvfb_helpers import assert_replays, play_in_window, script_between

pytestmark = [pytest.mark.xvfb, pytest.mark.fresh_process]

SNIPPET = Path(__file__).resolve().parents[2] / "docs" / "_readme_snippets" / "controls.toml"
TITLE = "popecs-mouse-e2e"
CONFIG = f"""
[game]
name = "mouse_e2e"
title = "{TITLE}"
seed = 3

[world]
width = 30.0
height = 20.0
origin = [-15.0, -10.0]

[camera]
track = false
"""
TARGET = (-4.0, 2.0)     # the world point the pointer is moved over
MAX_STEPS = 3_000       # a stalled script gives up after this many steps (a count of work, not time)



class MouseScript:
    """An input source between the recorder and the live controls: drives xdotool stage by stage."""

    def __init__(self, source, game, on_done):
        from popecs.input import Cursor, GlfwMouse

        self.source, self.game, self.on_done = source, game, on_done
        self.mouse = next(s for s in source.sources if isinstance(s, GlfwMouse))
        self.pointer = int(game.world.ids_with(Cursor)[0])
        self.window = xdotool("search", "--sync", "--name", TITLE).split()[0]
        self.stage, self.steps, self.done, self.stalled = "start", 0, False, None
        self.seen: dict = {}
        self.pixel = None

    def sample(self, world):
        from popecs.input import InputState

        s = self.source.sample(world)
        self.steps += 1
        if self.done:
            return s
        axes, actions = dict(s.axes), s.actions
        if self.stage == "start":
            cam = self.mouse.camera
            assert cam is not None, "the window loop did not attach its camera to the mouse"
            px, py = cam.world_to_screen(TARGET)
            self.pixel = (int(px), int(py))
            xdotool("mousemove", "--window", self.window, str(self.pixel[0]), str(self.pixel[1]))
            self.stage = "moved"
        elif self.stage == "moved" and "mouse_in" in axes:
            expected = tuple(self.mouse.camera.screen_to_world(self.pixel))
            where = (axes.get("mouse_x", 0.0), axes.get("mouse_y", 0.0))
            body = tuple(world.body(self.pointer).position)
            # the state the listeners read this step is the previous sample's: compare with the state itself
            state = InputState.of(world).mouse
            # (a critter nearer than min_move = 0.1 to the cursor stays still: Pop ignores such small moves)
            there = state is not None and body == pytest.approx(state, abs=0.1)
            if where == pytest.approx(expected, abs=1e-9) and there:
                self.seen["position"], self.seen["expected"], self.seen["pointer"] = where, expected, body
                xdotool("click", "1")
                self.stage = "clicked"
        elif self.stage == "clicked" and "mouse_left" in actions:
            self.seen["click"] = sorted(actions)
            xdotool("click", "4")
            self.stage = "wheel up"
        elif self.stage == "wheel up" and axes.get("mouse_wheel", 0.0) > 0:
            self.seen["wheel_up"] = axes["mouse_wheel"]
            xdotool("click", "5")
            self.stage = "wheel down"
        elif self.stage == "wheel down" and axes.get("mouse_wheel", 0.0) < 0:
            self.seen["wheel_down"] = axes["mouse_wheel"]
            xdotool("mousemove", "1270", "790")  # the screen's far corner, outside the 400 x 300 window
            self.stage = "left"
        elif self.stage == "left" and "mouse_in" not in axes:
            self.seen["left"] = True
            self._finish()
        if not self.done and self.steps >= MAX_STEPS:
            pointer = tuple(world.body(self.pointer).position)
            self.stalled = (f"the mouse script stalled at stage {self.stage!r} after {self.steps} steps ({self.seen}; "
                            f"last sample {s}, pixel {self.pixel}, pointer at {pointer})")
            self._finish()
        return s

    def _finish(self):
        self.done = True
        self.on_done()


def test_the_real_mouse_moves_clicks_and_scrolls_and_replays(xvfb_display, tmp_path, monkeypatch, capsys):
    from popecs.loop.cli import game_main

    config = tmp_path / "world.toml"
    config.write_text(CONFIG + SNIPPET.read_text())
    recording = tmp_path / "inputs.json"
    summary, script = play_in_window(
        monkeypatch, capsys,
        lambda: game_main(config, ["--size", "400x300", "--json", "--record-input", str(recording)], prog="mouse_e2e"),
        script_between(MouseScript), title=TITLE)
    assert script.done, script.stage
    seen = script.seen
    assert seen["position"] == pytest.approx(TARGET, abs=0.2)         # within a pixel of the world point
    assert seen["pointer"] == pytest.approx(seen["position"], abs=0.1)   # the cursor critter went there
    assert {"mouse_left", "fire"} <= set(seen["click"])               # fire = ["SPACE", "mouse_left"]
    assert seen["wheel_up"] == 1.0 and seen["wheel_down"] == -1.0
    assert_replays(config, recording, "mouse_e2e", summary)
