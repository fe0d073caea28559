"""Typed rule handlers: enter/stay/exit, ordering of the pair, deletes in the step, sensors, errors."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.collisions import CollisionHandlerError
from popecs.ecs import BodySpec, Health, Player, Score, tag
from popecs.physics import Gravity

Ball = tag("Ball")
Hoop = tag("Hoop")
Ground = tag("Ground")


class Log:
    """Records (phase, entity_a, entity_b) for every call."""

    def __init__(self):
        self.calls = []

    def __call__(self, world, contact):
        self.calls.append((contact.phase, contact.entity_a, contact.entity_b))

    def count(self, phase):
        return sum(1 for c in self.calls if c[0] == phase)


def resting_ball(sim):
    """A ball under gravity resting on a fixed ground disc."""
    sim.world.add_force("gravity", Gravity(9.8))
    ground = sim.world.spawn(Ground(), body=BodySpec(position=(0, -3), radius=2.0, fixed=True))
    ball = sim.world.spawn(Ball(), body=BodySpec(position=(0, -0.5), radius=0.5, bounciness=0.0,
                                                 forces=("gravity",), max_speed=20))
    return ground, ball


def test_resting_contact_fires_enter_once_and_exit_once(make_sim):
    sim = make_sim()
    ground, ball = resting_ball(sim)
    enter, stay, exit_ = Log(), Log(), Log()
    sim.collisions.on(Ball, Ground, enter)
    sim.collisions.on_stay(Ball, Ground, stay)
    sim.collisions.on_exit(Ball, Ground, exit_)
    sim.step(600)
    assert enter.calls == [("enter", ball, ground)]
    assert exit_.calls == []
    assert stay.count("stay") > 500
    # the ball rests: it neither sinks in nor leaves
    dist = np.hypot(*(np.array(list(sim.world.transform(ball).position))
                      - np.array(list(sim.world.transform(ground).position))))
    assert dist == pytest.approx(2.5, abs=0.01)
    sim.world.velocity(ball).value = (0.0, 15.0)  # knock it away
    sim.step(30)
    assert exit_.calls == [("exit", ball, ground)]
    assert len(enter.calls) == 1


def test_entities_come_in_registered_order_with_normal_from_a_to_b(make_sim):
    sim = make_sim()
    ball = sim.world.spawn(Ball(), body=BodySpec(position=(0.6, 0), radius=0.5))
    player = sim.world.spawn(Player(), body=BodySpec(position=(0, 0), radius=0.5))
    seen = []
    sim.collisions.on(Player, Ball, lambda world, c: seen.append(c))
    sim.collisions.on(Ball, Player, lambda world, c: seen.append(c))
    sim.step()
    assert [(c.entity_a, c.entity_b) for c in seen] == [(player, ball), (ball, player)]
    assert seen[0].normal == pytest.approx((1.0, 0.0))
    assert seen[1].normal == pytest.approx((-1.0, 0.0))
    assert seen[0].depth == pytest.approx(0.4)
    assert seen[0].type_a is Player and seen[0].type_b is Ball


def test_same_type_rule_gets_each_pair_once(make_sim):
    sim = make_sim()
    a = sim.world.spawn(Ball(), body=BodySpec(position=(0, 0), radius=0.5))
    b = sim.world.spawn(Ball(), body=BodySpec(position=(0.5, 0), radius=0.5))
    log = Log()
    sim.collisions.on(Ball, Ball, log)
    sim.step()
    assert log.calls == [("enter", a, b)]


def test_handler_deletes_inside_the_step_and_deleted_entity_gets_no_more_events(make_sim):
    sim = make_sim()
    player = sim.world.spawn(Player(), Score(), Health(), body=BodySpec(position=(0, 0), radius=0.6, absorber=True))
    balls = [sim.world.spawn(Ball(), body=BodySpec(position=(0.5 * (k + 1), 0), radius=0.5)) for k in range(2)]
    log = Log()

    def eat(world, contact):
        world.component(contact.entity_a, Score).add(1)
        world.component(contact.entity_a, Health).damage(1, world.time)
        world.delete_later(contact.entity_b)
        log(world, contact)

    sim.collisions.on(Player, Ball, eat)
    late = Log()
    sim.collisions.on(Player, Ball, late)  # a second rule on the same pair: the ball is already pending delete
    sim.collisions.on_exit(Player, Ball, late)
    sim.step()
    assert [c[2] for c in log.calls] == balls
    assert late.calls == []
    assert sim.world.component(player, Score).value == 2
    assert sim.world.component(player, Health).value == 4.0  # the second hit fell in the 0.3 s safe-wait
    assert not any(sim.world.exists(b) for b in balls)
    assert len(sim.world.columns) == 1
    sim.step(10)
    assert len(log.calls) == 2 and late.calls == []


def test_handler_can_spawn_later(make_sim):
    sim = make_sim()
    sim.world.spawn(Player(), body=BodySpec(position=(0, 0), radius=0.5))
    sim.world.spawn(Ball(), body=BodySpec(position=(0.5, 0), radius=0.5))
    sim.collisions.on(Player, Ball, lambda world, c: world.spawn_later(Hoop(), body=BodySpec(position=(5, 5))))
    sim.step()
    assert len(list(sim.world.query(Hoop))) == 1


def test_sensor_gets_events_but_no_response(make_sim):
    sim = make_sim()
    hoop = sim.world.spawn(Hoop(), body=BodySpec(position=(0, 0), radius=1.0, extra={"solid": False}))
    player = sim.world.spawn(Player(), body=BodySpec(position=(-2, 0), velocity=(2, 0), radius=0.5, max_speed=5))
    enter, exit_ = Log(), Log()
    sim.collisions.on(Player, Hoop, enter)
    sim.collisions.on_exit(Player, Hoop, exit_)
    sim.step(240)  # 2 s: the player passes right through
    assert sim.world.velocity(player).x == pytest.approx(2.0)
    assert sim.world.transform(player).position.x == pytest.approx(2.0, abs=0.05)
    assert enter.calls == [("enter", player, hoop)] and exit_.calls == [("exit", player, hoop)]
    assert sim.collisions.stats.physical == 0


def test_layers_decide_which_pairs_meet(make_sim):
    sim = make_sim()
    ball_spec = dict(radius=0.5, layer=0b01, mask=0b10)        # balls meet the player, not each other
    sim.world.spawn(Ball(), body=BodySpec(position=(0, 0), **ball_spec))
    sim.world.spawn(Ball(), body=BodySpec(position=(0.5, 0), **ball_spec))
    log = Log()
    sim.collisions.on(Ball, Ball, log)
    sim.step()
    assert log.calls == [] and sim.collisions.stats.pairs == 0
    sim.world.spawn(Player(), body=BodySpec(position=(0.25, 0.3), radius=0.5, layer=0b10, mask=0b01))
    sim.collisions.on(Player, Ball, log)
    sim.step()
    assert log.count("enter") == 2


def _crash_world(make_sim, raising: bool):
    sim = make_sim(separation=0.5)  # half of each overlap left: the pairs still touch on the next step
    player = sim.world.spawn(Player(), body=BodySpec(position=(0, 0), velocity=(1, 0), radius=0.5))
    ball = sim.world.spawn(Ball(), body=BodySpec(position=(0.8, 0), velocity=(-1, 0), radius=0.5))
    other = sim.world.spawn(Ball(), body=BodySpec(position=(-0.8, 0), radius=0.5))
    calls = []

    def handler(world, contact):
        calls.append(contact.entity_b)
        if raising and contact.entity_b == ball and len(calls) == 1:
            raise ZeroDivisionError("boom")

    sim.collisions.on(Player, Ball, handler)
    return sim, player, ball, other, calls


def test_raising_handler_names_the_pair_and_leaves_the_world_consistent(make_sim):
    sim, player, ball, other, calls = _crash_world(make_sim, raising=True)
    twin, *_ = _crash_world(make_sim, raising=False)
    with pytest.raises(CollisionHandlerError) as info:
        sim.step()
    err = info.value
    assert isinstance(err.__cause__, ZeroDivisionError)
    assert (err.entity_a, err.entity_b, err.type_a, err.type_b, err.phase) == (player, ball, Player, Ball, "enter")
    for word in (f"entity {player}", f"entity {ball}", "Player", "Ball", "enter", "boom"):
        assert word in str(err)
    # the physical response was complete before the handler ran: same columns as the twin without the error
    twin.step()
    for name in ("pos", "vel"):
        np.testing.assert_array_equal(sim.world.columns.column(name), twin.world.columns.column(name))
    # the event cut short by the error is delivered on the next step, the failing one is not repeated
    assert calls == [ball]
    sim.world.time += 1 / 120
    sim.world.flush()
    for system in sim.systems:
        if system is sim.collisions:
            system.process(1 / 120)
    assert calls == [ball, other]


def test_registry_validates_what_it_is_given(make_sim):
    sim = make_sim()
    with pytest.raises(ValueError, match="phase"):
        sim.collisions.on(Player, Ball, lambda w, c: None, phase="during")
    with pytest.raises(TypeError, match="class"):
        sim.collisions.on("Player", Ball, lambda w, c: None)
    with pytest.raises(TypeError, match="callable"):
        sim.collisions.on(Player, Ball, 3)

    @sim.collisions.on_enter(Player, Ball)
    def decorated(world, contact):
        pass

    assert sim.collisions.rules[-1].handler is decorated
    assert sim.collisions.remove(decorated) == 1
