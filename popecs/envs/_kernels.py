"""Compiled kernel for :mod:`popecs.envs.spec`: each world's nearest bodies, in one pass over the rows.

:func:`nearest_rows` is the selection of :func:`popecs.envs.spec.observe`
(which rows fill each world's body slots, and their offsets from the
player); :func:`popecs.envs.spec.nearest_rows_reference` is the same in
whole-array numpy, and the tests hold the kernel to it.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel


@kernel
def nearest_rows(pos: np.ndarray, kind: np.ndarray, world: np.ndarray, player_rows: np.ndarray, nearest: int,
                 sight2: float, wrap_x: bool, wrap_y: bool, size_x: float, size_y: float,
                 rows: np.ndarray, offsets: np.ndarray) -> None:
    """Fill ``rows`` (K, nearest) with each world's nearest observed rows, nearest first (-1: empty slot).

    A row counts when its world ``w = world[i]`` is in ``0 .. K-1``, that
    world has a player (``player_rows[w] >= 0``), the row is not the player
    and ``kind[i] >= 0``, and its squared centre distance is at most
    ``sight2``. Order: squared distance, then row. ``offsets`` (K, nearest,
    2) gets each chosen row's offset from the player, the short way round
    an axis that wraps (``size_x``, ``size_y``: the world's width and height).
    """
    k = player_rows.shape[0]
    best = np.empty((k, nearest))
    count = np.zeros(k, np.int64)
    rows[:, :] = -1
    offsets[:, :, :] = 0.0
    if nearest == 0:
        return
    for i in range(pos.shape[0]):
        w = world[i]
        if w < 0 or w >= k or kind[i] < 0:
            continue
        p = player_rows[w]
        if p < 0 or p == i:
            continue
        dx = pos[i, 0] - pos[p, 0]
        dy = pos[i, 1] - pos[p, 1]
        if wrap_x:
            dx -= size_x * math.floor(dx / size_x + 0.5)
        if wrap_y:
            dy -= size_y * math.floor(dy / size_y + 0.5)
        d2 = dx * dx + dy * dy
        if d2 > sight2:
            continue
        n = count[w]
        if n == nearest and d2 >= best[w, n - 1]:
            continue  # rows come in order, so an equal distance keeps the earlier row
        j = n if n < nearest else nearest - 1
        while j > 0 and best[w, j - 1] > d2:  # insertion into the world's short sorted list
            best[w, j] = best[w, j - 1]
            rows[w, j] = rows[w, j - 1]
            offsets[w, j, 0] = offsets[w, j - 1, 0]
            offsets[w, j, 1] = offsets[w, j - 1, 1]
            j -= 1
        best[w, j] = d2
        rows[w, j] = i
        offsets[w, j, 0] = dx
        offsets[w, j, 1] = dy
        if n < nearest:
            count[w] = n + 1


@kernel
def write_bodies(rows: np.ndarray, offsets: np.ndarray, vel: np.ndarray, radius: np.ndarray, kind: np.ndarray,
                 player_rows: np.ndarray, position_scale: float, velocity_scale: float, col_offset: int,
                 col_velocity: int, col_radius: int, col_kind: int, width: int, out: np.ndarray) -> None:
    """Write each chosen row's slot into ``out`` (K, nearest * width): ``[1, features...]``; empty slots stay 0.

    ``col_*`` is where a feature starts inside a slot (-1: not observed):
    the offset / position_scale, the velocity relative to the player /
    velocity_scale, the radius / position_scale, and a 1 at ``col_kind + kind``.
    """
    k, nearest = rows.shape
    for w in range(k):
        p = player_rows[w]
        for j in range(nearest):
            i = rows[w, j]
            if i < 0:
                break
            base = j * width
            out[w, base] = 1.0
            if col_offset >= 0:
                out[w, base + col_offset] = offsets[w, j, 0] / position_scale
                out[w, base + col_offset + 1] = offsets[w, j, 1] / position_scale
            if col_velocity >= 0:
                out[w, base + col_velocity] = (vel[i, 0] - vel[p, 0]) / velocity_scale
                out[w, base + col_velocity + 1] = (vel[i, 1] - vel[p, 1]) / velocity_scale
            if col_radius >= 0:
                out[w, base + col_radius] = radius[i] / position_scale
            if col_kind >= 0:
                out[w, base + col_kind + kind[i]] = 1.0
