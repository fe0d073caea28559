"""Arrow and scooter listeners, listener configuration, and the listener system's reach."""
from __future__ import annotations

import math

import pytest

from popecs.ecs import ComponentValueError, Player, World
from popecs.ecs.persist import dumps, loads, state_digest
from popecs.input import Arrow, Hopper, Scooter, ScriptedInput, input_plugin, listener_from_config
from popecs.loop.game import Game
from popecs.physics import Border

DT = 1.0 / 100.0


def free_rig(listener, script, **body):
    """A gravity-free world 100 x 100 with one listener body at its centre."""
    world = World(border=Border(-50, -50, 50, 50))
    spec = dict(position=(0.0, 0.0), radius=0.5, max_speed=100.0, edge="clamp")
    spec.update(body)
    e = world.spawn(Player(), listener, body=spec)
    game = Game(world, step=DT)
    input_plugin(game, ScriptedInput.steps(script))
    return game, world, e


def test_arrow_moves_in_four_directions_and_stops():
    game, world, e = free_rig(Arrow(speed=4.0), [(0, "up", 50), (50, "left", 50)])
    game.run_steps(50)
    assert tuple(world.body(e).position) == pytest.approx((0.0, 2.0))
    assert world.transform(e).heading == pytest.approx(math.pi / 2)
    game.run_steps(50)
    assert tuple(world.body(e).position) == pytest.approx((-2.0, 2.0))
    game.run_steps(1)
    assert tuple(world.body(e).velocity) == (0.0, 0.0)
    world.close()


def test_arrow_diagonal_is_normalised_and_accelerate_mode():
    game, world, e = free_rig(Arrow(speed=1.0), [(0, "up", 10), (0, "right", 10)])
    game.run_steps(5)
    assert world.body(e).speed == pytest.approx(1.0)
    world.close()
    game, world, e = free_rig(Arrow(mode="accelerate", acceleration=2.0), [(0, "right", 100)])
    game.run_steps(100)
    assert world.body(e).velocity.x == pytest.approx(2.0)
    game.run_steps(10)
    assert world.body(e).velocity.x == pytest.approx(2.0)  # coasts: no key, no acceleration
    world.close()


def test_scooter_turns_thrusts_and_brakes():
    game, world, e = free_rig(Scooter(turn_rate=math.pi / 2, thrust=10.0, brake=5.0),
                              [(0, "up", 100), (100, "left", 100), (200, "down", 200)])
    game.run_steps(100)
    b = world.body(e)
    assert b.velocity.x == pytest.approx(10.0) and b.velocity.y == pytest.approx(0.0, abs=1e-12)
    game.run_steps(100)  # a quarter turn left: the velocity turns with the heading
    assert world.transform(e).heading == pytest.approx(math.pi / 2)
    assert tuple(b.velocity) == pytest.approx((0.0, 10.0), abs=1e-9)
    game.run_steps(200)  # braking 5/s from 10 stops after 2 s and never reverses
    assert b.speed == 0.0
    world.close()


def test_listener_from_config():
    h = listener_from_config({"type": "hopper", "walk_speed": 8, "hop_acceleration": 70}, "game.toml")
    assert isinstance(h, Hopper) and h.walk_speed == 8 and h.hop_acceleration == 70
    assert isinstance(listener_from_config({"type": "Scooter", "thrust": 3}), Scooter)
    with pytest.raises(ComponentValueError,
                       match=r"game\.toml: listener type 'jumper' is unknown; known types: hopper, arrow, scooter"):
        listener_from_config({"type": "jumper"}, "game.toml")
    with pytest.raises(ComponentValueError,
                       match=r"game\.toml: listener 'hopper' has no setting 'walkspeed'; settings: walk_speed"):
        listener_from_config({"type": "hopper", "walkspeed": 6}, "game.toml")
    with pytest.raises(ComponentValueError, match=r"game.toml: Hopper.hop_time"):
        listener_from_config({"type": "hopper", "hop_time": -1}, "game.toml")
    with pytest.raises(ComponentValueError, match=r"Arrow\.mode"):
        Arrow(mode="teleport")


def test_listener_without_body_is_ignored_and_components_save():
    world = World()
    world.spawn(Hopper())
    e = world.spawn(Scooter(thrust=2.5), body=dict(max_speed=10.0))
    game = Game(world, step=DT)
    input_plugin(game, ScriptedInput.steps([(0, "up", 20)]))
    game.run_steps(10)
    data, digest = dumps(world), state_digest(world)
    other = World()
    loads(other, data)
    assert state_digest(other) == digest
    assert other.component(e, Scooter).thrust == 2.5
    world.close()
    other.close()
