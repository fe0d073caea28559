"""Pop's edge strategies against the world border, applied to whole columns at once.

Edge strategies (per body, per axis, against the border shrunk by the
body's radius): ``bounce`` reflects, keeping ``bounciness`` of the normal
speed; ``wrap`` moves the centre to the other side; ``clamp`` stops at the
edge; ``die`` stops at the edge and asks for the body's deletion. After
:func:`apply_edges` no centre lies outside the border, whatever the speed.
"""
from __future__ import annotations

import numpy as np

from popecs.ecs import validate as v
from popecs.ecs.border import Border, WorldShape
from popecs.physics import _kernels

__all__ = ["BOUNCE", "CLAMP", "DIE", "WRAP", "Border", "WorldShape", "apply_edges", "edge_bounds", "wrap_ghosts"]

BOUNCE, WRAP, CLAMP, DIE = (v.EDGE_CODES[n] for n in ("bounce", "wrap", "clamp", "die"))


def edge_bounds(border: Border) -> np.ndarray:
    """(xmin, xmax, ymin, ymax, x_top, y_top) of ``border`` for the kernels (read-only, kept per border size).

    The tops are the floats just below xmax and ymax, where a wrapped centre
    that rounds up to the far edge is put.
    """
    key = (border.xmin, border.xmax, border.ymin, border.ymax)
    found = _BOUNDS.get(key)
    if found is None:
        found = np.array([*key, np.nextafter(border.xmax, border.xmin), np.nextafter(border.ymax, border.ymin)])
        found.flags.writeable = False
        if len(_BOUNDS) > 64:
            _BOUNDS.clear()
        _BOUNDS[key] = found
    return found


_BOUNDS: dict[tuple[float, float, float, float], np.ndarray] = {}


def apply_edges(border: Border, pos: np.ndarray, vel: np.ndarray, radius: np.ndarray,
                bounciness: np.ndarray, edge_x: np.ndarray, edge_y: np.ndarray) -> np.ndarray:
    """Keep every body inside ``border`` by its edge strategies; returns the rows that hit a ``die`` edge.

    One compiled pass over the rows (:func:`popecs.physics._kernels.edges`),
    changing ``pos`` and ``vel`` in place (arrays that are not C-contiguous
    float64 are worked on as copies and written back).
    """
    b = edge_bounds(border)
    p = pos if pos.flags.c_contiguous and pos.dtype == np.float64 else np.ascontiguousarray(pos, dtype=np.float64)
    w = vel if vel.flags.c_contiguous and vel.dtype == np.float64 else np.ascontiguousarray(vel, dtype=np.float64)
    dead: np.ndarray = _kernels.edges(p, w, np.ascontiguousarray(radius, dtype=np.float64),
                                      np.ascontiguousarray(bounciness, dtype=np.float64),
                                      np.ascontiguousarray(edge_x, dtype=np.int8),
                                      np.ascontiguousarray(edge_y, dtype=np.int8), b)
    if p is not pos:
        pos[...] = p
    if w is not vel:
        vel[...] = w
    return dead


def wrap_ghosts(border: Border, pos: np.ndarray, edge_x: np.ndarray, edge_y: np.ndarray,
                reach: float) -> tuple[np.ndarray, np.ndarray] | None:
    """(positions, source rows): every row, plus a copy shifted by the border's size of each body that wraps
    and lies within ``reach`` of its border (corners get both shifts).

    Collisions use the copies to meet bodies across the edge; drawing uses
    them to show a straddling body on both sides, as Pop did. None when no
    body wraps near an edge (the usual case: nothing to add).
    """
    wrap_x, wrap_y = edge_x == WRAP, edge_y == WRAP
    if not (wrap_x.any() or wrap_y.any()):
        return None
    n = len(pos)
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
