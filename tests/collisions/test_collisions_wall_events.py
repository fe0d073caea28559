"""Walls fire rule-handler events like bodies do: enter / stay / exit, either order, bulk or one pair, saved state."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.collisions import CollisionHandlerError, ContactEvents, Wall
from popecs.ecs import BodySpec, tag
from popecs.ecs.persist import dumps, loads, state_digest
from popecs.physics import Border, Gravity

Ball = tag("Ball")
Rock = tag("Rock")


class Log:
    def __init__(self) -> None:
        self.calls: list[tuple] = []

    def __call__(self, world, contact) -> None:
        self.calls.append((contact.phase, contact.entity_a, contact.entity_b, contact.normal, round(contact.depth, 9)))


def floor_world(make_sim, bounciness: float = 0.0):
    """A ball dropped onto a floor wall (top face at y = 0) under gravity, and a rock far off."""
    sim = make_sim(border=Border.sized(20, 20, (-10, -10)))
    sim.world.add_force("gravity", Gravity(9.8))
    floor = sim.collisions.add_wall(-5, -1, 5, 0, bounciness=bounciness, name="floor")
    ball = sim.world.spawn(Ball(), body=BodySpec(position=(0, 1.0), radius=0.5, bounciness=bounciness,
                                                 forces=("gravity",), max_speed=30))
    sim.world.spawn(Rock(), body=BodySpec(position=(8, 8), radius=0.5, fixed=True))
    return sim, floor, ball


def test_a_ball_resting_on_a_wall_enters_once_stays_and_exits_when_knocked_away(make_sim):
    sim, floor, ball = floor_world(make_sim)
    enter, stay, exit_ = Log(), Log(), Log()
    sim.collisions.on(Ball, Wall, enter)
    sim.collisions.on_stay(Ball, Wall, stay)
    sim.collisions.on_exit(Ball, Wall, exit_)
    sim.step(360)
    assert [c[:3] for c in enter.calls] == [("enter", ball, floor)]
    assert enter.calls[0][3] == (0.0, -1.0)          # from the ball down into the floor
    assert enter.calls[0][4] > 0                       # it went in before it was put back
    assert len(stay.calls) > 300 and exit_.calls == []
    assert all(c[3] == (0.0, -1.0) for c in stay.calls)
    assert sim.world.transform(ball).position.y == pytest.approx(0.5, abs=0.01)
    sim.world.velocity(ball).value = (0.0, 10.0)
    sim.step(20)
    assert [c[:3] for c in exit_.calls] == [("exit", ball, floor)]
    assert len(enter.calls) == 1


def test_wall_first_rules_get_the_wall_as_entity_a_and_the_normal_reversed(make_sim):
    sim, floor, ball = floor_world(make_sim)
    got: list[ContactEvents] = []
    sim.collisions.on(Wall, Ball, lambda world, events: got.append(events), bulk=True)
    rock_log = Log()
    sim.collisions.on(Rock, Wall, rock_log)  # the rock never meets a wall
    sim.step(120)
    (events,) = got
    assert events.entity_a.tolist() == [floor] and events.entity_b.tolist() == [ball]
    assert events.row_a.tolist() == [-1] and events.row_b.tolist() == [sim.world.row_of(ball)]
    np.testing.assert_array_equal(events.normal, [[0.0, 1.0]])   # from the wall up to the ball
    assert rock_log.calls == []


def test_bulk_and_one_pair_wall_rules_see_the_same_events(make_sim):
    def run(bulk: bool):
        sim = make_sim(border=Border.sized(20, 20, (-10, -10)))
        sim.world.add_force("gravity", Gravity(6.0))
        for box in ((-9, -9, 9, -8), (-9, -9, -8, 9), (8, -9, 9, 9), (-2, -3, 2, -2.5)):
            sim.collisions.add_wall(*box, bounciness=0.7)
        rng = np.random.default_rng(11)
        for _ in range(30):
            sim.world.spawn(Ball(), body=BodySpec(position=(rng.uniform(-7, 7), rng.uniform(-6, 6)),
                                                  velocity=tuple(rng.normal(0, 6, 2)), radius=rng.uniform(0.2, 0.6),
                                                  bounciness=0.8, forces=("gravity",), max_speed=40))
        seen: list[tuple] = []

        def pair(world, c):
            seen.append((world.step_count, c.phase, c.entity_a, c.entity_b, c.normal, round(c.depth, 9)))

        def many(world, events):
            for c in events:
                pair(world, c)

        for phase in ("enter", "stay", "exit"):
            sim.collisions.on(Ball, Wall, many if bulk else pair, phase=phase, bulk=bulk)
        sim.step(600)
        return seen, sim.world.columns.column("pos").copy()

    (pair_seen, pair_pos), (bulk_seen, bulk_pos) = run(False), run(True)
    assert pair_seen == bulk_seen
    assert {s[1] for s in pair_seen} == {"enter", "stay", "exit"} and len(pair_seen) > 200
    np.testing.assert_array_equal(pair_pos, bulk_pos)


def test_wall_contacts_survive_a_save_and_a_deleted_ball_gets_no_exit(make_sim):
    sim, _, ball = floor_world(make_sim)
    enter, exit_ = Log(), Log()
    sim.collisions.on(Ball, Wall, enter)
    sim.collisions.on_exit(Ball, Wall, exit_)
    sim.step(240)
    saved = sim.collisions._touching_state()
    assert saved and all(k < 0 for k in saved)      # wall pairs saved apart from body pairs
    data, digest = dumps(sim.world), state_digest(sim.world)
    sim.step(30)
    loads(sim.world, data)                          # back to the save: the wall contact comes back too
    assert state_digest(sim.world) == digest and sim.collisions._touching_state() == saved
    sim.step(5)
    assert len(enter.calls) == 1                    # still touching: no second enter
    sim.world.delete(ball)
    sim.step(5)
    assert exit_.calls == []


def test_a_raising_wall_handler_names_the_wall(make_sim):
    sim, floor, ball = floor_world(make_sim)

    def boom(world, contact):
        raise RuntimeError("cracked")

    sim.collisions.on(Ball, Wall, boom)
    with pytest.raises(CollisionHandlerError) as info:
        sim.step(120)
    err = info.value
    assert (err.entity_a, err.entity_b, err.type_a, err.type_b) == (ball, floor, Ball, Wall)
    assert f"Wall wall {floor}" in str(err) and f"Ball entity {ball}" in str(err) and "cracked" in str(err)


def test_wall_with_wall_is_refused(make_sim):
    sim = make_sim()
    with pytest.raises(TypeError, match="Wall with Wall"):
        sim.collisions.on(Wall, Wall, lambda world, c: None)
