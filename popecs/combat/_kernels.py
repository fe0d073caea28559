"""Compiled kernels for the armed system (:mod:`popecs.combat.system`).

- :func:`steer`: each missile's acceleration toward its target (Pop's seek)
  and its heading along its velocity, in one pass over the missiles.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel


@kernel
def steer(rows: np.ndarray, target: np.ndarray, target_pos: np.ndarray, pos: np.ndarray, vel: np.ndarray,
          acc: np.ndarray, heading: np.ndarray, max_speed: np.ndarray, fallback_speed: float,
          homing: float) -> None:
    """Missile rows ``rows`` seek ``target_pos[target[k]]`` (-1: no target, no push).

    The push is Pop's ObjectSeek: the change ``top * dir - v`` from the
    velocity to full speed toward the target, rescaled to length
    ``homing``, written to ``acc``; ``top`` is the missile's ``max_speed``
    (or, where that is infinite, the larger of its speed and
    ``fallback_speed``). A moving missile's heading turns along its velocity.
    """
    for k in range(len(rows)):
        r = rows[k]
        vx, vy = vel[r, 0], vel[r, 1]
        speed = math.sqrt(vx * vx + vy * vy)
        ax = 0.0
        ay = 0.0
        t = target[k]
        if t >= 0:
            dx = target_pos[t, 0] - pos[r, 0]
            dy = target_pos[t, 1] - pos[r, 1]
            dist = math.sqrt(dx * dx + dy * dy)
            if dist > 0.0:
                top = max_speed[r]
                if not math.isfinite(top):
                    top = max(speed, fallback_speed)
                wx = dx / dist * top - vx
                wy = dy / dist * top - vy
                size = math.sqrt(wx * wx + wy * wy)
                if size > 0.0:
                    ax = wx * (homing / size)
                    ay = wy * (homing / size)
        acc[r, 0] = ax
        acc[r, 1] = ay
        if speed > 0.0:
            heading[r] = math.atan2(vy, vx)


@kernel
def shots_of(shooter: np.ndarray, weapon: np.ndarray, index: int, firing: np.ndarray) -> np.ndarray:
    """The rows whose ``weapon`` is ``index`` and whose ``shooter`` is in ``firing`` (sorted ids), ascending."""
    out = np.empty(len(shooter), dtype=np.intp)
    count = 0
    m = len(firing)
    if m == 0:
        return out[:0]
    for r in range(len(shooter)):
        if weapon[r] != index:
            continue
        s = shooter[r]
        lo, hi = 0, m
        while lo < hi:  # binary search of the firing shooters
            mid = (lo + hi) >> 1
            if firing[mid] < s:
                lo = mid + 1
            else:
                hi = mid
        if lo < m and firing[lo] == s:
            out[count] = r
            count += 1
    return out[:count]


@kernel
def nearest_few(rows: np.ndarray, pos: np.ndarray, target_pos: np.ndarray, max_d2: float,
                exclude: np.ndarray) -> np.ndarray:
    """For each of ``rows``, the index of the nearest of a few ``target_pos`` within ``max_d2`` (-1: none).

    Every pair is compared (rows x targets): for a handful of targets this
    beats a sorted sweep. Equal distances go to the lowest target index,
    as :func:`popecs.physics.targets.nearest` does. ``exclude[k]`` is a
    target index row ``k`` must not get (-1: none; an empty array: none for all).
    """
    out = np.full(len(rows), -1, dtype=np.intp)
    skip_any = len(exclude) > 0
    for k in range(len(rows)):
        r = rows[k]
        best = max_d2
        skip = exclude[k] if skip_any else -1
        for t in range(len(target_pos)):
            if t == skip:
                continue
            dx = target_pos[t, 0] - pos[r, 0]
            dy = target_pos[t, 1] - pos[r, 1]
            d2 = dx * dx + dy * dy
            if d2 < best or (d2 == best and out[k] < 0):
                best = d2
                out[k] = t
    return out
