"""The broadphase's fast paths give exactly what their plain forms give: the same pairs, in the same order."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from popecs.collisions import _kernels


def few_and_many(seed, n_few, n_many, spread, scale, odd):
    rng = np.random.default_rng(seed)
    n = n_few + n_many
    pos = rng.uniform(-spread, spread, (n, 2)) * scale
    radius = rng.uniform(0.05, 2.0, n) * scale
    if odd and n:  # bodies off anywhere: NaN, infinite, coincident, huge
        k = rng.integers(0, n, 4)
        pos[k[0]] = np.nan
        pos[k[1], 0] = np.inf
        pos[k[2]] = pos[k[3]]
        radius[k[3]] = 40.0 * scale
    rows = rng.permutation(n)
    few, many = np.sort(rows[:n_few]), np.sort(rows[n_few:])
    return pos, radius, few.astype(np.intp), many.astype(np.intp)


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 10_000), n_few=st.integers(0, 64), n_many=st.integers(0, 3000),
       spread=st.sampled_from([3.0, 50.0, 500.0]), scale=st.sampled_from([1.0, 1e-3, 1e6]),
       margin=st.sampled_from([0.0, 0.02, 1.0]), odd=st.booleans())
def test_few_against_many_grid_matches_the_direct_test(seed, n_few, n_many, spread, scale, margin, odd):
    pos, radius, few, many = few_and_many(seed, n_few, n_many, spread, scale, odd)
    i, j = _kernels.few_against_many(pos, radius, 0.5 * margin * scale, few, many)
    want_i, want_j = _kernels._few_direct(pos, radius, 0.5 * margin * scale, few, many)
    assert np.array_equal(i, want_i) and np.array_equal(j, want_j)  # the same pairs in the same order


def test_few_against_many_finds_the_pairs_of_a_crowd():
    """Enough tests that the grid path runs (not the direct one), with plenty of hits in a dense crowd."""
    pos, radius, few, many = few_and_many(3, 40, 5000, 20.0, 1.0, False)
    assert len(few) * len(many) >= _kernels.FEW_DIRECT_TESTS
    i, j = _kernels.few_against_many(pos, radius, 0.0, few, many)
    want_i, want_j = _kernels._few_direct(pos, radius, 0.0, few, many)
    assert len(i) > 500
    assert np.array_equal(i, want_i) and np.array_equal(j, want_j)
