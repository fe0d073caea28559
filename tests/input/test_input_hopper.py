"""The hopper listener (Pop's cListenerHopper) under real gravity, integration and a floor."""
from __future__ import annotations

import pytest

from popecs.ecs.persist import dumps, loads, state_digest
from popecs.input import Hopper, ScriptedInput

from tests.input.conftest import DT

HOP_STEPS = round(0.2 / DT)   # hop_time in steps (24)
WAIT_STEPS = round(0.4 / DT)  # hop_wait in steps (48)


def test_tap_up_rises_then_falls_back_to_the_ground(rig_factory):
    rig = rig_factory(ScriptedInput.steps([(0, "up", 10)]))
    heights = rig.run(240)
    assert max(heights) > 0.2
    assert heights[0] > 0.0  # thrust beats gravity from the first step
    assert heights[-1] == pytest.approx(0.0, abs=1e-12)
    assert rig.body.velocity.y == pytest.approx(0.0, abs=1e-9)


def test_space_hop_action_hops_like_up(rig_factory):
    a = rig_factory(ScriptedInput.steps([(0, "up", 10)])).run(60)
    b = rig_factory(ScriptedInput.steps([(0, "hop", 10)])).run(60)
    assert a == b


@pytest.mark.parametrize("extra", [1, 10, 100])
def test_holding_longer_than_hop_time_gives_no_more_height(rig_factory, extra):
    exact = max(rig_factory(ScriptedInput.steps([(0, "up", HOP_STEPS)])).run(200))
    longer = max(rig_factory(ScriptedInput.steps([(0, "up", HOP_STEPS + extra)])).run(200))
    shorter = max(rig_factory(ScriptedInput.steps([(0, "up", HOP_STEPS // 2)])).run(200))
    assert longer == pytest.approx(exact, abs=1e-9)
    assert shorter < exact - 0.1


def test_partial_last_step_caps_total_thrust(rig_factory):
    # hop_time that is not a whole number of steps still gives exactly hop_time of thrust
    hopper = Hopper(hop_time=0.2 + DT / 2)
    exact = max(rig_factory(ScriptedInput.steps([(0, "up", HOP_STEPS + 1)]), hopper=hopper).run(200))
    longer = max(rig_factory(ScriptedInput.steps([(0, "up", HOP_STEPS + 30)]),
                             hopper=Hopper(hop_time=0.2 + DT / 2)).run(200))
    base = max(rig_factory(ScriptedInput.steps([(0, "up", HOP_STEPS)])).run(200))
    assert longer == pytest.approx(exact, abs=1e-9)
    assert exact > base


def test_second_tap_after_the_wait_adds_height_in_mid_air(rig_factory):
    single = rig_factory(ScriptedInput.steps([(0, "up", HOP_STEPS)]))
    single_heights = single.run(300)
    second_at = WAIT_STEPS + 12  # 0.5 s: well after the wait, still in the air
    assert single_heights[second_at - 1] > 0.5
    double = rig_factory(ScriptedInput.steps([(0, "up", HOP_STEPS), (second_at, "up", HOP_STEPS)]))
    double_heights = double.run(300)
    assert double_heights[:second_at] == single_heights[:second_at]
    assert max(double_heights) > max(single_heights) + 0.5
    assert double.input.world.component(double.player, Hopper).hops == 2


def test_second_tap_before_the_wait_adds_nothing(rig_factory):
    single = rig_factory(ScriptedInput.steps([(0, "up", HOP_STEPS)])).run(300)
    early = rig_factory(ScriptedInput.steps([(0, "up", HOP_STEPS), (HOP_STEPS + 12, "up", HOP_STEPS)]))
    assert early.run(300) == single
    assert early.world.component(early.player, Hopper).hops == 1


def test_releasing_ends_the_hop_and_the_wait_counts_from_its_start(rig_factory):
    # a tap, then a press exactly hop_wait after the first one starts a new hop
    rig = rig_factory(ScriptedInput.steps([(0, "up", 5), (WAIT_STEPS, "up", 5)]))
    rig.run(WAIT_STEPS + 1)
    assert rig.world.component(rig.player, Hopper).hops == 2


def test_no_key_means_no_walking(rig_factory):
    rig = rig_factory(ScriptedInput.steps([]))
    rig.body.velocity = (3.0, 0.0)
    rig.run(30)
    assert rig.body.velocity.x == 0.0
    assert rig.body.position.x == pytest.approx(5.0, abs=1e-12)


@pytest.mark.parametrize("action, sign", [("right", 1), ("left", -1)])
def test_left_right_walk_at_walk_speed(rig_factory, action, sign):
    rig = rig_factory(ScriptedInput.steps([(0, action, 60)]))
    rig.run(60)
    assert rig.body.velocity.x == pytest.approx(sign * 6.0)
    assert rig.body.position.x == pytest.approx(5.0 + sign * 6.0 * 60 * DT)
    rig.run(1)
    assert rig.body.velocity.x == 0.0  # released: stops at once


def test_left_and_right_together_cancel(rig_factory):
    rig = rig_factory(ScriptedInput.steps([(0, "left", 30), (0, "right", 30)]))
    rig.run(30)
    assert rig.body.position.x == pytest.approx(5.0)


def test_tunables_change_the_motion(rig_factory):
    rig = rig_factory(ScriptedInput.steps([(0, "right", 60)]), hopper=Hopper(walk_speed=2.5))
    rig.run(60)
    assert rig.body.velocity.x == pytest.approx(2.5)
    weak = max(rig_factory(ScriptedInput.steps([(0, "up", 24)]), hopper=Hopper(hop_acceleration=20.0)).run(60))
    assert weak == pytest.approx(0.0, abs=1e-12)  # thrust below gravity never lifts off


def test_hopper_sets_own_acceleration_and_leaves_gravity_a_force(rig_factory):
    rig = rig_factory(ScriptedInput.steps([(0, "up", 5)]))
    rig.run(1)
    cols, row = rig.world.columns, rig.world.row_of(rig.player)
    assert tuple(cols.acc[row]) == (0.0, 60.0)
    assert tuple(cols.force_acc[row]) == (0.0, -25.0)
    rig.run(10)
    assert tuple(cols.acc[rig.world.row_of(rig.player)]) == (0.0, 0.0)


def test_save_mid_hop_and_resume_gives_the_same_run(rig_factory):
    script = [(0, "up", 40), (0, "right", 90), (70, "up", 10)]
    straight = rig_factory(ScriptedInput.steps(script))
    straight.run(150)
    interrupted = rig_factory(ScriptedInput.steps(script))
    interrupted.run(12)
    data = dumps(interrupted.world)
    resumed = rig_factory(ScriptedInput.steps(script))
    loads(resumed.world, data)
    resumed.run(150 - 12)
    assert state_digest(resumed.world) == state_digest(straight.world)


def test_bad_tunables_are_refused():
    with pytest.raises(ValueError, match=r"Hopper\.walk_speed"):
        Hopper(walk_speed=-1)
