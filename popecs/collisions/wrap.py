"""Collisions across wrapping edges: bodies near a wrapping border meet the bodies on the other side.

Pop draws a wrapping critter on both sides while it straddles the edge; it
should collide on both sides too. Bodies whose edge strategy on an axis is
``wrap`` and that lie within reach of that border get a *ghost*, shifted by
the border's size, for the broadphase; ghost pairs are mapped back to the
real rows, and the narrowphase measures such pairs the short way round
(the minimum image), so normals, depths and the response are the same as
for any other pair.
"""
from __future__ import annotations

import numpy as np

from popecs.ecs.border import Border
from popecs.physics.border import WRAP


def with_ghosts(border: Border, pos: np.ndarray, radius: np.ndarray, edge_x: np.ndarray, edge_y: np.ndarray,
                reach: float) -> tuple[np.ndarray, np.ndarray] | None:
    """(positions, source rows) of the rows plus ghosts of the wrapping bodies within ``reach`` of their border.

    None when no body wraps near an edge (the usual case: nothing to add).
    """
    wrap_x, wrap_y = edge_x == WRAP, edge_y == WRAP
    if not (wrap_x.any() or wrap_y.any()):
        return None
    n = len(radius)
    rows = [np.arange(n)]
    points = [pos]
    for axis, codes, lo, hi in ((0, edge_x, border.xmin, border.xmax), (1, edge_y, border.ymin, border.ymax)):
        span = hi - lo
        all_pos, all_rows = np.concatenate(points), np.concatenate(rows)
        wraps = codes[all_rows] == WRAP
        if not wraps.any():
            continue
        c = all_pos[:, axis]
        for near, shift in ((wraps & (c - lo < reach), span), (wraps & (hi - c < reach), -span)):
            idx = np.flatnonzero(near)
            if len(idx):
                ghost = all_pos[idx].copy()
                ghost[:, axis] += shift
                points.append(ghost)
                rows.append(all_rows[idx])
    if len(rows) == 1:
        return None
    return np.concatenate(points), np.concatenate(rows)


def real_pairs(source: np.ndarray, i: np.ndarray, j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Broadphase pairs over rows-plus-ghosts as unique real row pairs (lo, hi), sorted, self-pairs dropped."""
    a, b = source[i], source[j]
    keep = a != b
    lo, hi = np.minimum(a[keep], b[keep]), np.maximum(a[keep], b[keep])
    n = int(source.max()) + 1 if len(source) else 1
    keys = np.unique(lo.astype(np.int64) * n + hi)
    return (keys // n).astype(np.intp), (keys % n).astype(np.intp)


def minimum_image(border: Border, d: np.ndarray, wrap_x: np.ndarray, wrap_y: np.ndarray) -> None:
    """Shorten, in place, the deltas ``d`` (K, 2) of pairs that wrap on an axis to their shortest way round."""
    for axis, wraps, span in ((0, wrap_x, border.width), (1, wrap_y, border.height)):
        if wraps.any():
            col = d[:, axis]
            col[wraps] -= span * np.round(col[wraps] / span)
