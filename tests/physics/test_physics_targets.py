"""The bulk nearest query (popecs.physics.targets.nearest) gives exactly the brute-force answer."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from popecs.physics.targets import nearest, nearest_brute_force


def assert_same(query, target, max_distance=math.inf, exclude=None):
    got_i, got_d = nearest(query, target, max_distance, exclude=exclude)
    want_i, want_d = nearest_brute_force(query, target, max_distance, exclude=exclude)
    assert got_i.dtype == np.intp and got_d.dtype == np.float64
    assert got_i.shape == (len(query),) and got_d.shape == (len(query),)
    np.testing.assert_array_equal(got_i, want_i)
    np.testing.assert_array_equal(got_d, want_d)
    return got_i, got_d


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize(("n", "m"), [(1, 1), (50, 3), (400, 400), (1000, 37)])
def test_nearest_matches_brute_force_on_random_points(seed, n, m):
    rng = np.random.default_rng(seed)
    query = rng.uniform(-50, 50, (n, 2))
    target = rng.uniform(-50, 50, (m, 2))
    index, _dist = assert_same(query, target)
    assert (index >= 0).all()
    assert_same(query, target, max_distance=5.0)


def test_ties_go_to_the_lowest_index():
    # integer grid points: many targets at exactly equal distances, and duplicated targets
    rng = np.random.default_rng(3)
    target = rng.integers(-4, 5, (60, 2)).astype(float)
    query = rng.integers(-4, 5, (300, 2)).astype(float) + rng.choice([0.0, 0.5], (300, 2))
    assert_same(query, target)
    # a query at the midpoint of two targets gets the first one, whichever order they come in
    i, d = nearest(np.array([[0.0, 0.0]]), np.array([[1.0, 0.0], [-1.0, 0.0]]))
    assert i[0] == 0 and d[0] == 1.0
    i, _ = nearest(np.array([[0.0, 0.0]]), np.array([[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]))
    assert i[0] == 0


def test_max_distance_is_inclusive_and_none_within_gives_minus_one():
    target = np.array([[3.0, 4.0]])
    i, d = nearest(np.array([[0.0, 0.0], [0.0, -0.1], [10.0, 10.0]]), target, max_distance=5.0)
    assert list(i) == [0, -1, -1]
    assert d[0] == 5.0 and math.isinf(d[1]) and math.isinf(d[2])
    assert_same(np.array([[0.0, 0.0], [0.0, -0.1]]), target, max_distance=5.0)


def test_points_on_a_line_along_either_axis():
    ys = np.linspace(-10, 10, 201)
    vertical = np.stack([np.zeros_like(ys), ys], axis=1)
    rng = np.random.default_rng(9)
    query = rng.uniform(-10, 10, (500, 2))
    assert_same(query, vertical)
    assert_same(query, vertical[:, ::-1].copy())


def test_clusters_outliers_and_queries_far_outside_the_targets():
    rng = np.random.default_rng(11)
    cluster = rng.normal(0, 1e-3, (200, 2))  # most targets in one tiny cell's worth of space ...
    outliers = rng.uniform(-100, 100, (5, 2))  # ... and a few far away
    target = np.concatenate([cluster, outliers, cluster[:3]])  # with exact duplicates
    query = np.concatenate([rng.uniform(-300, 300, (300, 2)), rng.normal(0, 2e-3, (100, 2))])
    assert_same(query, target)
    assert_same(query, target, max_distance=50.0)
    assert_same(query, target, max_distance=1e-3)


def test_exclude_skips_the_named_target():
    rng = np.random.default_rng(4)
    pts = rng.uniform(0, 20, (300, 2))
    self_index = np.arange(300, dtype=np.intp)
    index, dist = assert_same(pts, pts, exclude=self_index)
    assert (index != self_index).all() and (dist > 0).all()
    # one point alone, excluding itself, has nobody
    i, d = nearest(pts[:1], pts[:1], exclude=np.array([0]))
    assert i[0] == -1 and math.isinf(d[0])


def test_empty_inputs():
    i, d = nearest(np.empty((0, 2)), np.zeros((3, 2)))
    assert i.shape == (0,) and d.shape == (0,)
    i, d = nearest(np.zeros((4, 2)), np.empty((0, 2)))
    assert (i == -1).all() and np.isinf(d).all()


def test_bad_arguments_say_what_was_wrong():
    with pytest.raises(ValueError, match="query_pos must be an \\(n, 2\\) array"):
        nearest(np.zeros(3), np.zeros((1, 2)))
    with pytest.raises(ValueError, match="max_distance must be >= 0"):
        nearest(np.zeros((1, 2)), np.zeros((1, 2)), -1.0)
    with pytest.raises(ValueError, match="exclude must have one index per query"):
        nearest(np.zeros((2, 2)), np.zeros((1, 2)), exclude=np.array([0]))


coords = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(coords, coords), min_size=1, max_size=30),
       st.lists(st.tuples(coords, coords), min_size=0, max_size=30),
       st.one_of(st.just(math.inf), st.floats(0, 500)))
def test_nearest_matches_brute_force_on_any_points(query, target, max_distance):
    assert_same(np.array(query, dtype=float).reshape(-1, 2), np.array(target, dtype=float).reshape(-1, 2),
                max_distance)
