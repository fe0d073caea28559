"""Picking: which body is under a point, as one vectorised nearest-hit over the position and radius columns."""
from __future__ import annotations

import numpy as np


def pick_row(pos: np.ndarray, radius: np.ndarray, point: tuple[float, float], *,
             slop: float = 0.0, candidates: np.ndarray | None = None,
             wrap: tuple[np.ndarray, np.ndarray] | None = None, size: tuple[float, float] = (0.0, 0.0)) -> int:
    """The row of the body whose disc (radius + ``slop``) holds ``point`` and whose centre is nearest it; -1: none.

    ``pos`` is (n, 2) and ``radius`` (n,): whole columns, one numpy pass, no
    Python per body. Of overlapping bodies the one whose centre is nearest
    the point wins (ties: the lowest row), so a click on a body picks it
    and not the neighbour it touches. ``candidates`` (a bool mask of n)
    limits the choice. ``wrap`` (two bool masks: the rows that wrap along x,
    along y) with the world's ``size`` (width, height) measures those rows
    the short way round, so a click on a wrapping body's copy across the
    edge picks it too.
    """
    n = len(radius)
    if n == 0:
        return -1
    dx = pos[:n, 0] - float(point[0])
    dy = pos[:n, 1] - float(point[1])
    if wrap is not None:
        for d, mask, length in ((dx, wrap[0], size[0]), (dy, wrap[1], size[1])):
            if length > 0 and mask[:n].any():
                d -= np.where(mask[:n], length * np.round(d / length), 0.0)
    d2 = dx * dx + dy * dy
    reach = radius[:n] + float(slop)
    hit = d2 <= reach * reach
    if candidates is not None:
        hit &= candidates[:n]
    if not hit.any():
        return -1
    return int(np.argmin(np.where(hit, d2, np.inf)))
