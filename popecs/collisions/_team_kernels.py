"""Compiled kernel for the team filter (:mod:`popecs.collisions.teams`)."""
from __future__ import annotations

import numpy as np

from popecs.accel import kernel


@kernel
def teammate_pairs(team: np.ndarray, i: np.ndarray, j: np.ndarray, depth: np.ndarray) -> tuple[np.ndarray, int, int]:
    """One pass over the contacts: which pairs the team rule keeps apart, how many, and how many kept overlap.

    A pair is kept apart when both rows share a team ``k != 0`` and at
    least one is a shot (``team < 0``): :func:`popecs.collisions.teams.teammates`.
    """
    n = len(i)
    apart = np.zeros(n, dtype=np.bool_)
    n_apart = 0
    kept_overlapping = 0
    for k in range(n):
        ti = team[i[k]]
        tj = team[j[k]]
        if ti != 0 and abs(ti) == abs(tj) and (ti < 0 or tj < 0):
            apart[k] = True
            n_apart += 1
        elif depth[k] > 0.0:
            kept_overlapping += 1
    return apart, n_apart, kept_overlapping
