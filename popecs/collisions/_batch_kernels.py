"""Compiled pair search for a batch of small worlds: every pair within one world, none across (issue 16)."""
from __future__ import annotations

import numpy as np

from popecs.accel import kernel


@kernel
def world_pairs(world: np.ndarray, count: int, pos: np.ndarray, radius: np.ndarray, layer: np.ndarray,
                mask: np.ndarray, half: float, most: int) -> tuple[np.ndarray, np.ndarray, int]:
    """Row pairs (i < j) of one world whose layers match and whose bounding squares (grown by ``half`` each) overlap.

    The rows are grouped by world (a counting sort over ``count`` worlds)
    and each world's rows are tested pair by pair: work is the sum over the
    worlds of n_k**2, small for many small worlds. Returns (i, j, biggest)
    where ``biggest`` is the most rows of one world; when it exceeds
    ``most`` no pairs are searched (the caller sweeps instead).
    """
    n = len(world)
    start = np.zeros(count + 1, dtype=np.int64)
    for r in range(n):
        start[world[r] + 1] += 1
    biggest = 0
    for k in range(count):
        if start[k + 1] > biggest:
            biggest = start[k + 1]
        start[k + 1] += start[k]
    if biggest > most:
        return np.empty(0, dtype=np.intp), np.empty(0, dtype=np.intp), biggest
    order = np.empty(n, dtype=np.int64)
    fill = start[:count].copy()
    for r in range(n):
        w = world[r]
        order[fill[w]] = r
        fill[w] += 1
    cap = max(16, n)
    out_i = np.empty(cap, dtype=np.intp)
    out_j = np.empty(cap, dtype=np.intp)
    m = 0
    for k in range(count):
        for a in range(start[k], start[k + 1]):
            ra = order[a]
            xa, ya, rra, la, ma = pos[ra, 0], pos[ra, 1], radius[ra] + half, layer[ra], mask[ra]
            for b in range(a + 1, start[k + 1]):
                rb = order[b]
                if (la & mask[rb]) == 0 or (layer[rb] & ma) == 0:
                    continue
                reach = rra + (radius[rb] + half)
                if abs(xa - pos[rb, 0]) < reach and abs(ya - pos[rb, 1]) < reach:
                    if m == cap:
                        cap *= 2
                        grown_i = np.empty(cap, dtype=np.intp)
                        grown_j = np.empty(cap, dtype=np.intp)
                        grown_i[:m] = out_i[:m]
                        grown_j[:m] = out_j[:m]
                        out_i, out_j = grown_i, grown_j
                    out_i[m] = min(ra, rb)
                    out_j[m] = max(ra, rb)
                    m += 1
    return out_i[:m].copy(), out_j[:m].copy(), biggest
