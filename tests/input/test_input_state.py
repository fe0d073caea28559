"""InputState: held actions, since when, for how long, and this step's edges, as plain world data."""
from __future__ import annotations

import json

import pytest

from popecs.ecs import World
from popecs.ecs.persist import state_digest
from popecs.input import InputSample, InputState, InputSystem, ScriptedInput
from popecs.loop.game import Game


def test_edges_since_and_hold_times():
    s = InputState()
    s.update(InputSample.of(["up"]), 1.0)
    assert s.pressed("up") and s.is_down("up") and s.since("up") == 1.0 and s.held_for("up") == 0.0
    s.update(InputSample.of(["up", "left"]), 1.5)
    assert not s.pressed("up") and s.pressed("left")
    assert s.held_for("up") == 0.5
    s.update(InputSample.of(["left"]), 2.0)
    assert s.released("up") and not s.is_down("up") and s.since("up") is None
    assert s.last_hold("up") == 1.0 and s.held_for("up") == 0.0
    assert s.down_actions == {"left"}
    assert s.any_down(["up", "left"]) and not s.any_down(["up", "hop"])


def test_axes_are_kept_and_checked():
    s = InputState()
    s.update(InputSample.of([], {"move_x": 0.5, "move_y": 0.0}), 0.0)
    assert s.axis("move_x") == 0.5 and s.axis("move_y") == 0.0 and s.axis("nope") == 0.0
    with pytest.raises(ValueError, match="axis 'move_x' must be finite"):
        InputSample.of([], {"move_x": float("nan")})


def test_state_lives_in_world_resources_as_plain_data_and_enters_the_digest():
    def run(script):
        world = World(seed=3)
        game = Game(world, step=0.01)
        game.add_system(InputSystem(world, ScriptedInput.steps(script)))
        game.run_steps(5)
        digest = state_digest(world)
        world.close()
        return world, digest

    world, d1 = run([(2, "fire", 1)])
    json.dumps(world.resources)  # plain data
    assert world.resources["input"]["last_hold"] == {"fire": pytest.approx(0.01)}
    _, d2 = run([(2, "fire", 1)])
    _, d3 = run([(2, "fire", 2)])
    assert d1 == d2 != d3


def test_sampled_once_per_step_in_simulation_time():
    world = World()
    calls = []
    game = Game(world, step=0.05)
    system = game.add_system(InputSystem(world, ScriptedInput.autopilot(lambda w, step: calls.append(step) or ["up"])))
    game.advance(0.05 * 3 + 0.01)
    assert calls == [0, 1, 2]
    assert system.state.held_for("up") == pytest.approx(0.1)
    world.close()
