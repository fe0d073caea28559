"""End to end under Xvfb: PickNPop in a real glfw window, played with the real mouse and keys (xdotool).

The game runs through its own command line (``games.picknpop`` main, with
``--record-input``). A script paced by the game's steps (not by sleeps)
moves the pointer over a peanut and clicks (the pin pops it), presses 4
(the hand), presses the button on a jewel, carries it into the target box
and lets go (it is boxed), turns the wheel (back to the pin) and pops a
second peanut with the Z key (Pop's left button). At each stage it waits
until the game has seen it. The recorded inputs, replayed headless,
reproduce the window run's state digest.
"""
from __future__ import annotations

import numpy as np
import pytest

from tests.key_script import xdotool
from tests.xvfb_helpers import assert_replays, play_in_window, script_between

pytestmark = [pytest.mark.xvfb, pytest.mark.fresh_process]

TITLE = "PickNPop"
MAX_STEPS = 6_000       # a stalled script gives up after this many steps (a count of work, not time)



class MouseScript:
    """An input source between the recorder and the live controls: drives xdotool stage by stage."""

    def __init__(self, source, game, on_done):
        from popecs.input import GlfwMouse

        self.source, self.game, self.on_done = source, game, on_done
        self.mouse = next(s for s in source.sources if isinstance(s, GlfwMouse))
        self.window = xdotool("search", "--sync", "--name", TITLE).split()[0]
        self.stage, self.steps, self.done, self.stalled = "peanut", 0, False, None
        self.target = -1
        self.seen: dict = {}

    def point_at(self, xy) -> None:
        px, py = self.mouse.camera.world_to_screen((float(xy[0]), float(xy[1])))
        xdotool("mousemove", "--window", self.window, str(int(px)), str(int(py)))

    def pick(self, tag) -> int:
        """A loose bubble with ``tag``, the one farthest from every other bubble (easy to hit)."""
        from games.picknpop import rules as pnp

        world = self.game.world
        rows = world.rows_of(world.ids_with(tag), missing=-1)
        cols = world.columns
        rows = rows[(rows >= 0) & (cols.column(pnp.STATE_COLUMN)[rows.clip(0)] == pnp.LOOSE)]
        bubbles = world.rows_of(world.ids_with(pnp.Bubble), missing=-1)
        d = np.hypot(*(cols.pos[rows, None, :] - cols.pos[None, bubbles, :]).transpose(2, 0, 1))
        d[d == 0] = np.inf
        return int(cols.entity[rows[int(np.argmax(d.min(axis=1)))]])

    def under_cursor(self, world, axes) -> int:
        from games.picknpop import rules as pnp

        if "mouse_in" not in axes:
            return -1
        row = pnp.bubble_under(world, (axes.get("mouse_x", 0.0), axes.get("mouse_y", 0.0)))
        return int(world.columns.entity[row]) if row >= 0 else -1

    def sample(self, world):
        from games.picknpop import rules as pnp

        s = self.source.sample(world)
        self.steps += 1
        if self.done:
            return s
        axes = dict(s.axes)
        state = pnp.round_state(world)
        status = self.game.status()
        if self.stage in ("peanut", "peanut 2"):
            self.target = self.pick(pnp.Peanut)
            self.point_at(world.body(self.target).position)
            self.stage = "aim " + self.stage
        elif self.stage.startswith("aim peanut"):
            if self.under_cursor(world, axes) == self.target:
                if self.stage == "aim peanut":
                    xdotool("click", "1")
                else:
                    xdotool("key", "z")
                self.stage = "popping" + self.stage[len("aim peanut"):]
            else:
                self.point_at(world.body(self.target).position)   # it drifted: follow it
        elif self.stage.startswith("popping") and not world.exists(self.target):
            if self.stage == "popping":
                self.seen["clicked"] = status["peanuts_popped"]
                xdotool("key", "4")
                self.stage = "hand"
            else:
                self.seen["z"] = status["peanuts_popped"]
                self._finish()
        elif self.stage == "hand" and state["tool"] == "hand":
            self.seen["hand"] = True
            self.target = self.pick(pnp.Jewel)
            self.point_at(world.body(self.target).position)
            self.stage = "aim jewel"
        elif self.stage == "aim jewel":
            if self.under_cursor(world, axes) == self.target:
                xdotool("mousedown", "1")
                self.stage = "grabbing"
            else:
                self.point_at(world.body(self.target).position)
        elif self.stage == "grabbing" and state["held"] == self.target:
            x0, y0, x1, y1 = state["target_box"]
            self.goal = (0.5 * (x0 + x1), 0.5 * (y0 + y1))
            self.point_at((self.goal[0] - state["offset"][0], self.goal[1] - state["offset"][1]))
            self.stage = "carrying"
        elif self.stage == "carrying":
            at = np.asarray(world.body(self.target).position)
            if np.hypot(*(at - self.goal)) < 0.2:
                xdotool("mouseup", "1")
                self.stage = "dropping"
        elif self.stage == "dropping" and state["held"] < 0:
            self.seen["boxed"] = status["jewels_boxed"]
            xdotool("click", "4")                                  # the wheel: the next tool, the pin
            self.stage = "wheel"
        elif self.stage == "wheel" and state["tool"] == "pin":
            self.seen["wheel"] = True
            self.stage = "peanut 2"
        if not self.done and self.steps >= MAX_STEPS:
            self.stalled = f"the script stalled at stage {self.stage!r} after {self.steps} steps ({self.seen})"
            self._finish()
        return s

    def _finish(self):
        self.done = True
        self.on_done()


def test_play_picknpop_with_the_real_mouse_and_replay(xvfb_display, tmp_path, monkeypatch, capsys):
    import games.picknpop.__main__ as picknpop_main
    from games.picknpop import CONFIG

    recording = tmp_path / "inputs.json"
    summary, script = play_in_window(
        monkeypatch, capsys,
        lambda: picknpop_main.main(["--size", "640x360", "--json", "--mute", "--record-input", str(recording)]),
        script_between(MouseScript), title=TITLE)
    assert script.seen == {"clicked": 1, "hand": True, "boxed": 1, "wheel": True, "z": 2}
    assert summary["peanuts_popped"] == 2 and summary["jewels_boxed"] == 1 and summary["jewels_popped"] == 0
    assert summary["score"] > 0

    assert_replays(CONFIG, recording, "picknpop", summary)
