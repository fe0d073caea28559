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


@kernel
def _clipped(v: float, limit: float) -> float:
    """``v`` clipped to [-limit, limit] as :func:`clip_rows` clips (NaN stays NaN)."""
    if v > limit:
        return limit
    if v < -limit:
        return -limit
    return v


@kernel
def observe_worlds(world: np.ndarray, player_rows: np.ndarray, pos: np.ndarray, vel: np.ndarray,
                   heading: np.ndarray, radius: np.ndarray, prefab: np.ndarray, kind_of: np.ndarray,
                   health: np.ndarray, origin_x: float, origin_y: float, half_x: float, half_y: float,
                   n_kinds: int, sight2: float, position_scale: float, velocity_scale: float, nearest: int,
                   player_features: np.ndarray, features: np.ndarray, player_width: int, limit: float,
                   out: np.ndarray) -> None:
    """Every world's whole observation into ``out`` (K, D) float32, zeros where nothing is seen.

    One pass over the rows keeps each world's ``nearest`` observed bodies
    in a short sorted list (squared distance, then row: rows come in order,
    so an equal distance keeps the earlier row), as
    :func:`popecs.envs._kernels.nearest_rows` selects them; a body counts
    when it is in a world 0 .. K-1 that has a player, is not that player,
    its kind ``kind_of[prefab]`` (the prefab clipped to ``-1 .. len-2``, -1
    the table's last entry) is >= 0 and its squared distance is at most
    ``sight2``. Then the player features (codes of :data:`PLAYER_CODES`)
    and the body slots ``[1, features...]`` (codes of
    :data:`FEATURE_CODES`) are written, every number clipped to
    ``[-limit, limit]`` as it is written (``limit >= 0``; the zeros need no
    clipping): the numbers of :func:`player_features`, :func:`nearest_bodies`
    and :func:`clip_rows` in one call.
    """
    k_count = player_rows.shape[0]
    n_table = kind_of.shape[0]
    best_d = np.empty((k_count, max(nearest, 1)))
    best_r = np.empty((k_count, max(nearest, 1)), dtype=np.int64)
    count = np.zeros(k_count, dtype=np.int64)
    if nearest > 0:
        for i in range(pos.shape[0]):
            w = world[i]
            if w < 0 or w >= k_count:
                continue
            p = player_rows[w]
            if p < 0 or p == i:
                continue
            t = int(prefab[i])
            if t < -1:
                t = -1
            if t > n_table - 2:
                t = n_table - 2
            if t < 0:
                t += n_table
            if kind_of[t] < 0:
                continue
            dx = pos[i, 0] - pos[p, 0]
            dy = pos[i, 1] - pos[p, 1]
            d2 = dx * dx + dy * dy
            if not d2 <= sight2:
                continue
            n = count[w]
            if n == nearest and d2 >= best_d[w, n - 1]:
                continue
            j = n if n < nearest else nearest - 1
            while j > 0 and best_d[w, j - 1] > d2:
                best_d[w, j] = best_d[w, j - 1]
                best_r[w, j] = best_r[w, j - 1]
                j -= 1
            best_d[w, j] = d2
            best_r[w, j] = i
            if n < nearest:
                count[w] = n + 1
    width = (out.shape[1] - player_width) // nearest if nearest > 0 else 0
    for k in range(k_count):
        p = player_rows[k]
        if p < 0:
            continue
        col = 0
        for f in player_features:
            if f == 0:
                out[k, col] = _clipped((pos[p, 0] - (origin_x + half_x)) / half_x, limit)
                out[k, col + 1] = _clipped((pos[p, 1] - (origin_y + half_y)) / half_y, limit)
                col += 2
            elif f == 1:
                out[k, col] = _clipped(vel[p, 0] / velocity_scale, limit)
                out[k, col + 1] = _clipped(vel[p, 1] / velocity_scale, limit)
                col += 2
            elif f == 2:
                out[k, col] = _clipped(math.cos(heading[p]), limit)
                out[k, col + 1] = _clipped(math.sin(heading[p]), limit)
                col += 2
            else:
                out[k, col] = _clipped(health[k], limit)
                col += 1
        px, py = pos[p, 0], pos[p, 1]
        for slot in range(count[k]):
            r = best_r[k, slot]
            base = player_width + slot * width
            out[k, base] = _clipped(1.0, limit)
            col = base + 1
            for f in features:
                if f == 0:
                    out[k, col] = _clipped((pos[r, 0] - px) / position_scale, limit)
                    out[k, col + 1] = _clipped((pos[r, 1] - py) / position_scale, limit)
                    col += 2
                elif f == 1:
                    out[k, col] = _clipped((vel[r, 0] - vel[p, 0]) / velocity_scale, limit)
                    out[k, col + 1] = _clipped((vel[r, 1] - vel[p, 1]) / velocity_scale, limit)
                    col += 2
                elif f == 2:
                    out[k, col] = _clipped(radius[r] / position_scale, limit)
                    col += 1
                else:
                    t = int(prefab[r])
                    if t < -1:
                        t = -1
                    if t > n_table - 2:
                        t = n_table - 2
                    if t < 0:
                        t += n_table
                    out[k, col + kind_of[t]] = _clipped(1.0, limit)
                    col += n_kinds
