"""Sources: glfw keyboard and gamepad (through fake device state), scripts, autopilot, combined."""
from __future__ import annotations

from types import SimpleNamespace

import glfw
import pytest

from popecs.ecs.persist import state_digest
from popecs.input import (Bindings, CombinedSource, CommandWatcher, GlfwGamepad, GlfwKeyboard, InputSample,
                          ScriptedInput)
from popecs.input.keys import GAMEPAD_BUTTONS

WINDOW = object()  # stands in for a glfw window handle


class FakeKeys:
    """Fake glfw.get_key: the keys in ``down`` read as pressed."""

    def __init__(self) -> None:
        self.down: set[int] = set()
        self.windows: set = set()

    def __call__(self, window, code: int) -> int:
        self.windows.add(window)
        return glfw.PRESS if code in self.down else glfw.RELEASE


class FakePad:
    """Fake glfw.get_gamepad_state for joystick 0: pressed button names and axes."""

    def __init__(self) -> None:
        self.buttons: set[str] = set()
        self.axes = [0.0, 0.0, 0.0, 0.0, -1.0, -1.0]
        self.connected = True

    def __call__(self, jid: int):
        if jid != 0 or not self.connected:
            return None
        buttons = [1 if name in self.buttons else 0 for name in sorted(GAMEPAD_BUTTONS, key=GAMEPAD_BUTTONS.get)]
        return SimpleNamespace(buttons=buttons, axes=list(self.axes))


def world_at(step: int = 0, time: float = 0.0):
    return SimpleNamespace(step_count=step, time=time)


def test_keyboard_polls_bound_keys():
    keys = FakeKeys()
    kb = GlfwKeyboard(WINDOW, get_key=keys)
    assert kb.sample(world_at()).actions == frozenset()
    keys.down = {glfw.KEY_RIGHT, glfw.KEY_UP, glfw.KEY_P, glfw.KEY_Q}
    assert kb.sample(world_at()).actions == {"right", "up", "hop", "pause"}
    assert keys.windows == {WINDOW}


def test_keyboard_uses_window_handle_and_custom_bindings():
    keys = FakeKeys()
    surface = SimpleNamespace(window="HANDLE", key_callback=None)
    kb = GlfwKeyboard(surface, Bindings.from_config({"hop": ["J"]}, "t.toml"), get_key=keys)
    keys.down = {glfw.KEY_J, glfw.KEY_SPACE}
    assert kb.sample(world_at()).actions == {"hop"}
    assert keys.windows == {"HANDLE"}


def test_keyboard_latches_taps_between_samples():
    keys = FakeKeys()
    seen = []
    surface = SimpleNamespace(window="HANDLE", key_callback=lambda *a: seen.append(a))
    kb = GlfwKeyboard(surface, get_key=keys, latch_taps=True)
    surface.key_callback(glfw.KEY_SPACE, 0, glfw.PRESS, 0)
    surface.key_callback(glfw.KEY_SPACE, 0, glfw.RELEASE, 0)  # released before the step samples
    assert kb.sample(world_at()).actions == {"hop"}
    assert kb.sample(world_at()).actions == frozenset()
    assert len(seen) == 2  # the window's own callback still runs


def test_gamepad_buttons_dpad_and_disconnect():
    pad = FakePad()
    gp = GlfwGamepad(0, get_state=pad)
    assert gp.sample(world_at()) == InputSample()
    pad.buttons = {"A", "DPAD_LEFT", "START"}
    assert gp.sample(world_at()).actions == {"hop", "left", "pause"}
    pad.connected = False
    assert gp.sample(world_at()) == InputSample()
    assert GlfwGamepad(1, get_state=pad).sample(world_at()) == InputSample()


@pytest.mark.parametrize("x, y, expected", [
    (0.2, 0.0, set()),              # inside the dead zone
    (0.9, 0.1, {"right"}),
    (-0.9, 0.0, {"left"}),
    (0.0, -0.8, {"up"}),             # glfw's stick y points down
    (0.0, 0.8, {"down"}),
    (0.7, -0.7, {"right", "up"}),    # a diagonal gives both
])
def test_gamepad_stick_with_dead_zone(x, y, expected):
    pad = FakePad()
    pad.axes[0], pad.axes[1] = x, y
    s = GlfwGamepad(0, dead_zone=0.25, get_state=pad).sample(world_at())
    assert s.actions == expected
    axes = dict(s.axes)
    if not expected:
        assert axes == {}
    else:
        scale = min(1, (abs(complex(x, y)) - 0.25) / 0.75) / abs(complex(x, y))
        assert axes.get("move_x", 0.0) == pytest.approx(x * scale)
        assert axes.get("move_y", 0.0) == pytest.approx(-y * scale)  # +y up


def test_gamepad_rejects_bad_dead_zone():
    with pytest.raises(ValueError, match="dead_zone must be in"):
        GlfwGamepad(0, dead_zone=1.0, get_state=FakePad())


def drive(rig, schedule, apply):
    """Run ``rig`` for the schedule's length; ``apply(step, actions)`` sets the fake device state first."""
    for _step, actions in enumerate(schedule):
        apply(actions)
        rig.game.step()


SCHEDULE = [{"right"} if i < 40 else set() for i in range(150)]
for i in range(10, 34):
    SCHEDULE[i] = SCHEDULE[i] | {"hop"}
for i in range(70, 90):
    SCHEDULE[i] = SCHEDULE[i] | {"left", "hop"}


def test_keyboard_and_gamepad_give_the_same_motion(rig_factory):
    keys, pad = FakeKeys(), FakePad()
    key_of = {"right": glfw.KEY_RIGHT, "left": glfw.KEY_A, "hop": glfw.KEY_SPACE}
    button_of = {"right": "DPAD_RIGHT", "left": "DPAD_LEFT", "hop": "A"}
    kb_rig = rig_factory(GlfwKeyboard(WINDOW, get_key=keys))
    pad_rig = rig_factory(GlfwGamepad(0, get_state=pad))

    def set_keys(actions):
        keys.down = {key_of[a] for a in actions}

    def set_pad(actions):
        pad.buttons = {button_of[a] for a in actions}

    drive(kb_rig, SCHEDULE, set_keys)
    drive(pad_rig, SCHEDULE, set_pad)
    assert kb_rig.body.position.x != 5.0
    assert state_digest(kb_rig.world) == state_digest(pad_rig.world)


def test_stick_walks_like_the_arrow_keys(rig_factory):
    keys, pad = FakeKeys(), FakePad()
    kb_rig = rig_factory(GlfwKeyboard(WINDOW, get_key=keys))
    pad_rig = rig_factory(GlfwGamepad(0, get_state=pad))
    keys.down = {glfw.KEY_RIGHT}
    pad.axes[0] = 0.95
    kb_rig.run(60)
    pad_rig.run(60)
    assert tuple(pad_rig.body.position) == tuple(kb_rig.body.position)


def test_combined_keyboard_and_gamepad():
    keys, pad = FakeKeys(), FakePad()
    both = CombinedSource(GlfwKeyboard(WINDOW, get_key=keys), GlfwGamepad(0, get_state=pad))
    keys.down = {glfw.KEY_LEFT}
    pad.buttons = {"A"}
    pad.axes[0] = -0.5
    s = both.sample(world_at())
    assert s.actions == {"left", "hop"}
    assert dict(s.axes)["move_x"] < 0
    with pytest.raises(ValueError, match="at least one source"):
        CombinedSource()


def test_scripted_by_steps_and_by_time():
    by_step = ScriptedInput.steps([(2, "hop", 3), (0, "right", 1)])
    assert [sorted(by_step.sample(world_at(step=k)).actions) for k in range(6)] == \
        [["right"], [], ["hop"], ["hop"], ["hop"], []]
    by_time = ScriptedInput.timed([(0.5, "left", 0.25)])
    dt = 1 / 120
    t, down = 0.0, []
    for k in range(120):  # accumulate time like the game does
        down.append("left" in by_time.sample(world_at(step=k, time=t)).actions)
        t += dt
    assert sum(down) == 30 and down.index(True) == 60


def test_scripted_events_are_checked():
    with pytest.raises(ValueError, match=r"event 1 must be \(start, action, duration\)"):
        ScriptedInput.steps([(0, "up", 1), (0, "up")])
    with pytest.raises(ValueError, match="event 0 \\('up'\\): start must be >= 0 and duration > 0"):
        ScriptedInput.steps([(0, "up", 0)])
    with pytest.raises(ValueError, match="unit must be"):
        ScriptedInput(unit="frames")


def test_autopilot_function_of_the_world(rig_factory):
    def pilot(world, step):
        from popecs.ecs import Player
        x = world.body(world.first(Player)).position.x
        return {"right"} if x < 8.0 else {"left"} if x > 8.5 else set()

    rig = rig_factory(ScriptedInput.autopilot(pilot))
    rig.run(240)
    assert 7.9 <= rig.body.position.x <= 8.6


def test_command_watcher_sees_presses_once():
    keys = FakeKeys()
    hits = []
    watcher = CommandWatcher(GlfwKeyboard(WINDOW, get_key=keys), {"pause": lambda: hits.append("pause")})
    w = world_at()
    keys.down = {glfw.KEY_P, glfw.KEY_RIGHT}
    assert watcher.poll(w) == ["pause"]
    assert watcher.poll(w) == []
    keys.down = set()
    watcher.poll(w)
    keys.down = {glfw.KEY_P, glfw.KEY_ESCAPE}
    assert watcher.poll(w) == ["pause", "quit"]
    assert hits == ["pause", "pause"]


def test_glfw_controls_combines_keyboard_gamepad_and_mouse():
    from popecs.input import glfw_controls
    src = glfw_controls(WINDOW, latch_taps=False)
    assert [type(s).__name__ for s in src.sources] == ["GlfwKeyboard", "GlfwGamepad", "GlfwMouse"]


def test_every_command_press_counts_even_several_in_one_slow_frame():
    keys, zooms = FakeKeys(), []
    keyboard = GlfwKeyboard(WINDOW, get_key=keys)
    watcher = CommandWatcher(keyboard, {"zoom_in": lambda: zooms.append(1)})
    w = world_at()
    for _ in range(3):  # three taps of "=" between two frames, each pressed and released
        keyboard.on_key(glfw.KEY_EQUAL, glfw.PRESS)
        keyboard.on_key(glfw.KEY_EQUAL, glfw.RELEASE)
    keyboard.sample(w)  # the fixed step sampled the keys first (it clears the latched taps)
    assert watcher.poll(w) == ["zoom_in"] * 3 and len(zooms) == 3
    assert watcher.poll(w) == []
    keys.down = {glfw.KEY_EQUAL}  # a key held down without an event seen (e.g. before the window had focus)
    assert watcher.poll(w) == ["zoom_in"] and len(zooms) == 4
    keyboard.on_key(glfw.KEY_EQUAL, glfw.PRESS)  # held, plus one new press event: counted once, not twice
    keys.down = set()
    assert watcher.poll(w) == ["zoom_in"] and len(zooms) == 5


def test_combined_source_passes_the_keyboards_press_events_on():
    from popecs.input import glfw_controls

    src = glfw_controls(WINDOW, latch_taps=False)
    keyboard = src.sources[0]
    keyboard.on_key(glfw.KEY_EQUAL, glfw.PRESS)
    keyboard.on_key(glfw.KEY_P, glfw.PRESS)
    assert src.take_presses() == ["zoom_in", "pause"]
    assert src.take_presses() == []
