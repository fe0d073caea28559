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
    # the rows' numbers in world order, so each world's pair tests read contiguous memory
    sx = np.empty(n)
    sy = np.empty(n)
    sr = np.empty(n)
    sl = np.empty(n, dtype=layer.dtype)
    sm = np.empty(n, dtype=mask.dtype)
    for a in range(n):
        r = order[a]
        sx[a] = pos[r, 0]
        sy[a] = pos[r, 1]
        sr[a] = radius[r] + half
        sl[a] = layer[r]
        sm[a] = mask[r]
    cap = max(16, 2 * n)
    out_i = np.empty(cap, dtype=np.intp)
    out_j = np.empty(cap, dtype=np.intp)
    m = 0
    for k in range(count):
        end = start[k + 1]
        c = end - start[k]
        need = m + c * (c - 1) // 2  # room for every pair of this world, before its branch-free loop
        if need > cap:
            cap = max(2 * cap, need)
            grown_i = np.empty(cap, dtype=np.intp)
            grown_j = np.empty(cap, dtype=np.intp)
            grown_i[:m] = out_i[:m]
            grown_j[:m] = out_j[:m]
            out_i, out_j = grown_i, grown_j
        for a in range(start[k], end):
            xa, ya, rra, la, ma = sx[a], sy[a], sr[a], sl[a], sm[a]
            ra = order[a]
            for b in range(a + 1, end):
                reach = rra + sr[b]
                # branch-free: the tests as bitwise ands of their truth values; every pair is written at m
                # and kept (m moves on) only when it passes, so a world's pairs keep their order
                hit = (((la & sm[b]) != 0) & ((sl[b] & ma) != 0)
                       & (abs(xa - sx[b]) < reach) & (abs(ya - sy[b]) < reach))
                rb = order[b]
                out_i[m] = min(ra, rb)
                out_j[m] = max(ra, rb)
                m += int(hit)
    return out_i[:m].copy(), out_j[:m].copy(), biggest
