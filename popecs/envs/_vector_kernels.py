"""Compiled observation for a batch of worlds: :func:`popecs.envs.spec.observe`'s numbers, every world in one call."""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel

#: the body feature codes :func:`observe_worlds` takes, in :data:`popecs.envs.spec.BODY_WIDTH` names
FEATURE_CODES = {"offset": 0, "velocity": 1, "radius": 2, "kind": 3}
#: the player feature codes :func:`observe_worlds` takes, in :data:`popecs.envs.spec.PLAYER_WIDTH` names
PLAYER_CODES = {"position": 0, "velocity": 1, "heading": 2, "health": 3}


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
    clipping): the numbers of the old separate player, body and clip passes
    (which :func:`clip_rows` did afterwards) in one call.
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
