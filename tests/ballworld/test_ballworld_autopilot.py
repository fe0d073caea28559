"""The autopilot's compiled look-ahead counts exactly what the numpy reference counts over every ball in sight."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from games.ballworld import _kernels
from games.ballworld import autopilot as ap
from games.ballworld import autopilot_reference as ref
from popecs.ecs.components import Player
from popecs.input.listeners import Hopper

from ballworld_helpers import make_game


def _pilot_state(game):
    world = game.world
    player = world.first(Player)
    return world, player, world.try_component(player, Hopper)


def _shake(world, rng):
    """Random ball velocities (and some balls dropped around the player) so that touches and near misses happen."""
    cols = world.columns
    moving = np.flatnonzero(~cols.fixed)
    cols.vel[moving] = rng.normal(0, 4, (len(moving), 2))
    prow = world.row_of(world.first(Player))
    close = moving[np.argsort(np.abs(cols.pos[moving, 0] - cols.pos[prow, 0]))[:40]]
    close = close[close != prow]
    cols.pos[close, 0] = cols.pos[prow, 0] + rng.uniform(-4, 4, len(close))
    cols.pos[close, 1] = rng.uniform(world.border.ymin + 0.5, world.border.ymin + 6, len(close))


def _looked_at(world, player, hopper, prefilter=True):
    """How many balls the contact kernel predicted."""
    cols = world.columns
    px, py = ap.player_paths(world, player, hopper)
    prow = world.row_of(player)
    return _kernels.ball_contacts(
        cols.pos, cols.vel, cols.force_acc, cols.acc, cols.radius, cols.bounciness, cols.max_speed, cols.fixed,
        prow, px, py, ap._GROUPS, float(cols.radius[prow]), ap.PLAN_DT, ap.SIGHT, ap.MARGIN, float(world.border.ymin),
        prefilter)[2]


def _same_counts(world, player, hopper):
    want = ref.plan_counts(world, player, hopper)
    for prefilter in (True, False):
        got = ap.plan_counts(world, player, hopper, prefilter=prefilter)
        for name, a, b in zip(("jumps", "bumps", "hooped"), got, want, strict=True):
            assert np.array_equal(a, b), (name, prefilter, a, b)
    return want


@pytest.mark.parametrize(("seed", "balls"), [(0, 400), (1, 400), (2, 6000)])
def test_kernel_counts_match_the_reference_over_every_ball(seed, balls):
    """On random scenes the kernels (with and without their filters) count the reference's jumps, bumps and hoops."""
    rng = np.random.default_rng(seed)
    game = make_game(ap.autopilot, seed=seed, extra_balls=balls)
    try:
        touched_some = left_out = 0
        for _ in range(6):
            game.run_steps(int(rng.integers(5, 40)))
            world, player, hopper = _pilot_state(game)
            _shake(world, rng)
            jumps, bumps, _ = _same_counts(world, player, hopper)
            touched_some += int(jumps.any() or bumps.any())
            in_sight = len(ref.balls_in_sight(world, player))
            assert _looked_at(world, player, hopper, prefilter=False) == in_sight
            left_out += in_sight - _looked_at(world, player, hopper)
            assert np.array_equal(ap.predict(world, player, hopper), ref.predict(world, player, hopper))
        assert touched_some, "no scene led to a touch: the comparison would be vacuous"
        assert left_out, "the reach filter left no ball out"
    finally:
        game.world.close()


def test_player_paths_match_the_reference_for_every_hopper_setting():
    """The compiled player paths are the reference's bit for bit: ceiling or none, chain limit or none, mid-hop."""
    game = make_game(ap.autopilot, seed=3, extra_balls=0)
    try:
        game.run_steps(50)
        world, player, hopper = _pilot_state(game)
        variants = [hopper, dataclasses.replace(hopper, ceiling=np.inf), dataclasses.replace(hopper, max_chain=0),
                    dataclasses.replace(hopper, hop_held=True, thrust_left=0.1, last_hop=world.time - 0.05),
                    dataclasses.replace(hopper, hop_wait=0.0, chain=1)]
        for variant in variants:
            got = ap.player_paths(world, player, variant)
            want = ref.player_paths(world, player, variant)
            assert got[0].shape == (ap.STEPS, len(ap.PLANS))
            assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1]), variant
        hopping = ap.player_paths(world, player, dataclasses.replace(hopper, hop_held=False, last_hop=-1e9))[1]
        assert hopping.max() > hopping[:, 0].max(), "no plan hopped: the comparison would miss the hop code"
    finally:
        game.world.close()


def test_kernel_looks_only_at_the_balls_that_can_reach_the_player():
    """With 6,000 balls, the contact kernel predicts a minority of them: the work follows the balls near the player."""
    game = make_game(ap.autopilot, seed=5, extra_balls=6000)
    try:
        game.run_steps(30)
        world, player, hopper = _pilot_state(game)
        looked = _looked_at(world, player, hopper)
        assert 0 < looked < 0.2 * len(world.columns)
        assert looked < len(ref.balls_in_sight(world, player))
    finally:
        game.world.close()


def test_headless_autopilot_run_decides_as_the_reference():
    """Step by step over a run, the kernels' plan scores are the reference's."""
    game = make_game(ap.autopilot, seed=7, extra_balls=300)
    try:
        for _ in range(40):
            game.run_steps(3)
            world, player, hopper = _pilot_state(game)
            assert np.array_equal(ap.predict(world, player, hopper), ref.predict(world, player, hopper))
    finally:
        game.world.close()
