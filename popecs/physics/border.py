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

__all__ = ["BOUNCE", "CLAMP", "DIE", "WRAP", "Border", "WorldShape", "apply_edges", "wrap_ghosts"]

BOUNCE, WRAP, CLAMP, DIE = (v.EDGE_CODES[n] for n in ("bounce", "wrap", "clamp", "die"))


def _edge_axis(pos: np.ndarray, vel: np.ndarray, radius: np.ndarray, bounciness: np.ndarray,
               codes: np.ndarray, lo_edge: float, hi_edge: float) -> np.ndarray | None:
    """Apply the strategies on one axis in place; returns the rows that hit a ``die`` edge (or None).

    Only rows past an edge are touched, so the common case (few hits) costs
    two comparisons over the column.
    """
    out_lo = (pos - radius) < lo_edge
    out_hi = (pos + radius) > hi_edge
    hit = np.flatnonzero(out_lo | out_hi)
    if len(hit) == 0:
        return None
    p, vel_h, r, code = pos[hit], vel[hit], radius[hit], codes[hit]
    below, above = out_lo[hit], out_hi[hit]
    lo, hi = lo_edge + r, hi_edge - r
    too_big = lo > hi  # a body wider than the border sits in the middle
    if too_big.any():
        mid = 0.5 * (lo_edge + hi_edge)
        lo, hi = np.where(too_big, mid, lo), np.where(too_big, mid, hi)
    wrap = code == WRAP
    bounce = code == BOUNCE
    stop = ~(wrap | bounce)  # CLAMP and DIE
    b = bounciness[hit]
    new_p = np.where(below, 2 * lo - p, 2 * hi - p)
    new_v = np.where(below, np.abs(vel_h) * b, -np.abs(vel_h) * b)
    p = np.where(bounce, new_p, p)
    vel_h = np.where(bounce, new_v, vel_h)
    vel_h = np.where(stop & below, np.maximum(vel_h, 0.0), np.where(stop & above, np.minimum(vel_h, 0.0), vel_h))
    p = np.clip(p, lo, hi)
    if wrap.any():
        # wrapping uses the centre: only centres past the border itself move to the other side
        q = pos[hit]
        width = hi_edge - lo_edge
        wrapped = lo_edge + np.mod(q - lo_edge, width)
        wrapped = np.minimum(wrapped, np.nextafter(hi_edge, lo_edge))
        p = np.where(wrap, np.where((q < lo_edge) | (q >= hi_edge), wrapped, q), p)
    pos[hit] = p
    vel[hit] = vel_h
    dies = code == DIE
    return hit[dies] if dies.any() else None


def apply_edges(border: Border, pos: np.ndarray, vel: np.ndarray, radius: np.ndarray,
                bounciness: np.ndarray, edge_x: np.ndarray, edge_y: np.ndarray) -> np.ndarray:
    """Keep every body inside ``border`` by its edge strategies; returns the rows that hit a ``die`` edge."""
    dead_x = _edge_axis(pos[:, 0], vel[:, 0], radius, bounciness, edge_x, border.xmin, border.xmax)
    dead_y = _edge_axis(pos[:, 1], vel[:, 1], radius, bounciness, edge_y, border.ymin, border.ymax)
    parts = [d for d in (dead_x, dead_y) if d is not None]
    if not parts:
        return np.empty(0, dtype=np.intp)
    return np.unique(np.concatenate(parts))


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
