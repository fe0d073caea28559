"""Compiled nearest-bodies observation for a batch of worlds: :func:`popecs.envs.spec.observe`'s body slots."""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel

#: the body feature codes :func:`nearest_bodies` takes, in :data:`popecs.envs.spec.BODY_WIDTH` names
FEATURE_CODES = {"offset": 0, "velocity": 1, "radius": 2, "kind": 3}
#: the player feature codes :func:`player_features` takes, in :data:`popecs.envs.spec.PLAYER_WIDTH` names
PLAYER_CODES = {"position": 0, "velocity": 1, "heading": 2, "health": 3}


@kernel
def player_features(player_rows: np.ndarray, pos: np.ndarray, vel: np.ndarray, heading: np.ndarray,
                    health: np.ndarray, origin_x: float, origin_y: float, half_x: float, half_y: float,
                    velocity_scale: float, features: np.ndarray, out: np.ndarray) -> None:
    """Each world's player features into ``out[:, :width]`` (float32), in the order of ``features``."""
    for k in range(len(player_rows)):
        p = player_rows[k]
        if p < 0:
            continue
        col = 0
        for f in features:
            if f == 0:
                out[k, col] = (pos[p, 0] - (origin_x + half_x)) / half_x
                out[k, col + 1] = (pos[p, 1] - (origin_y + half_y)) / half_y
                col += 2
            elif f == 1:
                out[k, col] = vel[p, 0] / velocity_scale
                out[k, col + 1] = vel[p, 1] / velocity_scale
                col += 2
            elif f == 2:
                out[k, col] = math.cos(heading[p])
                out[k, col + 1] = math.sin(heading[p])
                col += 2
            else:
                out[k, col] = health[k]
                col += 1


@kernel
def clip_rows(out: np.ndarray, limit: float) -> None:
    """Clip every number of ``out`` to [-limit, limit] in place."""
    for k in range(out.shape[0]):
        for c in range(out.shape[1]):
            if out[k, c] > limit:
                out[k, c] = limit
            elif out[k, c] < -limit:
                out[k, c] = -limit


@kernel
def nearest_bodies(world: np.ndarray, count: int, player_rows: np.ndarray, pos: np.ndarray, vel: np.ndarray,
                   radius: np.ndarray, kind: np.ndarray, n_kinds: int, sight: float, position_scale: float,
                   velocity_scale: float, nearest: int, features: np.ndarray, out: np.ndarray) -> None:
    """Fill ``out`` (K, nearest * width) float32 with each world's ``nearest`` bodies, nearest first (ties by row).

    A body counts when it is in the world, not its player, of an observed
    kind (``kind >= 0``) and within ``sight`` of the player; its slot is
    ``[1, features...]`` in the order of ``features`` (codes of
    :data:`FEATURE_CODES`). The same numbers as the bulk numpy form.
    """
    n = len(world)
    start = np.zeros(count + 1, dtype=np.int64)
    for r in range(n):
        w = world[r]
        if 0 <= w < count:
            start[w + 1] += 1
    for k in range(count):
        start[k + 1] += start[k]
    order = np.empty(start[count], dtype=np.int64)
    fill = start[:count].copy()
    for r in range(n):
        w = world[r]
        if 0 <= w < count:
            order[fill[w]] = r
            fill[w] += 1
    width = out.shape[1] // nearest if nearest > 0 else 0
    best_d = np.empty(nearest + 1)
    best_r = np.empty(nearest + 1, dtype=np.int64)
    for k in range(count):
        p = player_rows[k]
        if p < 0:
            continue
        m = 0
        px, py = pos[p, 0], pos[p, 1]
        for a in range(start[k], start[k + 1]):
            r = order[a]
            if r == p or kind[r] < 0:
                continue
            d = math.hypot(pos[r, 0] - px, pos[r, 1] - py)
            if not d <= sight:
                continue
            # insert (d, r) into the sorted best list (by distance, then row), keeping at most `nearest`
            i = m
            while i > 0 and (best_d[i - 1] > d or (best_d[i - 1] == d and best_r[i - 1] > r)):
                if i < nearest:
                    best_d[i] = best_d[i - 1]
                    best_r[i] = best_r[i - 1]
                i -= 1
            if i < nearest:
                best_d[i] = d
                best_r[i] = r
                if m < nearest:
                    m += 1
        for slot in range(m):
            r = best_r[slot]
            base = slot * width
            out[k, base] = 1.0
            col = base + 1
            for f in features:
                if f == 0:
                    out[k, col] = (pos[r, 0] - px) / position_scale
                    out[k, col + 1] = (pos[r, 1] - py) / position_scale
                    col += 2
                elif f == 1:
                    out[k, col] = (vel[r, 0] - vel[p, 0]) / velocity_scale
                    out[k, col + 1] = (vel[r, 1] - vel[p, 1]) / velocity_scale
                    col += 2
                elif f == 2:
                    out[k, col] = radius[r] / position_scale
                    col += 1
                else:
                    out[k, col + kind[r]] = 1.0
                    col += n_kinds
