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


def reload_reference(armed, shooters, reload, team, loadout_team, first, n_weapons, wait, firing, dt):
    """The numpy per-loadout, per-weapon pass the armed system used before :func:`_kernels.tick_reload`."""
    out = []
    for k in range(1, len(loadout_team) + 1):
        rows = shooters[armed[shooters] == k]
        team[rows[team[rows] == 0]] = loadout_team[k - 1]
        for slot in range(n_weapons[k - 1]):
            index = first[k - 1] + slot
            r = reload[rows, slot]
            if firing[index]:
                ready = r <= 1e-9
                r[ready] += wait[index]
                out += [(int(s), index) for s in rows[ready]]
                r = np.maximum(r - dt, -dt)
            else:
                r = np.maximum(r - dt, 0.0)
            reload[rows, slot] = r
    return out


@pytest.mark.parametrize("seed", range(10))
def test_tick_reload_matches_the_numpy_pass(seed):
    rng = np.random.default_rng(seed)
    n = 40
    armed = rng.integers(0, 4, n).astype(np.int16)      # 3 loadouts, and a 4th value no loadout has
    shooters = np.flatnonzero(armed > 0)
    loadout_team, first, n_weapons = np.array([1, 2, 0]), np.array([0, 2, 3]), np.array([2, 1, 2])
    wait, firing = rng.uniform(0.0, 0.2, 5), rng.random(5) < 0.7
    reload = np.where(rng.random((n, 4)) < 0.3, -0.01, rng.uniform(-0.01, 0.1, (n, 4)))
    reload[:, 2:] = np.nan                              # unused slots stay unset
    reload[armed == 3, 2:] = 0.0
    team = rng.integers(-1, 3, n).astype(np.int32)
    for _ in range(5):
        r_ref, t_ref = reload.copy(), team.copy()
        want = reload_reference(armed, shooters, r_ref, t_ref, loadout_team, first, n_weapons, wait, firing, 0.01)
        done, rows, weapons = _kernels.tick_reload(armed, shooters, reload, team, loadout_team, first, n_weapons,
                                                   wait, firing, 0.01)
        assert done and list(zip(rows.tolist(), weapons.tolist(), strict=True)) == want
        assert np.array_equal(reload, r_ref, equal_nan=True) and np.array_equal(team, t_ref)
    reload[shooters[0], 0] = np.nan                     # a wait not yet drawn: the caller's job, nothing changed
    before = reload.copy()
    done, rows, _ = _kernels.tick_reload(armed, shooters, reload, team, loadout_team, first, n_weapons, wait,
                                         firing, 0.01)
    assert not done and len(rows) == 0 and np.array_equal(reload, before, equal_nan=True)


def oldest_reference(mine, entity, pending, owner_col, age_col, cap):
    """The numpy pass the armed system's shot cap used before :func:`_kernels.oldest_shots`."""
    mine = mine[~np.isin(entity[mine], pending)]
    if len(mine) < cap:
        return mine[:0]
    owner, age = owner_col[mine], age_col[mine]
    order = np.lexsort((age, owner))
    owner_sorted = owner[order]
    starts = np.flatnonzero(np.r_[True, owner_sorted[1:] != owner_sorted[:-1]])
    rank = np.arange(len(order)) - np.repeat(starts, np.diff(np.r_[starts, len(order)]))
    return mine[order[rank >= cap - 1]]


@pytest.mark.parametrize("seed", range(10))
def test_oldest_shots_match_the_numpy_cap(seed):
    rng = np.random.default_rng(seed)
    n = 60
    entity = rng.permutation(1000)[:n].astype(np.int64)
    owner_col = rng.integers(0, 4, n).astype(np.int64)
    age_col = rng.integers(0, 6, n) * 0.25                # equal ages: ties go by row
    mine = np.sort(rng.choice(n, 40, replace=False)).astype(np.intp)
    pending = np.sort(entity[rng.choice(n, 8, replace=False)])
    for cap in (1, 3, 8, 40):
        got = _kernels.oldest_shots(mine, entity, pending, owner_col, age_col, cap)
        assert got.tolist() == oldest_reference(mine, entity, pending, owner_col, age_col, cap).tolist()
