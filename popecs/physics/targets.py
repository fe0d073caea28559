"""Targets for forces and aims, resolved in bulk: the nearest of a set of points to each of many points.

:func:`nearest` is the one query: for ``n`` query points and ``m`` target
points it returns, per query, the index of the nearest target (``-1`` when
none lies within ``max_distance``) and the distance to it. It is a compiled
sorted sweep (:func:`popecs.physics._target_kernels.nearest_sorted`): the
targets are sorted once along the axis they spread most on, and each query
walks outward from its own place in that order until the gap along that axis
alone is larger than the best distance found. For points spread over a plane
that visits about ``sqrt(m)`` targets per query, never a Python loop per
entity.

Ties (two targets at exactly the same distance) go to the lowest target
index, so a result depends only on the positions, never on sort history.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.physics import _target_kernels

__all__ = ["nearest", "nearest_brute_force"]

_NO_EXCLUDE = np.empty(0, dtype=np.intp)


def _points(name: str, points: np.ndarray) -> np.ndarray:
    arr = np.ascontiguousarray(points, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"nearest: {name} must be an (n, 2) array of points, got shape {arr.shape}")
    return arr


def nearest(query_pos: np.ndarray, target_pos: np.ndarray, max_distance: float = math.inf, *,
            exclude: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """For each query point, the nearest target point within ``max_distance`` (inclusive).

    Returns ``(index, distance)``: ``index`` (n,) intp into ``target_pos``,
    ``-1`` where no target lies within ``max_distance``; ``distance`` (n,)
    float64, ``sqrt(dx*dx + dy*dy)`` to that target (``inf`` where none).
    Equal distances go to the lowest target index. ``exclude`` (optional,
    (n,) intp) names for each query one target index it must not get
    (``-1``: none), so a body looking among its own kind skips itself.
    """
    q = _points("query_pos", query_pos)
    t = _points("target_pos", target_pos)
    max_distance = float(max_distance)
    if math.isnan(max_distance) or max_distance < 0:
        raise ValueError(f"nearest: max_distance must be >= 0 (inf for no limit), got {max_distance!r}")
    n, m = len(q), len(t)
    index = np.full(n, -1, dtype=np.intp)
    dist = np.full(n, math.inf)
    if n == 0 or m == 0:
        return index, dist
    if exclude is None:
        skip = np.full(n, -1, dtype=np.intp)
    else:
        skip = np.ascontiguousarray(exclude, dtype=np.intp)
        if skip.shape != (n,):
            raise ValueError(f"nearest: exclude must have one index per query ({n}), got shape {skip.shape}")
    # sweep along the axis the targets spread most on (a vertical line of targets is swept along y)
    spread = np.ptp(t, axis=0) if m > 1 else np.zeros(2)
    axis = 1 if spread[1] > spread[0] else 0
    other = 1 - axis
    order = np.argsort(t[:, axis], kind="stable").astype(np.intp, copy=False)
    ss = np.ascontiguousarray(t[order, axis])
    st = np.ascontiguousarray(t[order, other])
    qs = np.ascontiguousarray(q[:, axis])
    qt = np.ascontiguousarray(q[:, other])
    start = np.searchsorted(ss, qs).astype(np.intp, copy=False)
    max_d2 = max_distance * max_distance
    _target_kernels.nearest_sorted(qs, qt, ss, st, order, start, max_d2, skip, index, dist)
    return index, dist


def nearest_brute_force(query_pos: np.ndarray, target_pos: np.ndarray, max_distance: float = math.inf, *,
                        exclude: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The same answer as :func:`nearest` by comparing every pair (n * m work): the reference the tests use."""
    q = _points("query_pos", query_pos)
    t = _points("target_pos", target_pos)
    n, m = len(q), len(t)
    index = np.full(n, -1, dtype=np.intp)
    dist = np.full(n, math.inf)
    if n == 0 or m == 0:
        return index, dist
    dx = t[None, :, 0] - q[:, None, 0]
    dy = t[None, :, 1] - q[:, None, 1]
    d2 = dx * dx + dy * dy
    within = d2 <= float(max_distance) ** 2
    if exclude is not None:
        ex = np.asarray(exclude, dtype=np.intp)
        rows = np.flatnonzero(ex >= 0)
        within[rows, ex[rows]] = False
    d2 = np.where(within, d2, math.inf)
    best = np.argmin(d2, axis=1)  # the first (lowest index) of equal minima
    found = within[np.arange(n), best]
    index[found] = best[found]
    dist[found] = np.sqrt(d2[np.arange(n), best][found])
    return index, dist
