"""The autopilot looks ahead only over the balls near the player, scoring exactly as over all of them."""
from __future__ import annotations

import numpy as np
import pytest

from games.ballworld import autopilot as ap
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


@pytest.mark.parametrize(("seed", "balls"), [(0, 400), (1, 400), (2, 6000)])
def test_look_ahead_over_near_balls_scores_exactly_like_all_balls(seed, balls):
    """On random scenes the prefiltered look-ahead gives bit-identical plan scores and the same actions."""
    rng = np.random.default_rng(seed)
    game = make_game(ap.autopilot, seed=seed, extra_balls=balls)
    try:
        touched_some = left_out = 0
        for _ in range(6):
            game.run_steps(int(rng.integers(5, 40)))
            world, player, hopper = _pilot_state(game)
            _shake(world, rng)
            full = ap._predict(world, player, hopper, prefilter=False)
            fast = ap._predict(world, player, hopper)
            assert np.array_equal(full, fast), (full, fast)
            base = ap.PROGRESS * np.array([p[0] for p in ap.PLANS], float)
            touched_some += int(not np.array_equal(full, base))
            in_sight = ap._balls_in_reach(world, player, hopper, prefilter=False)
            in_reach = ap._balls_in_reach(world, player, hopper)
            assert set(in_reach.tolist()) <= set(in_sight.tolist())
            left_out += len(in_sight) - len(in_reach)
        assert touched_some, "no scene led to a touch: the comparison would be vacuous"
        assert left_out, "the reach filter left no ball out"
    finally:
        game.world.close()


def test_step_boxes_leave_out_most_ball_steps():
    """Pass 2 tests only the (step, ball) pairs inside the player's box, a small part of all of them."""
    rng = np.random.default_rng(5)
    game = make_game(ap.autopilot, seed=5, extra_balls=6000)
    try:
        game.run_steps(30)
        world, player, hopper = _pilot_state(game)
        _shake(world, rng)
        assert len(ap._balls_in_reach(world, player, hopper)) >= ap.BOX_MIN  # enough balls for the boxes to be used
        seen: list[np.ndarray] = []
        real = ap._near_steps

        def spy(p_steps, b_steps, reach):
            out = real(p_steps, b_steps, reach)
            seen.append(out)
            return out

        ap._near_steps = spy
        try:
            ap._predict(world, player, hopper)
        finally:
            ap._near_steps = real
        assert len(seen) == 1
        near_at = seen[0]
        assert near_at.shape[0] == int(ap.HORIZON / ap.PLAN_DT)
        assert 0 < near_at.sum() < 0.7 * near_at.size
    finally:
        game.world.close()


def test_headless_autopilot_run_decides_as_before():
    """Step by step over a run, the autopilot's actions with and without the filters agree."""
    game = make_game(ap.autopilot, seed=7, extra_balls=300)
    try:
        for _ in range(40):
            game.run_steps(3)
            world, player, hopper = _pilot_state(game)
            assert np.array_equal(ap._predict(world, player, hopper, prefilter=False),
                                  ap._predict(world, player, hopper))
    finally:
        game.world.close()
