"""Car and spaceship listeners: Pop's turn-rate ramp, thrust with momentum kept, brake-then-reverse, heading follows
motion, the gamepad stick, and the bulk listen_many against one-entity listen."""
from __future__ import annotations

import math

import numpy as np
import pytest

from popecs.ecs import World
from popecs.ecs.system import System
from popecs.ecs.validate import ComponentValueError
from popecs.input import Car, Cursor, InputSample, ScriptedInput, Spaceship, input_plugin
from popecs.input.listeners import ListenerSystem, listener_from_config
from popecs.input.state import InputState
from popecs.loop.game import Game
from popecs.physics import Border

DT = 1.0 / 120.0


def make(listener, source, *, velocity=(0.0, 0.0), heading=0.0, dt=DT):
    """A game with one listener-driven body in an open 200 x 200 world (no forces)."""
    world = World(seed=0, border=Border(-100.0, -100.0, 100.0, 100.0))
    entity = world.spawn(listener, body=dict(position=(0.0, 0.0), velocity=velocity, heading=heading,
                                             radius=0.5, max_speed=1000.0, edge="clamp"))
    game = Game(world, step=dt)
    input_plugin(game, source)
    return game, Handle(world, entity)


class Handle:
    """The body's velocity, heading and row."""

    def __init__(self, world, entity):
        self.world, self.entity = world, entity

    @property
    def velocity(self):
        return self.world.body(self.entity).velocity

    @property
    def heading(self):
        return self.world.transform(self.entity).heading

    @property
    def row(self):
        return self.world.body(self.entity).row


def headings(game, body, steps):
    out = [body.heading]
    for _ in range(steps):
        game.step()
        out.append(body.heading)
    return np.array(out)


# -- spaceship ----------------------------------------------------------------------------------------
def test_spaceship_turn_rate_rises_from_a_fifth_pi_to_two_pi_after_a_tenth_of_a_second_held():
    game, ship = make(Spaceship(), ScriptedInput.steps([(0, "left", 1000)]))
    try:
        h = headings(game, ship, 60)  # 0.5 s of Left held from the first step
        rate = np.diff(h) / DT        # step k covers hold times [k dt, (k + 1) dt]
        at_005 = round(0.05 / DT)     # held 0.05 s: still the slow rate
        assert rate[at_005] == pytest.approx(0.2 * math.pi, rel=1e-9)
        assert np.allclose(rate[:12], 0.2 * math.pi, rtol=1e-9)       # all of the first 0.1 s
        assert np.allclose(rate[13:], 2.0 * math.pi, rtol=1e-9)       # held longer than 0.1 s: 2 pi rad/s
        assert rate[round(0.2 / DT)] == pytest.approx(2.0 * math.pi, rel=1e-9)
        assert ship.velocity.x == 0.0 and ship.velocity.y == 0.0      # turning alone does not move it
        # the angle after 0.5 s is the ramp's integral: 0.1 s slow, 0.4 s fast (not where steps fall)
        assert h[-1] == pytest.approx(0.2 * math.pi * 0.1 + 2.0 * math.pi * 0.4, rel=1e-9)
    finally:
        game.world.close()


@pytest.mark.parametrize("dt", [1.0 / 120.0, 1.0 / 60.0, 1.0 / 45.0])
def test_spaceship_turn_angle_after_a_hold_does_not_depend_on_the_step(dt):
    steps = round(0.45 / dt)
    game, ship = make(Spaceship(), ScriptedInput.steps([(0, "right", 10_000)]), dt=dt)
    try:
        game.run_steps(steps)
        held = steps * dt
        assert ship.heading == pytest.approx(-(0.2 * math.pi * 0.1 + 2.0 * math.pi * (held - 0.1)), rel=1e-9)
    finally:
        game.world.close()


def test_spaceship_thrusts_along_its_heading_and_keeps_its_momentum_when_turning():
    # 30 steps of Up at heading 0, then 60 steps of Left only: the velocity stays, the nose turns
    game, ship = make(Spaceship(thrust=10.0), ScriptedInput.steps([(0, "up", 30), (30, "left", 60)]))
    try:
        game.run_steps(30)
        assert ship.velocity.x == pytest.approx(10.0 * 30 * DT, rel=1e-9) and ship.velocity.y == 0.0
        v0 = (ship.velocity.x, ship.velocity.y)
        game.run_steps(60)
        assert (ship.velocity.x, ship.velocity.y) == v0        # momentum kept
        assert ship.heading > 1.0                              # it turned left (counter-clockwise)
        # thrust now pushes along the new heading
        state = InputState()
        state.update(InputSample.of({"up"}), 0.0)
        cols = game.world.columns
        Spaceship(thrust=10.0).listen(state, cols, ship.row, DT, 0.0)
        h = ship.heading
        assert tuple(cols.acc[ship.row]) == pytest.approx((10.0 * math.cos(h), 10.0 * math.sin(h)))
    finally:
        game.world.close()


def test_spaceship_down_thrusts_backward_and_both_keys_give_none():
    for actions, expected in (({"down"}, -4.0), ({"up", "down"}, 0.0), (set(), 0.0)):
        game, ship = make(Spaceship(thrust=10.0, reverse_thrust=4.0), ScriptedInput.autopilot(
            lambda world, step, a=actions: a))
        try:
            game.step()
            assert ship.velocity.x == pytest.approx(expected * DT) and ship.velocity.y == 0.0
        finally:
            game.world.close()


# -- car ----------------------------------------------------------------------------------------------
def test_car_brakes_to_a_stop_then_reverses_facing_forward():
    # rolling forward at 5 along +x; Down held: brake 10 stops it in 0.5 s, then it backs up at 5 / s**2
    game, car = make(Car(brake=10.0, reverse_acceleration=5.0), ScriptedInput.steps([(0, "down", 1000)]),
                     velocity=(5.0, 0.0))
    try:
        speeds = []
        for _ in range(120):
            game.step()
            speeds.append(car.velocity.x)
            assert car.velocity.y == 0.0 and car.heading == 0.0  # it still faces forward
        speeds = np.array(speeds)
        stop = int(np.argmax(speeds <= 0.0))
        assert speeds[stop] == 0.0                               # it stops exactly, never overshoots
        assert stop == pytest.approx(0.5 / DT, abs=1)            # after 5 / 10 s of braking
        assert np.all(np.diff(speeds[:stop + 1]) < 0)            # slowing all the way
        backing = speeds[stop + 1:]
        assert np.all(backing < 0) and np.all(np.diff(backing) < 0)  # then reversing, faster and faster
        assert np.allclose(np.diff(backing), -5.0 * DT)
    finally:
        game.world.close()


def test_car_up_while_rolling_backward_brakes_first():
    game, car = make(Car(brake=10.0, acceleration=3.0), ScriptedInput.steps([(0, "up", 1000)]), velocity=(-2.0, 0.0))
    try:
        game.run_steps(12)
        assert car.velocity.x == pytest.approx(-2.0 + 10.0 * 12 * DT)   # braking at 10, not accelerating at 3
        assert car.heading == 0.0
        game.run_steps(30)
        assert car.velocity.x > 0.0                                     # stopped, then forward at 3
    finally:
        game.world.close()


def test_car_heading_follows_its_motion():
    # knocked sideways (velocity +y while facing +x): the heading turns to the motion
    game, car = make(Car(), None, velocity=(0.0, 3.0))
    try:
        game.step()
        assert car.heading == pytest.approx(math.pi / 2)
        assert (car.velocity.x, car.velocity.y) == pytest.approx((0.0, 3.0))
    finally:
        game.world.close()
    # steering: the velocity turns with the heading, the speed stays
    game, car = make(Car(), ScriptedInput.steps([(0, "left", 50)]), velocity=(4.0, 0.0))
    try:
        for _ in range(50):
            game.step()
            vx, vy = car.velocity.x, car.velocity.y
            assert math.hypot(vx, vy) == pytest.approx(4.0)
            assert math.atan2(vy, vx) == pytest.approx(math.remainder(car.heading, 2 * math.pi), abs=1e-9)
        assert car.heading > 1.0
    finally:
        game.world.close()
    # reversing: the heading points against the motion (the car backs up facing forward)
    game, car = make(Car(), None, velocity=(-1.0, -1.0), heading=math.pi / 4 + 0.1)
    try:
        game.step()
        assert car.heading == pytest.approx(math.pi / 4)
        assert (car.velocity.x, car.velocity.y) == pytest.approx((-1.0, -1.0))
    finally:
        game.world.close()


# -- the gamepad stick ---------------------------------------------------------------------------------
def stick(x, y):
    return ScriptedInput.autopilot(lambda world, step: InputSample.of((), {"move_x": x, "move_y": y}))


def test_the_gamepad_stick_turns_and_thrusts_a_spaceship_by_its_lean():
    game, ship = make(Spaceship(thrust=10.0), stick(-0.5, 0.25))
    try:
        game.run_steps(12)
        assert ship.heading == pytest.approx(0.5 * 2.0 * math.pi * 12 * DT)  # leaning left half-way: pi rad/s
        assert ship.velocity.y > 0.0                                         # thrusting along a turning nose
    finally:
        game.world.close()
    game, ship = make(Spaceship(thrust=10.0), stick(0.0, 0.25))
    try:
        game.run_steps(12)
        assert ship.velocity.x == pytest.approx(0.25 * 10.0 * 12 * DT) and ship.heading == 0.0
    finally:
        game.world.close()
    game, ship = make(Spaceship(stick=False), stick(-0.5, 0.25))
    try:
        game.run_steps(12)
        assert ship.heading == 0.0 and ship.velocity.x == 0.0
    finally:
        game.world.close()


def test_the_gamepad_stick_drives_a_car_through_the_gamepad_source():
    from popecs.input import GlfwGamepad

    from types import SimpleNamespace

    # right a little, pushed fully up (+y is down on a pad)
    state = SimpleNamespace(buttons=[0] * 15, axes=[0.625, -1.0, 0.0, 0.0, -1.0, -1.0])
    pad = GlfwGamepad(0, get_state=lambda jid: state)
    game, car = make(Car(acceleration=10.0), pad)
    try:
        game.run_steps(24)
        assert car.heading < 0.0                       # steered right (clockwise)
        assert math.hypot(car.velocity.x, car.velocity.y) > 1.0   # and drove forward
        vx, vy = car.velocity.x, car.velocity.y
        assert math.atan2(vy, vx) == pytest.approx(car.heading, abs=1e-9)
    finally:
        game.world.close()


# -- configuration ------------------------------------------------------------------------------------
@pytest.mark.parametrize("table, message", [
    ({"type": "spaceship", "thrust": -1.0}, "Spaceship.thrust must be >= 0"),
    ({"type": "car", "turn_rate": "fast"}, "Car.turn_rate"),
    ({"type": "car", "grip": 2}, "has no setting 'grip'"),
    ({"type": "spaceship", "stick": "yes"}, "Spaceship.stick must be true or false"),
    ({"type": "cursor", "min_move": -0.1}, "Cursor.min_move must be >= 0"),
    ({"type": "cursor", "face": 1}, "Cursor.face must be true or false"),
])
def test_bad_settings_are_refused_with_what_was_expected(table, message):
    with pytest.raises(ComponentValueError, match=message.replace("(", r"\(")):
        listener_from_config(table, "ship.toml")


def test_configured_listeners_are_the_types_with_their_settings():
    ship = listener_from_config({"type": "spaceship", "thrust": 12.0, "left_action": "steer_left"})
    assert isinstance(ship, Spaceship) and ship.thrust == 12.0 and ship.left_action == "steer_left"
    assert ship.turn_rate == pytest.approx(2 * math.pi) and ship.turn_rate_start == pytest.approx(0.2 * math.pi)
    assert isinstance(listener_from_config({"type": "car"}), Car)


# -- bulk against one at a time ------------------------------------------------------------------------
class OneAtATime(System):
    """Runs each listener's one-entity listen() row by row (the reference for listen_many)."""

    priority = ListenerSystem.priority

    def __init__(self, world, kinds):
        super().__init__(world)
        self.kinds = kinds

    def process(self, dt):
        state = InputState.of(self.world)
        for kind in self.kinds:
            ids = self.world.ids_with(kind)
            for e in ids.tolist():
                comp = self.world.component(e, kind)
                row = self.world.body(e).row
                if kind.__name__ == "Cursor":
                    comp.listen(state, self.world.columns, row, dt, self.world.time, border=self.world.border)
                else:
                    comp.listen(state, self.world.columns, row, dt, self.world.time)


def crowd_world(n=300):
    rng = np.random.default_rng(3)
    world = World(seed=1, border=Border(-30.0, -30.0, 30.0, 30.0))
    for i in range(n):
        kind = i % 3
        if kind == 0:
            comp = Spaceship(thrust=float(rng.uniform(0, 20)), reverse_thrust=float(rng.uniform(0, 5)),
                             ramp_time=float(rng.choice([0.0, 0.1, 0.3])),
                             left_action=str(rng.choice(["left", "right"])), stick=bool(i % 2))
        elif kind == 1:
            comp = Car(acceleration=float(rng.uniform(1, 20)), brake=float(rng.uniform(1, 30)),
                       reverse_acceleration=float(rng.uniform(0, 8)), up_action=str(rng.choice(["up", "fire"])),
                       stick=bool(i % 2))
        else:
            comp = Cursor(max_speed=float(rng.uniform(1, 200)), min_move=float(rng.uniform(0, 0.5)),
                          clamp=bool(i % 2), face=bool(i % 4 == 2))
        world.spawn(comp, body=dict(position=tuple(rng.uniform(-25, 25, 2)), velocity=tuple(rng.uniform(-4, 4, 2)),
                                    heading=float(rng.uniform(-3, 3)), radius=float(rng.uniform(0.2, 1.0)),
                                    max_speed=50.0, edge="bounce"))
    return world


def scripted_inputs(world, step):
    """Keys, stick and mouse that change over time (the same for both runs)."""
    actions = {a for a, period in (("left", 37), ("right", 23), ("up", 17), ("down", 29), ("fire", 11))
               if (step // period) % 2}
    axes = {"move_x": math.sin(step * 0.05) if step % 90 > 45 else 0.0, "move_y": math.cos(step * 0.03) * 0.8}
    if step % 70 < 60:
        axes.update(mouse_x=40 * math.sin(step * 0.02), mouse_y=20 * math.cos(step * 0.045), mouse_in=1.0)
    return InputSample.of(actions, axes)


def test_bulk_listen_many_equals_one_entity_listen_bit_for_bit():
    from popecs.ecs.persist import state_digest
    kinds = (Car, Spaceship, Cursor)
    bulk_world, one_world = crowd_world(), crowd_world()
    bulk = Game(bulk_world, step=DT)
    input_plugin(bulk, ScriptedInput.autopilot(scripted_inputs), listener_types=kinds)
    one = Game(one_world, step=DT)
    input_plugin(one, ScriptedInput.autopilot(scripted_inputs), listeners=False)
    one.add_system(OneAtATime(one_world, kinds))
    try:
        for _ in range(4):
            bulk.run_steps(60)
            one.run_steps(60)
            for name in ("pos", "vel", "acc", "heading", "max_speed"):
                assert np.array_equal(getattr(bulk_world.columns, name), getattr(one_world.columns, name)), name
        assert state_digest(bulk_world) == state_digest(one_world)
        assert not np.allclose(bulk_world.columns.heading, crowd_world().columns.heading)  # they did move
    finally:
        bulk_world.close()
        one_world.close()


def test_settings_are_gathered_once_until_listeners_change_or_a_setting_is_assigned(monkeypatch):
    import popecs.input.vehicles as vehicles

    world = World(seed=0, border=Border(-100.0, -100.0, 100.0, 100.0))
    ships = [Spaceship(thrust=10.0) for _ in range(20)]
    ids = [world.spawn(s, body=dict(position=(i, 0.0), max_speed=1000.0)) for i, s in enumerate(ships)]
    game = Game(world, step=DT)
    input_plugin(game, ScriptedInput.steps([(0, "up", 1000)]))
    gathered = []
    real = vehicles._ship_settings
    monkeypatch.setattr(vehicles, "_ship_settings", lambda s: gathered.append(len(s)) or real(s))
    try:
        game.run_steps(10)
        assert gathered == [20]                       # once, not once a step
        ships[3].thrust = 0.0                         # a power-down at run time takes effect at once
        v_before = world.body(ids[3]).velocity.x
        game.run_steps(5)
        assert gathered == [20, 20]
        assert world.body(ids[3]).velocity.x == v_before
        assert world.body(ids[4]).velocity.x == pytest.approx(10.0 * 15 * DT)
        world.spawn(Spaceship(), body=dict(position=(50.0, 0.0)))  # a new ship: gathered again
        game.run_steps(1)
        assert gathered == [20, 20, 21]
    finally:
        world.close()


def test_a_saved_game_with_cars_ships_and_cursors_resumes_to_the_same_digest():
    from popecs.ecs import persist
    from popecs.ecs.persist import state_digest

    def game_of(world):
        game = Game(world, step=DT)
        input_plugin(game, ScriptedInput.autopilot(scripted_inputs), listener_types=(Car, Spaceship, Cursor))
        return game

    world = crowd_world(30)
    game = game_of(world)
    try:
        game.run_steps(100)
        saved = persist.dumps(world)
        game.run_steps(100)
        expected = state_digest(world)
    finally:
        world.close()
    world = World(seed=1, border=Border(-30.0, -30.0, 30.0, 30.0))
    try:
        persist.loads(world, saved)
        game = game_of(world)
        assert [type(c) for c in (world.component(int(e), Car) for e in world.ids_with(Car))] == [Car] * 10
        game.run_steps(100)
        assert state_digest(world) == expected
    finally:
        world.close()
