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
from popecs.physics.border import wrap_ghosts

__all__ = ["minimum_image", "real_pairs", "wrap_ghosts"]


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
