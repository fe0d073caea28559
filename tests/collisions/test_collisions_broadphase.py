"""The broadphase finds exactly the pairs a brute-force O(N^2) test finds; the narrowphase exactly the overlaps."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from popecs.collisions import SweepBroadphase, brute_force_pairs, candidate_pairs, circle_contacts


def as_set(i, j):
    assert (np.asarray(i) < np.asarray(j)).all(), "pairs must come as i < j"
    pairs = list(zip(np.asarray(i).tolist(), np.asarray(j).tolist(), strict=True))
    assert len(pairs) == len(set(pairs)), "a pair was reported twice"
    return set(pairs)


@st.composite
def worlds(draw):
    n = draw(st.integers(0, 400))
    seed = draw(st.integers(0, 2**31 - 1))
    width = draw(st.sampled_from([1.0, 12.0, 100.0, 1000.0]))
    height = draw(st.sampled_from([1.0, 12.0, 100.0]))
    rmin = draw(st.sampled_from([0.01, 0.3, 1.0]))
    rmax = rmin * draw(st.sampled_from([1.0, 2.7, 10.0]))
    rng = np.random.default_rng(seed)
    pos = np.column_stack([rng.uniform(0, width, n), rng.uniform(0, height, n)])
    radius = rng.uniform(rmin, rmax, n)
    if n and draw(st.booleans()):  # some coincident centres, some exactly shared coordinates
        k = max(1, n // 10)
        pos[rng.integers(0, n, k)] = pos[rng.integers(0, n, k)]
        pos[rng.integers(0, n, k), 0] = pos[0, 0]
    if n and draw(st.booleans()):  # a few large bodies (hoops) among small ones
        radius[rng.integers(0, n, max(1, n // 50))] = rmax * 12
    layer = mask = None
    if draw(st.booleans()):
        layer = rng.choice(np.array([1, 2, 4, 3], dtype=np.uint32), n)
        mask = rng.choice(np.array([0xFFFFFFFF, 1, 2, 6, 0], dtype=np.uint32), n)
    margin = draw(st.sampled_from([0.0, 0.0, 0.05]))
    return pos, radius, layer, mask, margin


@settings(max_examples=150, deadline=None)
@given(worlds())
def test_broadphase_matches_brute_force(world):
    pos, radius, layer, mask, margin = world
    found = as_set(*candidate_pairs(pos, radius, layer, mask, margin=margin))
    expected = as_set(*brute_force_pairs(pos, radius, layer, mask, margin=margin))
    assert found == expected


@settings(max_examples=60, deadline=None)
@given(worlds(), st.integers(0, 2**31 - 1))
def test_warm_started_sweep_matches_brute_force_as_bodies_move(world, seed):
    pos, radius, layer, mask, margin = world
    rng = np.random.default_rng(seed)
    bp = SweepBroadphase()
    for _ in range(3):
        found = as_set(*bp.pairs(pos, radius, layer, mask, margin=margin))
        assert found == as_set(*brute_force_pairs(pos, radius, layer, mask, margin=margin))
        pos = pos + rng.normal(0, radius.mean() if len(radius) else 1.0, pos.shape)


@settings(max_examples=80, deadline=None)
@given(worlds())
def test_narrowphase_keeps_exactly_the_overlapping_discs(world):
    pos, radius, layer, mask, _ = world
    c = circle_contacts(pos, radius, *candidate_pairs(pos, radius, layer, mask))
    assert np.isfinite(c.normal).all() and np.isfinite(c.depth).all()
    n = len(radius)
    d = np.linalg.norm(pos[:, None, :] - pos[None, :, :], axis=2) if n else np.zeros((0, 0))
    hit = (d < radius[:, None] + radius[None, :]) & np.triu(np.ones((n, n), bool), 1)
    if layer is not None:
        hit &= ((layer[:, None] & mask[None, :]) != 0) & ((layer[None, :] & mask[:, None]) != 0)
    assert as_set(c.i, c.j) == as_set(*np.nonzero(hit))
    assert (c.depth > 0).all()
    np.testing.assert_allclose(np.linalg.norm(c.normal, axis=1), 1.0)


def test_layer_rule_needs_both_sides_to_accept():
    pos = np.zeros((3, 2))
    radius = np.ones(3)
    layer = np.array([1, 2, 4], dtype=np.uint32)      # ball, player, hoop
    mask = np.array([2, 1 | 4, 2], dtype=np.uint32)    # balls meet the player, the hoop only the player
    assert as_set(*candidate_pairs(pos, radius, layer, mask)) == {(0, 1), (1, 2)}


def test_work_grows_with_n_not_n_squared():
    """On a long thin world at fixed density the sweep looks at a few candidates per body, at any N."""
    per_body = []
    for n in (1_000, 20_000):
        rng = np.random.default_rng(n)
        radius = rng.uniform(0.3, 0.8, n)
        length = np.pi * (radius**2).sum() / (0.1 * 12)
        pos = np.column_stack([rng.uniform(0, length, n), rng.uniform(0, 12, n)])
        bp = SweepBroadphase()
        bp.pairs(pos, radius)
        per_body.append(bp.last_candidates / n)
    assert max(per_body) < 3.0
    assert per_body[1] < 1.5 * per_body[0]


def test_tiny_inputs():
    assert candidate_pairs(np.zeros((0, 2)), np.zeros(0))[0].shape == (0,)
    assert candidate_pairs(np.zeros((1, 2)), np.ones(1))[0].shape == (0,)
    i, j = candidate_pairs(np.array([[0.0, 0.0], [0.5, 0.0]]), np.array([0.3, 0.3]))
    assert (i.tolist(), j.tolist()) == ([0], [1])


@settings(max_examples=40, deadline=None)
@given(worlds(), st.integers(0, 2**31 - 1))
def test_pair_order_depends_only_on_the_current_state(world, seed):
    """A broadphase with history (warm start, rows added and removed) gives the very arrays a fresh one gives."""
    pos, radius, layer, mask, margin = world
    rng = np.random.default_rng(seed)
    bp = SweepBroadphase()
    for _ in range(4):
        warm = bp.pairs(pos, radius, layer, mask, margin=margin)
        cold = SweepBroadphase().pairs(pos, radius, layer, mask, margin=margin)
        np.testing.assert_array_equal(warm[0], cold[0])
        np.testing.assert_array_equal(warm[1], cold[1])
        pos = pos + rng.normal(0, 0.1, pos.shape)
        keep = rng.random(len(radius)) < 0.9  # some rows go, a few come
        pos, radius = pos[keep], radius[keep]
        if layer is not None:
            layer, mask = layer[keep], mask[keep]
        if len(radius) > 2:
            pos = np.concatenate((pos, pos[:2]))  # exact ties
            radius = np.concatenate((radius, radius[:2]))
            if layer is not None:
                layer, mask = np.concatenate((layer, layer[:2])), np.concatenate((mask, mask[:2]))


def _layered_scene(rng, n):
    """Discs on three (layer, mask) kinds: balls that ignore each other, a player, and walls-like statics."""
    pos = np.column_stack([rng.uniform(0, 60, n), rng.uniform(0, 12, n)])
    radius = rng.uniform(0.3, 0.8, n)
    kinds = rng.integers(0, 3, n)
    layer = np.array([1, 2, 4], dtype=np.uint32)[kinds]
    mask = np.array([2 | 4, 1 | 4, 1 | 2 | 4], dtype=np.uint32)[kinds]
    return pos, radius, layer, mask


def test_layer_groups_are_kept_until_the_layers_change():
    """Groups are built once while layers and masks hold; each step's pairs equal a fresh broadphase's, in order."""
    rng = np.random.default_rng(12)
    pos, radius, layer, mask = _layered_scene(rng, 3000)
    bp = SweepBroadphase()

    def check() -> None:
        i, j = bp.pairs(pos, radius, layer, mask, margin=0.05)
        fi, fj = candidate_pairs(pos, radius, layer, mask, margin=0.05)  # no history: groups built from scratch
        assert np.array_equal(i, fi) and np.array_equal(j, fj)
        assert as_set(i, j) == as_set(*brute_force_pairs(pos, radius, layer, mask, margin=0.05))

    for _ in range(5):  # bodies move, layers stay
        check()
        pos += rng.normal(0, 0.05, pos.shape)
    assert bp.group_builds == 1
    layer[7], mask[7] = 2, 1 | 4  # one body changes kind (same count, same set of kinds)
    check()
    assert bp.group_builds == 2
    other = int(np.flatnonzero(layer != layer[3])[0])
    layer[[3, other]] = layer[[other, 3]]  # two rows of different kinds swap: the same kinds, other rows
    mask[[3, other]] = mask[[other, 3]]
    check()
    assert bp.group_builds == 3
    builds = bp.group_builds
    pos = np.vstack([pos, [[30.0, 6.0]]])  # a row comes
    radius, layer, mask = np.append(radius, 0.5), np.append(layer, np.uint32(4)), np.append(mask, np.uint32(7))
    check()
    assert bp.group_builds == builds + 1
    pos, radius, layer, mask = pos[:-2], radius[:-2], layer[:-2], mask[:-2]  # rows go
    check()
    assert bp.group_builds == builds + 2
    check()
    assert bp.group_builds == builds + 2
