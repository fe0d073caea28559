"""The suite's own plumbing holds on a busy machine: no Hypothesis deadlines, keys paced by steps (no X needed here)."""
from __future__ import annotations

from types import SimpleNamespace

import pytest
from hypothesis import HealthCheck, settings

from popecs.input.state import InputSample
from tests.key_script import StepKeyScript


def test_hypothesis_has_no_wall_clock_limits():
    assert settings.default.deadline is None
    assert HealthCheck.too_slow in settings.default.suppress_health_check


class FakeKeyboard:
    """Stands in for X + glfw: a key pressed with xdotool reaches the game ``latency`` samples later."""

    def __init__(self, latency: int) -> None:
        self.latency = latency
        self.down: dict[str, int] = {}   # key -> sample at which the game first sees it down
        self.samples = 0

    def press(self, key: str) -> None:
        self.down[key] = self.samples + self.latency

    def release(self, key: str) -> None:
        self.down.pop(key, None)

    def sample(self, world) -> InputSample:
        self.samples += 1
        names = {"Right": "right", "Up": "hop"}
        return InputSample.of({names[k] for k, at in self.down.items() if self.samples > at})


def run(script, latency: int, max_steps: int = 1000) -> tuple[StepKeyScript, list[frozenset]]:
    keyboard = FakeKeyboard(latency)
    keys = StepKeyScript(keyboard, script, max_steps=max_steps)
    keys._xdotool = lambda verb, key: (keyboard.press if verb == "keydown" else keyboard.release)(key)
    seen = []
    world = SimpleNamespace()
    while not keys.done:
        seen.append(frozenset(keys.sample(world).actions))
    return keys, seen


def walk_and_hop(keys):
    keys.down("Right")
    yield keys.seen("right", 40)
    keys.down("Up")
    yield keys.seen("hop", 10)
    keys.up("Up")
    yield keys.released("hop")
    yield keys.seen("right", 100)
    keys.up("Right")
    yield keys.released("right")
    yield keys.steps(5)


@pytest.mark.parametrize("latency", [0, 3, 50])
def test_the_game_sees_each_key_for_the_scripted_steps_whatever_the_latency(latency):
    keys, seen = run(walk_and_hop, latency)
    assert keys.stalled is None
    right = sum("right" in s for s in seen)
    hop = sum("hop" in s for s in seen)
    assert hop == 10, "Up released as soon as the game saw it for 10 steps"
    # Right: released once seen 100 steps; a slow hop (latency) may already have taken it past 100
    assert right == (100 if latency < 40 else 40 + latency + 11), right
    assert not seen[-1] and all(not s for s in seen[-5:]), "it ends with the keys up for 5 steps"
    assert keys._held == set()


def test_a_key_that_never_arrives_stalls_after_max_steps_and_says_where():
    def never(keys):
        keys.down("Left")  # the fake keyboard has no Left: the game never sees it
        yield keys.seen("left", 1)

    keyboard = FakeKeyboard(0)
    keyboard.sample = lambda world: InputSample()
    keys = StepKeyScript(keyboard, never, max_steps=200)
    keys._xdotool = lambda *args: None
    closed = []
    keys.on_done = lambda: closed.append(True)
    steps = 0
    while not keys.done:
        keys.sample(None)
        steps += 1
    assert steps == 200 and closed == [True]
    assert "waiting for 'left' to be seen for 1 steps" in keys.stalled
