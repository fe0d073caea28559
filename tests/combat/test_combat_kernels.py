"""The armed system's fused kernels give exactly what the whole-array numpy passes they replace gave."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.collisions._team_kernels import teammate_pairs
from popecs.collisions.teams import teammates
from popecs.combat import _kernels
from popecs.combat.weapons import MISSILE, PLAIN, RUBBER


def hits_reference(ea, eb, kind, active):
    """The numpy selection of a step's hits the armed system used before :func:`_kernels.shot_hits`."""
    key = (ea << 32) | eb
    rubber = np.flatnonzero(kind == RUBBER)
    rubber_keys, at = np.unique(key[rubber], return_index=True)
    entered = np.flatnonzero(~np.isin(rubber_keys, active))
    others = np.flatnonzero(kind != RUBBER)
    order = others[np.argsort(key[others], kind="stable")]
    _, first = np.unique(ea[order], return_index=True)
    hits = np.concatenate([rubber[at[entered]], order[first]])
    return key[hits[np.argsort(key[hits], kind="stable")]], rubber_keys


@pytest.mark.parametrize("seed", range(20))
def test_shot_hits_match_the_numpy_selection(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(0, 40))
    shots = rng.integers(0, 8, n).astype(np.int64)            # few shots, few targets: repeats and shared shots
    ea, eb = shots + 100, rng.integers(0, 6, n).astype(np.int64)
    kind_of = rng.choice([PLAIN, RUBBER, MISSILE], 8).astype(np.int8)  # one kind per shot
    kind = kind_of[shots]
    active = np.unique((rng.integers(100, 108, 6).astype(np.int64) << 32) | rng.integers(0, 6, 6))
    hits, touching = _kernels.shot_hits(ea, eb, kind, RUBBER, active)
    want_keys, want_touching = hits_reference(ea, eb, kind, active)
    assert ((ea[hits] << 32) | eb[hits]).tolist() == want_keys.tolist()
    assert touching.tolist() == want_touching.tolist()


@pytest.mark.parametrize("seed", range(10))
def test_teammate_pairs_match_the_rule(seed):
    rng = np.random.default_rng(seed)
    team = rng.integers(-3, 4, 30).astype(np.int32)
    i, j = rng.integers(0, 30, 50), rng.integers(0, 30, 50)
    depth = rng.uniform(-0.1, 0.1, 50)
    apart, n_apart, kept = teammate_pairs(team, i, j, depth)
    want = teammates(team, i, j)
    assert apart.tolist() == want.tolist() and n_apart == int(want.sum())
    assert kept == int(np.count_nonzero(depth[~want] > 0))


def test_steer_nearest_is_nearest_then_steer_bit_for_bit():
    rng = np.random.default_rng(4)
    n = 200
    shot = rng.choice([0, PLAIN, RUBBER, MISSILE], n).astype(np.int8)
    weapon = rng.integers(0, 3, n).astype(np.int16)
    pos, vel = rng.uniform(-10, 10, (n, 2)), rng.uniform(-5, 5, (n, 2))
    vel[:3] = 0.0
    max_speed = np.where(rng.random(n) < 0.5, np.inf, 8.0)
    targets = rng.uniform(-10, 10, (5, 2))
    for index in (-1, 1):
        acc_a, head_a = np.zeros((n, 2)), rng.uniform(-3, 3, n)
        acc_b, head_b = acc_a.copy(), head_a.copy()
        count = _kernels.steer_nearest(shot, weapon, MISSILE, index, targets, 36.0, pos, vel, acc_a, head_a,
                                       max_speed, 6.0, 30.0)
        rows = np.flatnonzero((shot == MISSILE) & ((weapon == index) if index >= 0 else True))
        found = _kernels.nearest_few(rows, pos, targets, 36.0, np.empty(0, dtype=np.intp))
        _kernels.steer(rows, found, targets, pos, vel, acc_b, head_b, max_speed, 6.0, 30.0)
        assert count == len(rows) > 0 and (found < 0).any() and (found >= 0).any()
        assert np.array_equal(acc_a, acc_b) and np.array_equal(head_a, head_b)
