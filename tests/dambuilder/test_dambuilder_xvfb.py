"""End to end under Xvfb: Dambuilder in a real window, its dam edited with the real mouse and keys (xdotool).

The game runs through its own command line (``games.dambuilder`` main, with
``--record-input``). A script paced by the game's steps (not by sleeps)
drags the first parked wall across the basin with the left button, copies
it with "=", removes another with a right click and drives the car with
Up; at each stage it waits until the game has seen the result. Replaying
the recorded inputs headless reproduces the window run's state digest.
"""
from __future__ import annotations

import pytest

from tests.key_script import xdotool
from tests.xvfb_helpers import assert_replays, play_in_window, script_between

pytestmark = [pytest.mark.xvfb, pytest.mark.fresh_process]

TITLE = "Dambuilder"
FIRST = (3.0, 3.0)       # the first parked wall (world.toml)
DROP = (10.0, 5.0)       # where the script carries it
FOURTH = (29.0, 7.0)     # the wall the pin click removes
DRIVE_STEPS = 60         # steps the game sees Up held
MAX_STEPS = 6_000        # a stalled script gives up after this many steps (a count of work, not time)



class DamScript:
    """An input source between the recorder and the live controls: drives xdotool stage by stage."""

    def __init__(self, source, game, on_done):
        from popecs.input import GlfwMouse

        self.source, self.game, self.on_done = source, game, on_done
        self.mouse = next(s for s in source.sources if isinstance(s, GlfwMouse))
        self.window = xdotool("search", "--sync", "--name", TITLE).split()[0]
        self.stage, self.steps, self.done, self.stalled, self.driven = "start", 0, False, None, 0
        self.seen: dict = {}

    def move(self, point):
        px, py = self.mouse.camera.world_to_screen(point)
        xdotool("mousemove", "--window", self.window, str(int(px)), str(int(py)))

    def sample(self, world):
        from games.dambuilder.rules import wall_ids

        s = self.source.sample(world)
        self.steps += 1
        if self.done:
            return s
        axes, actions = dict(s.axes), s.actions
        dam = world.resources.get("dam", {})
        ids = wall_ids(world)
        first = int(ids[0])
        where = tuple(world.body(first).position)
        if self.stage == "start":
            self.first = first
            self.move(FIRST)
            self.stage = "over the wall"
        elif self.stage == "over the wall" and "mouse_in" in axes:
            xdotool("mousedown", "1")
            self.stage = "pressed"
        elif self.stage == "pressed" and dam.get("grab", -1) == first:
            self.seen["grabbed"] = sorted(actions)
            self.move(DROP)
            self.stage = "dragging"
        elif self.stage == "dragging" and abs(where[0] - DROP[0]) < 0.3 and abs(where[1] - DROP[1]) < 0.3:
            xdotool("mouseup", "1")
            self.stage = "let go"
        elif self.stage == "let go" and dam.get("grab", -1) == -1:
            self.seen["dropped"] = where
            xdotool("key", "--window", self.window, "equal")
            self.stage = "replicating"
        elif self.stage == "replicating" and len(ids) == 5:
            self.seen["copy"] = tuple(world.body(int(ids[-1])).position)
            self.move(FOURTH)
            self.stage = "over the fourth"
        elif self.stage == "over the fourth" and "mouse_in" in axes:
            xdotool("click", "3")
            self.stage = "removing"
        elif self.stage == "removing" and len(ids) == 4:
            self.seen["after_remove"] = [tuple(world.body(int(e)).position) for e in ids.tolist()]
            self.seen["car_start"] = tuple(world.body(self.game.player).position)
            xdotool("keydown", "Up")
            self.stage = "driving"
        elif self.stage == "driving":
            self.driven += "up" in actions
            if self.driven >= DRIVE_STEPS:
                xdotool("keyup", "Up")
                self.stage = "parked"
        elif self.stage == "parked" and "up" not in actions:
            self.seen["car_end"] = tuple(world.body(self.game.player).position)
            self._finish()
        if not self.done and self.steps >= MAX_STEPS:
            self.stalled = f"the script stalled at stage {self.stage!r} after {self.steps} steps ({self.seen})"
            xdotool("mouseup", "1")
            xdotool("keyup", "Up")
            self._finish()
        return s

    def _finish(self):
        self.done = True
        self.on_done()


def test_edit_the_dam_with_the_real_mouse_and_keys_and_replay_it(xvfb_display, tmp_path, monkeypatch, capsys):
    import games.dambuilder.__main__ as dambuilder_main
    from games.dambuilder import CONFIG

    recording = tmp_path / "inputs.json"
    summary, script = play_in_window(
        monkeypatch, capsys,
        lambda: dambuilder_main.main(["--size", "640x360", "--json", "--mute", "--record-input", str(recording)]),
        script_between(DamScript), title=TITLE)
    seen = script.seen
    assert "grab" in seen["grabbed"] and "mouse_left" in seen["grabbed"]   # the left button is bound to grab
    assert seen["dropped"] == pytest.approx(DROP, abs=0.3)                # the wall went where it was carried
    assert seen["copy"] == pytest.approx((seen["dropped"][0], seen["dropped"][1] - 1.2))   # "=" copied it
    assert all(abs(x - FOURTH[0]) > 1.0 or abs(y - FOURTH[1]) > 1.0 for x, y in seen["after_remove"])
    assert seen["car_end"] != pytest.approx(seen["car_start"])          # Up drove the car
    assert summary["walls"] == 4 and summary["walls_added"] == 1 and summary["walls_removed"] == 1

    assert_replays(CONFIG, recording, "dambuilder", summary)
