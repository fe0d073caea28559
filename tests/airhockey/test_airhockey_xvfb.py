"""End to end under Xvfb: Airhockey in a real glfw window, the striker driven by the real mouse (xdotool).

The game runs through its own command line (``games.airhockey`` main, with
``--record-input``). A mouse script, paced by the game's steps (not by
sleeps), moves the pointer over a point of your half and waits until the
striker stands there, then over a point deep in the robot's half and waits
until the striker has gone as far as the centre line lets it (and no
further), then leaves the window. The recorded inputs, replayed headless,
reproduce the window run's state digest.
"""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from games.airhockey import CONFIG
from tests.key_script import xdotool
from tests.xvfb_helpers import assert_replays, play_in_window, script_between

pytestmark = [pytest.mark.xvfb, pytest.mark.fresh_process]

TITLE = "Airhockey"
MINE = (-6.0, -3.0)      # a point of your half
THEIRS = (6.0, -3.0)     # a point of the robot's half: the striker must stop at the centre line
MAX_STEPS = 4_000        # a stalled script gives up after this many steps (a count of work, not time)



class MouseScript:
    """An input source between the recorder and the live controls: drives xdotool stage by stage."""

    def __init__(self, source, game, on_done):
        from popecs.input import GlfwMouse

        self.source, self.game, self.on_done = source, game, on_done
        self.mouse = next(s for s in source.sources if isinstance(s, GlfwMouse))
        self.window = xdotool("search", "--sync", "--name", TITLE).split()[0]
        self.stage, self.steps, self.done, self.stalled = "start", 0, False, None
        self.seen: dict = {"max_x": -np.inf}

    def _move_to(self, point):
        px, py = self.mouse.camera.world_to_screen(point)
        xdotool("mousemove", "--window", self.window, str(int(px)), str(int(py)))

    def sample(self, world):
        s = self.source.sample(world)
        self.steps += 1
        if self.done:
            return s
        me = world.body(self.game.player)
        self.seen["max_x"] = max(self.seen["max_x"], me.position.x)
        radius = float(world.columns.radius[world.row_of(self.game.player)])
        if self.stage == "start":
            assert self.mouse.camera is not None, "the window loop did not attach its camera to the mouse"
            self._move_to(MINE)
            self.stage = "mine"
        elif self.stage == "mine" and tuple(me.position) == pytest.approx(MINE, abs=0.2):
            self.seen["mine"] = tuple(me.position)
            self._move_to(THEIRS)
            self.stage = "theirs"
        elif self.stage == "theirs" and dict(s.axes).get("mouse_x", -99.0) > 5.0 and me.position.x >= -radius - 1e-9:
            self.seen["theirs"] = tuple(me.position)
            self.seen["mouse"] = (dict(s.axes)["mouse_x"], dict(s.axes)["mouse_y"])
            self.stage = "hold"
            self.hold = 60
        elif self.stage == "hold":
            self.hold -= 1
            if self.hold <= 0:
                xdotool("mousemove", "1270", "790")  # the screen's far corner, outside the window
                self.stage = "left"
        elif self.stage == "left" and "mouse_in" not in dict(s.axes):
            self.done = True
            self.on_done()
        if not self.done and self.steps >= MAX_STEPS:
            self.stalled = f"the mouse script stalled at {self.stage!r} after {self.steps} steps ({self.seen}; {s})"
            self.done = True
            self.on_done()
        return s


def test_the_real_mouse_drives_the_striker_up_to_the_centre_line(xvfb_display, tmp_path, monkeypatch, capsys):
    import games.airhockey.__main__ as airhockey_main

    shot, recording = tmp_path / "window.png", tmp_path / "inputs.json"

    summary, script = play_in_window(
        monkeypatch, capsys, lambda: airhockey_main.main(["--size", "640x360", "--json", "--mute", "--screenshot",
                                                          str(shot), "--record-input", str(recording)]),
        script_between(MouseScript), title=TITLE)
    seen = script.seen
    assert seen["mine"] == pytest.approx(MINE, abs=0.2)          # the striker went where the pointer is
    assert seen["mouse"][0] == pytest.approx(THEIRS[0], abs=0.2)  # the pointer was deep in the robot's half ...
    assert seen["max_x"] <= -0.7 + 1e-9                         # ... but the striker never crossed the line
    assert_replays(CONFIG, recording, "airhockey", summary)

    image = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert image.shape == (360, 640, 3)
    puck = (np.abs(image - np.array([242, 242, 76])).max(axis=2) < 50).sum()
    striker = (np.abs(image - np.array([76, 204, 255])).max(axis=2) < 50).sum()
    assert puck > 5 and striker > 5, "the puck or the striker is not in the window"
