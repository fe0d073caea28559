"""The mouse as input: world position through the camera, buttons as actions (and bindable), wheel, recorded and
replayed like keys; and the cursor listener that follows it."""
from __future__ import annotations

import math
from pathlib import Path

import glfw
import numpy as np
import pytest

from popecs.camera import Camera
from popecs.ecs import World
from popecs.ecs.persist import state_digest
from popecs.input import (BindingError, Bindings, CombinedSource, CommandWatcher, Cursor, GlfwKeyboard, GlfwMouse,
                          InputSample, InputState, Recorder, ReplaySource, ScriptedInput, attach_camera,
                          input_plugin, mouse_axes)
from popecs.loop.game import Game
from popecs.physics import Border

WINDOW = object()  # stands in for a glfw window handle
DT = 1.0 / 120.0
SNIPPET = Path(__file__).resolve().parents[2] / "docs" / "_readme_snippets" / "controls.toml"


class FakeMouse:
    """Fake glfw cursor, buttons and window size."""

    def __init__(self, size=(400, 200)):
        self.pos = (0.0, 0.0)
        self.down: set[int] = set()
        self.size = size

    def source(self, bindings=None, camera=None):
        return GlfwMouse(WINDOW, bindings, camera=camera, get_cursor_pos=lambda w: self.pos,
                         get_button=lambda w, b: glfw.PRESS if b in self.down else glfw.RELEASE,
                         window_size=lambda w: self.size)


def camera(size=(400, 200), world=(0.0, 0.0, 40.0, 20.0)):
    return Camera(world, viewport=size, zoom=1.0)


# -- InputState.mouse -----------------------------------------------------------------------------------
def test_mouse_position_reads_right_at_world_zero_and_is_none_off_the_window():
    state = InputState()
    assert state.mouse is None and state.wheel == 0.0
    state.update(InputSample.of({"mouse_left"}, mouse_axes(0.0, -2.5, wheel=1.0)), 0.0)
    assert state.mouse == (0.0, -2.5)   # the zero axis is dropped from the sample and still reads 0
    assert state.is_down("mouse_left") and state.pressed("mouse_left") and state.wheel == 1.0
    state.update(InputSample.of((), mouse_axes(0.0, 0.0)), 0.1)
    assert state.mouse == (0.0, 0.0) and state.released("mouse_left") and state.wheel == 0.0
    state.update(InputSample.of((), mouse_axes()), 0.2)
    assert state.mouse is None


# -- the glfw mouse -------------------------------------------------------------------------------------
def test_the_cursor_pixel_becomes_the_world_position_under_it():
    mouse, cam = FakeMouse(), camera()
    src = mouse.source(camera=cam)
    target = (13.0, 7.5)
    mouse.pos = tuple(cam.world_to_screen(target))
    s = src.sample(None)
    axes = dict(s.axes)
    assert (axes["mouse_x"], axes["mouse_y"]) == pytest.approx(target) and axes["mouse_in"] == 1.0
    # HiDPI: the framebuffer (the camera's viewport) has twice the window's pixels
    mouse.size = (200, 100)
    mouse.pos = tuple(cam.world_to_screen(target) / 2.0)
    axes = dict(src.sample(None).axes)
    assert (axes["mouse_x"], axes["mouse_y"]) == pytest.approx(target)
    # off the window, or no camera yet: no position
    mouse.pos = (-3.0, 10.0)
    assert "mouse_in" not in dict(src.sample(None).axes)
    mouse.pos = (50.0, 50.0)
    assert "mouse_in" not in dict(mouse.source().sample(None).axes)
    assert attach_camera(CombinedSource(GlfwKeyboard(WINDOW, get_key=lambda w, c: 0), src), cam) == 1
    # a minimised window: no pixels, so nothing is under the cursor (and no NaN reaches the input state)
    mouse.pos, mouse.size = (0.0, 0.0), (0, 0)
    assert src.position() is None
    mouse.size, cam.viewport = (400, 200), (0, 0)
    assert src.position() is None and "mouse_in" not in dict(src.sample(None).axes)


def test_buttons_are_actions_of_their_names_and_fire_what_they_are_bound_to():
    mouse = FakeMouse()
    bindings = Bindings.from_config({"fire": ["Space", "mouse_left"], "zoom_in": ["mouse_middle"]})
    src = mouse.source(bindings)
    assert src.sample(None).actions == frozenset()
    mouse.down = {glfw.MOUSE_BUTTON_LEFT}
    assert src.sample(None).actions == {"mouse_left", "fire"}
    mouse.down = {glfw.MOUSE_BUTTON_RIGHT, glfw.MOUSE_BUTTON_MIDDLE}
    assert src.sample(None).actions == {"mouse_right", "mouse_middle", "zoom_in"}
    # unbound, the buttons still report their own actions
    mouse.down = {glfw.MOUSE_BUTTON_LEFT}
    assert mouse.source().sample(None).actions == {"mouse_left"}


def test_a_key_bound_to_mouse_left_acts_as_the_left_button():
    keys = {glfw.KEY_Z}
    bindings = Bindings.from_config({"mouse_left": ["Z"]})
    keyboard = GlfwKeyboard(WINDOW, bindings, get_key=lambda w, c: glfw.PRESS if c in keys else glfw.RELEASE)
    assert "mouse_left" in keyboard.sample(None).actions


def test_unknown_mouse_button_names_are_refused_with_a_suggestion():
    with pytest.raises(BindingError, match=r"unknown key 'mouse_lft' \(did you mean 'MOUSE_LEFT'\?\)"):
        Bindings.from_config({"fire": ["mouse_lft"]}, "game.toml")


def test_a_click_between_two_samples_is_seen_once_and_the_command_watcher_does_not_use_it_up():
    mouse = FakeMouse()
    src = mouse.source(Bindings.from_config({"pause": ["mouse_right"]}))
    paused = []
    watcher = CommandWatcher(CombinedSource(src), {"pause": lambda: paused.append(1)})
    src.on_button(glfw.MOUSE_BUTTON_LEFT, glfw.PRESS)
    src.on_button(glfw.MOUSE_BUTTON_LEFT, glfw.RELEASE)   # down and up within one frame
    src.on_button(glfw.MOUSE_BUTTON_RIGHT, glfw.PRESS)
    watcher.poll(None)                                    # the frame loop looks first ...
    assert paused == [1]
    assert src.sample(None).actions == {"mouse_left", "mouse_right", "pause"}   # ... the step still sees the click
    assert src.sample(None).actions == frozenset()


def test_wheel_clicks_add_up_until_the_next_sample():
    mouse = FakeMouse()
    src = mouse.source()
    for dy in (1.0, 1.0, -0.5):
        src.on_scroll(0.0, dy)
    assert dict(src.peek(None).axes)["mouse_wheel"] == 1.5   # a peek leaves them
    assert dict(src.sample(None).axes)["mouse_wheel"] == 1.5
    assert "mouse_wheel" not in dict(src.sample(None).axes)
    src.on_scroll(0.0, -2.0)
    assert dict(src.sample(None).axes)["mouse_wheel"] == -2.0


# -- the cursor listener ---------------------------------------------------------------------------------
def cursor_game(source, cursor=None, position=(0.0, 0.0), radius=0.5, max_speed=3.0):
    world = World(seed=2, border=Border(-10.0, -10.0, 10.0, 10.0))
    entity = world.spawn(cursor or Cursor(), body=dict(position=position, radius=radius, max_speed=max_speed,
                                                       edge="clamp"))
    game = Game(world, step=DT)
    input_plugin(game, source)
    return game, world.body(entity)


def at(x, y):
    return ScriptedInput.autopilot(lambda world, step: InputSample.of((), mouse_axes(x, y)))


def test_the_cursor_critter_goes_to_the_mouse_and_stays_there():
    game, body = cursor_game(at(0.0, 4.0), position=(3.0, 0.0))
    try:
        game.step()  # 5 units in one step is 600 units / s: more than the 100 allowed
        assert math.hypot(*(np.array(tuple(body.position)) - (3.0, 0.0))) == pytest.approx(100.0 * DT)
        game.run_steps(int(5.0 / (100.0 * DT)))  # then it gets there, and its speed limit was raised
        assert tuple(body.position) == pytest.approx((0.0, 4.0), abs=1e-12)
        game.run_steps(5)
        assert tuple(body.position) == pytest.approx((0.0, 4.0), abs=1e-12) and body.speed == 0.0
        assert body.max_speed == 100.0
    finally:
        game.world.close()


def test_the_cursor_target_is_clamped_inside_the_border_and_small_moves_are_ignored():
    game, body = cursor_game(at(25.0, -3.0), radius=0.5)
    try:
        game.run_steps(60)
        assert tuple(body.position) == pytest.approx((9.5, -3.0))   # the border's edge less the radius
    finally:
        game.world.close()
    game, body = cursor_game(at(0.05, 0.05))
    try:
        game.run_steps(10)
        assert tuple(body.position) == (0.0, 0.0)                      # nearer than min_move 0.1: stays still
    finally:
        game.world.close()


def test_with_no_cursor_over_the_window_the_critter_stops_and_face_turns_it():
    script = ScriptedInput.autopilot(lambda world, step: InputSample.of((), mouse_axes(*((0.0, 5.0) if step < 3
                                                                                       else (None, None)))))
    game, body = cursor_game(script, Cursor(max_speed=60.0, face=True), position=(0.0, 0.0))
    try:
        game.run_steps(3)
        assert body.speed == pytest.approx(60.0) and body.position.y == pytest.approx(3 * 60.0 * DT)
        assert game.world.transform(body.entity).heading == pytest.approx(math.pi / 2)
        y = body.position.y
        game.run_steps(3)
        assert body.speed == 0.0 and body.position.y == y
    finally:
        game.world.close()


# -- recorded and replayed like keys ------------------------------------------------------------------
def mouse_script(world, step):
    """A cursor that circles (through x = 0), clicks now and then, and scrolls."""
    x, y = 6.0 * math.sin(step * 0.05), 4.0 * math.cos(step * 0.031)
    if step % 50 == 0:
        x = 0.0
    inside = step % 97 < 80
    actions = {"mouse_left", "fire"} if step % 20 < 3 else set()
    return InputSample.of(actions, mouse_axes(x if inside else None, y if inside else None,
                                              wheel=1.0 if step % 33 == 0 else 0.0))


def test_a_mouse_recording_replays_to_the_same_digest(tmp_path):
    record = Recorder(ScriptedInput.autopilot(mouse_script), game="mousey", dt=DT, seed=2)
    game, body = cursor_game(record)
    try:
        trace = []
        for _ in range(300):
            game.step()
            trace.append(tuple(body.position))
        digest = state_digest(game.world)
        path = record.save(tmp_path / "mouse.rec")
    finally:
        game.world.close()
    assert len(set(trace)) > 100  # the critter really followed the mouse around
    text = path.read_text()
    assert '"mouse_x"' in text and '"mouse_left"' in text and '"mouse_wheel"' in text
    replay = ReplaySource.load(path, game="mousey", dt=DT, seed=2)
    game, body = cursor_game(replay)
    try:
        replayed = []
        for _ in range(300):
            game.step()
            replayed.append(tuple(body.position))
        assert replayed == trace
        assert state_digest(game.world) == digest
    finally:
        game.world.close()


def test_a_live_mouse_recording_replays_the_same_whatever_the_window_size(tmp_path):
    """The recording holds world positions: the camera converted them when they were sampled."""
    mouse, cam = FakeMouse(), camera(world=(-10.0, -10.0, 10.0, 10.0))  # over the cursor game's world
    src = mouse.source(Bindings.from_config({"fire": ["mouse_left"]}), camera=cam)
    record = Recorder(src, game="mousey", dt=DT, seed=2)
    game, body = cursor_game(record)
    trace = set()
    try:
        for step in range(120):
            mouse.pos = (200.0 + 100.0 * math.sin(step * 0.1), 100.0 + 50.0 * math.cos(step * 0.07))
            mouse.down = {glfw.MOUSE_BUTTON_LEFT} if step % 30 < 10 else set()
            if step == 60:  # the window is resized: the same pixels are other world points now
                mouse.size, cam.viewport = (800, 400), (800, 400)
            game.step()
            assert InputState.of(game.world).is_down("fire") == (step % 30 < 10)
            trace.add(tuple(body.position))
        assert len(trace) > 60  # the critter followed the moving mouse
        digest = state_digest(game.world)
        text = record.dumps()
    finally:
        game.world.close()
    game, _ = cursor_game(ReplaySource.loads(text, game="mousey", dt=DT, seed=2))
    try:
        game.run_steps(120)
        assert state_digest(game.world) == digest
    finally:
        game.world.close()


# -- from a world.toml -----------------------------------------------------------------------------------
BASE = """
[game]
name = "controls_demo"
title = "Controls demo"
seed = 3

[world]
width = 30.0
height = 20.0
origin = [-15.0, -10.0]
"""


def demo_config(tmp_path, extra=""):
    path = tmp_path / "world.toml"
    path.write_text(BASE + SNIPPET.read_text() + extra)
    return path


def test_the_readme_snippet_runs_a_ship_a_car_and_a_mouse_pointer(tmp_path):
    from popecs.config.game import ConfiguredGame

    def play(world, step):
        keys = {"left", "up"} if step < 60 else {"up"}
        keys |= ({"car_gas", "car_left"} if step < 30 else {"car_gas"}) if step < 90 else {"car_brake"}
        if step % 40 < 2:
            keys.add("mouse_left")
        return InputSample.of(keys, mouse_axes(-4.0, 0.0))

    game = ConfiguredGame(demo_config(tmp_path), input_source=ScriptedInput.autopilot(play))
    try:
        world = game.world
        from popecs.input import Car, Spaceship

        ship, car, pointer = (int(world.ids_with(kind)[0]) for kind in (Spaceship, Car, Cursor))
        game.run_steps(90)
        assert tuple(world.body(pointer).position) == pytest.approx((-4.0, 0.0))     # went to the mouse
        assert world.transform(ship).heading > 0.1                                    # turned left
        assert world.body(ship).speed > 3.0                                           # and thrust
        assert 0.5 < world.transform(car).heading < 1.5                               # steered left (about 1 rad)
        cv = world.body(car).velocity
        assert math.atan2(cv.y, cv.x) == pytest.approx(world.transform(car).heading, abs=1e-9)  # goes where it points
        assert world.body(car).speed > 4.0
        game.run_steps(60)
        assert world.body(car).speed < 0.5                                            # braked (S)
        state = InputState.of(world)
        assert not state.is_down("fire") and game.config.key_bindings.keys["fire"] == ("SPACE", "MOUSE_LEFT")
    finally:
        game.world.close()


@pytest.mark.parametrize("extra, key, message", [
    ('\n[prefabs.bad]\nlistener = { type = "spaceship", thrust = -3.0 }\n', "prefabs.bad.listener",
     "Spaceship.thrust must be >= 0, got -3.0"),
    ('\n[prefabs.bad]\nlistener = { type = "car", left_action = "car_lft" }\n', "prefabs.bad.listener.left_action",
     "unknown action 'car_lft' (did you mean 'car_left'?)"),
    ('\n[prefabs.bad]\nlistener = { type = "cursor", speed = 3.0 }\n', "prefabs.bad.listener",
     "listener 'cursor' has no setting 'speed'; settings: max_speed, min_move, clamp, face"),
    ('\n[prefabs.bad]\nlistener = { type = "rocket" }\n', "prefabs.bad.listener",
     "listener type 'rocket' is unknown; known types: hopper, arrow, scooter, car, spaceship, cursor"),
])
def test_bad_controls_in_a_world_toml_name_the_key_and_what_was_expected(tmp_path, extra, key, message):
    from popecs.config.errors import ConfigError
    from popecs.config.loader import load_config

    with pytest.raises(ConfigError) as err:
        load_config(demo_config(tmp_path, extra))
    text = str(err.value)
    assert key in text and message in text and "world.toml" in text


def test_a_misspelt_mouse_button_in_the_bindings_is_a_config_error(tmp_path):
    from popecs.config.errors import ConfigError
    from popecs.config.loader import load_config

    path = tmp_path / "world.toml"
    path.write_text(BASE + '\n[input.bindings]\nfire = ["SPACE", "mouse_rihgt"]\n')
    with pytest.raises(ConfigError, match=r"input\.bindings\.fire.*unknown key 'mouse_rihgt' "
                                          r"\(did you mean 'MOUSE_RIGHT'\?\)"):
        load_config(path)


def test_the_readme_text_s_toml_loads(tmp_path):
    import re

    from popecs.config.loader import load_config

    text = (SNIPPET.parent / "controls.md").read_text()
    body = re.search(r"```toml\n(.*?)```", text, re.S).group(1)
    path = tmp_path / "world.toml"
    path.write_text(BASE + body)
    cfg = load_config(path)
    assert cfg.key_bindings.keys["fire"] == ("SPACE", "MOUSE_LEFT")
    assert {p["listener"]["type"] for p in cfg.prefabs.values()} == {"spaceship", "car", "cursor"}
