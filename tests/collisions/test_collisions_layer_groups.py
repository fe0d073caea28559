"""The broadphase sweeps (layer, mask) groups separately and still finds exactly the brute-force pairs."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from popecs.collisions.broadphase import SweepBroadphase, brute_force_pairs

PLAYER, BALL, HOOP, ROCK = 1, 2, 4, 8
KINDS = {  # name: (layer, mask) -- Ballworld's, plus self-colliding rocks
    "player": (PLAYER, BALL | HOOP | ROCK),
    "ball": (BALL, PLAYER),
    "hoop": (HOOP, PLAYER),
    "rock": (ROCK, ROCK | PLAYER),
}


def as_set(i, j):
    return set(zip(np.minimum(i, j).tolist(), np.maximum(i, j).tolist(), strict=True))


def world(seed, counts, width=100.0, height=12.0):
    rng = np.random.default_rng(seed)
    layer, mask = [], []
    for name, count in counts.items():
        layer += [KINDS[name][0]] * count
        mask += [KINDS[name][1]] * count
    n = len(layer)
    order = rng.permutation(n)
    pos = np.stack([rng.uniform(0, width, n), rng.uniform(0, height, n)], axis=1)
    radius = rng.uniform(0.3, 0.8, n)
    return pos, radius, np.array(layer, np.uint32)[order], np.array(mask, np.uint32)[order]


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), balls=st.integers(0, 400), rocks=st.integers(0, 200),
       players=st.integers(0, 80), hoops=st.integers(0, 3), margin=st.sampled_from([0.0, 0.01, 0.5]))
def test_grouped_sweep_matches_brute_force(seed, balls, rocks, players, hoops, margin):
    pos, radius, layer, mask = world(seed, {"player": players, "ball": balls, "hoop": hoops, "rock": rocks})
    got = as_set(*SweepBroadphase().pairs(pos, radius, layer, mask, margin=margin))
    want = as_set(*brute_force_pairs(pos, radius, layer, mask, margin=margin))
    assert got == want


def test_crowded_balls_that_ignore_each_other_cost_no_candidates():
    pos, radius, layer, mask = world(1, {"player": 1, "ball": 10_000, "hoop": 1})
    bp = SweepBroadphase()
    i, j = bp.pairs(pos, radius, layer, mask)
    assert bp.last_candidates == 0  # no sweep ran: the player and the hoop are tested directly
    assert as_set(i, j) == as_set(*brute_force_pairs(pos, radius, layer, mask))
