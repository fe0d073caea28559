"""Compiled kernels for :mod:`popecs.physics.targets` and the target-seeking forces.

- :func:`nearest_sorted`: for each query point, the nearest of a set of
  points sorted along one axis (a sweep outward from the query's place in
  that order, stopping once the axis gap alone exceeds the best distance).
"""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel


@kernel
def nearest_sorted(qs: np.ndarray, qt: np.ndarray, ss: np.ndarray, st: np.ndarray, order: np.ndarray,
                   start: np.ndarray, max_d2: float, exclude: np.ndarray, out_index: np.ndarray,
                   out_dist: np.ndarray) -> None:
    """Nearest target of each query, written to ``out_index`` (-1: none within reach) and ``out_dist``.

    Targets are given sorted by their sweep coordinate ``ss`` (``st`` the
    other coordinate, ``order`` their original indices); queries by
    ``qs, qt`` in the same axes, ``start[i]`` the query's insertion point in
    ``ss``. A target counts when its squared distance is ``<= max_d2``;
    equal distances go to the lowest original index. ``exclude[i]`` is an
    original target index query ``i`` must not get (-1: none), e.g. itself.
    Squared distances are ``ds * ds + dt * dt``, so the axis gap squared is
    a lower bound that ends the sweep on each side.
    """
    m = len(ss)
    for i in range(len(qs)):
        s, t, skip = qs[i], qt[i], exclude[i]
        best = max_d2
        best_j = -1
        p = start[i]
        for side in range(2):
            j = p if side == 0 else p - 1
            step = 1 if side == 0 else -1
            while 0 <= j < m:
                ds = ss[j] - s
                gap = ds * ds
                if gap > best:
                    break
                oj = order[j]
                if oj != skip:
                    dt = st[j] - t
                    d2 = gap + dt * dt
                    if best_j < 0:
                        if d2 <= best:
                            best = d2
                            best_j = oj
                    elif d2 < best or (d2 == best and oj < best_j):
                        best = d2
                        best_j = oj
                j += step
        out_index[i] = best_j
        out_dist[i] = math.sqrt(best) if best_j >= 0 else math.inf
