"""Compiled kernels for :mod:`popecs.physics.targets` and the target-seeking forces.

- :func:`nearest_grid`: for each query point, the nearest of a set of
  points binned in a uniform grid (rings of cells searched outward until the
  next ring cannot hold anything nearer).
- ``add_seek``, ``add_evade``, ``add_spring``, ``add_object_gravity``,
  ``add_vortex``: the steering forces of :mod:`popecs.physics.steering`,
  each one pass over the bodies it acts on.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel


@kernel
def _scan(start: np.ndarray, members: np.ndarray, c: int, sx: np.ndarray, sy: np.ndarray, x: float, y: float,
          skip: int, best: float, best_j: int) -> tuple[float, int]:
    """The targets of cell ``c`` against the best so far: (best squared distance, its target), ties to the lowest.

    ``sx, sy`` are the targets' coordinates in cell order (``members[p]`` is the target at place ``p``).
    """
    for p in range(start[c], start[c + 1]):
        j = members[p]
        if j == skip:
            continue
        dx = sx[p] - x
        dy = sy[p] - y
        d2 = dx * dx + dy * dy
        if best_j < 0:
            if d2 <= best:
                best = d2
                best_j = j
        elif d2 < best or (d2 == best and j < best_j):
            best = d2
            best_j = j
    return best, best_j


@kernel
def nearest_grid(qx: np.ndarray, qy: np.ndarray, tx: np.ndarray, ty: np.ndarray, max_d2: float,
                 exclude: np.ndarray, out_index: np.ndarray, out_dist: np.ndarray) -> None:
    """Nearest target of each query, written to ``out_index`` (-1: none within reach) and ``out_dist``.

    The targets ``(tx, ty)`` are binned into a uniform grid over their
    bounding box, about one per cell; each query searches rings of cells
    around its own (its cell clamped into the grid) outward, and stops once
    the unsearched cells, all beyond the searched square's open sides, are
    farther than the best found (or than ``max_distance``). A target counts
    when its squared distance ``dx * dx + dy * dy`` is ``<= max_d2``; equal
    distances go to the lowest target index; ``exclude[i]`` is a target
    query ``i`` must not get (-1: none). Coordinates must be finite.
    """
    m = len(tx)
    x0 = tx.min()
    x1 = tx.max()
    y0 = ty.min()
    y1 = ty.max()
    w = x1 - x0
    hh = y1 - y0
    h = max(math.sqrt(w * hh / m), w / m, hh / m)  # about one target per cell
    if not h > 0.0:
        h = 1.0  # every target at one point: one cell
    gx = int(w / h) + 1  # h >= w / m: at most m + 1 columns (and rows), about m cells in all
    gy = int(hh / h) + 1
    # bin the targets (counting sort by cell, each cell's targets in index order)
    cell = np.empty(m, dtype=np.intp)
    start = np.zeros(gx * gy + 1, dtype=np.intp)
    for j in range(m):
        cx = min(int((tx[j] - x0) / h), gx - 1)
        cy = min(int((ty[j] - y0) / h), gy - 1)
        c = cy * gx + cx
        cell[j] = c
        start[c + 1] += 1
    for c in range(gx * gy):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    members = np.empty(m, dtype=np.intp)
    sx = np.empty(m)
    sy = np.empty(m)
    for j in range(m):
        c = cell[j]
        p = fill[c]
        members[p] = j
        sx[p] = tx[j]
        sy[p] = ty[j]
        fill[c] += 1
    max_ring = max(gx, gy)
    for i in range(len(qx)):
        x = qx[i]
        y = qy[i]
        skip = exclude[i]
        fx = (x - x0) / h
        fy = (y - y0) / h
        cx = 0 if fx < 0.0 else (gx - 1 if fx >= gx - 1 else int(fx))
        cy = 0 if fy < 0.0 else (gy - 1 if fy >= gy - 1 else int(fy))
        best = max_d2
        best_j = -1
        for r in range(max_ring + 1):  # (the last ring always reaches every edge of the grid)
            for iy in range(max(cy - r, 0), min(cy + r, gy - 1) + 1):
                if iy == cy - r or iy == cy + r:  # the ring's top or bottom row: every cell along it
                    for ix in range(max(cx - r, 0), min(cx + r, gx - 1) + 1):
                        best, best_j = _scan(start, members, iy * gx + ix, sx, sy, x, y, skip, best, best_j)
                else:  # a row between: the ring's left and right cells
                    if cx - r >= 0:
                        best, best_j = _scan(start, members, iy * gx + cx - r, sx, sy, x, y, skip, best, best_j)
                    if cx + r < gx:
                        best, best_j = _scan(start, members, iy * gx + cx + r, sx, sy, x, y, skip, best, best_j)
            # how far the unsearched cells are: the distance from the query to the searched square's open sides
            # (less a hair, in cell units, for the rounding of the binning); a side at the grid's edge is closed
            b = math.inf
            if cx - r > 0:
                b = min(b, fx - (cx - r))
            if cx + r < gx - 1:
                b = min(b, (cx + r + 1) - fx)
            if cy - r > 0:
                b = min(b, fy - (cy - r))
            if cy + r < gy - 1:
                b = min(b, (cy + r + 1) - fy)
            if math.isinf(b):
                break  # every cell searched
            reach = max(b - 1e-6, 0.0) * h
            if reach * reach > best:
                break  # nothing unsearched can be nearer (or within max_distance)
        out_index[i] = best_j
        out_dist[i] = math.sqrt(best) if best_j >= 0 else math.inf


@kernel
def add_seek(force_acc: np.ndarray, rows: np.ndarray, pos: np.ndarray, vel: np.ndarray, max_speed: np.ndarray,
             tpos: np.ndarray, tindex: np.ndarray, accel: float, speed: float, dt: float) -> None:
    """Pop's seek (Reynolds' steering): ``force_acc += a * unit(s * dir - v)`` toward each body's target.

    ``dir`` is the unit vector to the target ``tpos[tindex[i]]`` (none when
    ``tindex[i] < 0`` or the body is on it); ``s = min(speed, max_speed)``,
    and with ``s`` infinite the steering is ``accel * dir``. ``a`` is
    ``accel``, or less where that would overshoot the wanted velocity within
    the step: ``min(accel, |s * dir - v| / dt)``.
    """
    for i in range(len(rows)):
        j = tindex[i]
        if j < 0:
            continue
        k = rows[i]
        dx = tpos[j, 0] - pos[k, 0]
        dy = tpos[j, 1] - pos[k, 1]
        d = math.sqrt(dx * dx + dy * dy)
        if d == 0.0:
            continue
        ux = dx / d
        uy = dy / d
        s = min(speed, max_speed[k])
        if math.isinf(s):
            force_acc[k, 0] += accel * ux
            force_acc[k, 1] += accel * uy
            continue
        fx = s * ux - vel[k, 0]
        fy = s * uy - vel[k, 1]
        f = math.sqrt(fx * fx + fy * fy)
        if f == 0.0:
            continue
        a = accel
        if dt > 0.0 and f < a * dt:
            a = f / dt
        force_acc[k, 0] += a * (fx / f)
        force_acc[k, 1] += a * (fy / f)


@kernel
def _personality(entity: int) -> bool:
    """A fixed left-or-right bit per entity (Pop's personality bit): the top bit of a multiplicative hash."""
    h = np.uint64(entity) * np.uint64(0x9E3779B97F4A7C15)
    return bool((h >> np.uint64(63)) == np.uint64(1))


@kernel
def add_evade(force_acc: np.ndarray, rows: np.ndarray, pos: np.ndarray, vel: np.ndarray, heading: np.ndarray,
              max_speed: np.ndarray, base_speed: np.ndarray, entity: np.ndarray, eindex: np.ndarray, accel: float,
              dart: float, ignore_cos: float, dodge_cos: float, dt: float) -> None:
    """Pop's class evade: flee each body's nearest enemy (row ``eindex[i]`` of the same columns, -1: none).

    With ``e`` the unit vector from the enemy to the body and ``t`` the
    enemy's direction of motion (its velocity's, or its heading's when at
    rest), ``c = e . t``. No enemy, or ``c < ignore_cos`` (it moves away):
    no force, and a darting body gets its standard max speed back. Else,
    ``c > dodge_cos`` (it comes straight on) turns ``e`` by +-90 degrees
    (the entity's personality bit picks the side); the body darts (max speed
    ``dart`` times its standard one, kept in ``base_speed``; NaN: not
    darting) and ``force_acc += a * unit(max_speed * e - v)``, ``a`` being
    ``accel`` or, where that would overshoot within the step, ``|max_speed * e - v| / dt``.
    """
    for i in range(len(rows)):
        k = rows[i]
        j = eindex[i]
        flee = False
        ex = 0.0
        ey = 0.0
        if j >= 0:
            dx = pos[k, 0] - pos[j, 0]
            dy = pos[k, 1] - pos[j, 1]
            d = math.sqrt(dx * dx + dy * dy)
            if d > 0.0:
                ex = dx / d
                ey = dy / d
                tx = vel[j, 0]
                ty = vel[j, 1]
                t = math.sqrt(tx * tx + ty * ty)
                if t > 0.0:
                    tx /= t
                    ty /= t
                else:
                    tx = math.cos(heading[j])
                    ty = math.sin(heading[j])
                c = ex * tx + ey * ty
                flee = c >= ignore_cos
                if flee and c > dodge_cos:
                    if _personality(entity[k]):  # turn +90 degrees
                        ex, ey = -ey, ex
                    else:
                        ex, ey = ey, -ex
        if not flee:
            if not math.isnan(base_speed[k]):  # stop darting
                max_speed[k] = base_speed[k]
                base_speed[k] = math.nan
            continue
        if math.isnan(base_speed[k]):
            base_speed[k] = max_speed[k]
        s = dart * base_speed[k]
        max_speed[k] = s
        if math.isinf(s):
            force_acc[k, 0] += accel * ex
            force_acc[k, 1] += accel * ey
            continue
        fx = s * ex - vel[k, 0]
        fy = s * ey - vel[k, 1]
        f = math.sqrt(fx * fx + fy * fy)
        if f > 0.0:
            a = accel
            if dt > 0.0 and f < a * dt:
                a = f / dt
            force_acc[k, 0] += a * (fx / f)
            force_acc[k, 1] += a * (fy / f)


@kernel
def add_spring(force_acc: np.ndarray, rows: np.ndarray, pos: np.ndarray, vel: np.ndarray, mass: np.ndarray,
               tpos: np.ndarray, tvel: np.ndarray, tindex: np.ndarray, stiffness: float, rest_length: float,
               damping: float, rod: bool) -> None:
    """A damped spring to each body's target: ``F = stiffness * (d - rest_length) * u + damping * (v_t - v)``.

    ``u`` is the unit vector to the target, ``d`` the distance, ``v_t`` the
    target's velocity; ``force_acc += F / mass``. With ``rod``, a body
    closer than ``rest_length`` is moved out to it along the line (Pop's
    spring rod) and feels no force that step. A body on its target feels
    only the damping.
    """
    for i in range(len(rows)):
        j = tindex[i]
        if j < 0:
            continue
        k = rows[i]
        dx = tpos[j, 0] - pos[k, 0]
        dy = tpos[j, 1] - pos[k, 1]
        d = math.sqrt(dx * dx + dy * dy)
        if rod and d < rest_length and d > 0.0:
            pos[k, 0] = tpos[j, 0] - dx / d * rest_length
            pos[k, 1] = tpos[j, 1] - dy / d * rest_length
            continue
        fx = damping * (tvel[j, 0] - vel[k, 0])
        fy = damping * (tvel[j, 1] - vel[k, 1])
        if d > 0.0:
            pull = stiffness * (d - rest_length) / d
            fx += pull * dx
            fy += pull * dy
        force_acc[k, 0] += fx / mass[k]
        force_acc[k, 1] += fy / mass[k]


@kernel
def add_object_gravity(force_acc: np.ndarray, rows: np.ndarray, pos: np.ndarray, tpos: np.ndarray,
                       tmass: np.ndarray, tindex: np.ndarray, intensity: float, min_distance: float) -> None:
    """Pull toward each body's target body: ``force_acc += intensity * m_t / max(d, min_distance)**2 * u``.

    (Pop's object gravity G m1 m2 / d**2, divided by the body's own mass.)
    A body on its target feels nothing.
    """
    for i in range(len(rows)):
        j = tindex[i]
        if j < 0:
            continue
        k = rows[i]
        dx = tpos[j, 0] - pos[k, 0]
        dy = tpos[j, 1] - pos[k, 1]
        d = math.sqrt(dx * dx + dy * dy)
        if d == 0.0:
            continue
        r = max(d, min_distance)
        a = intensity * tmass[j] / (r * r) / d
        force_acc[k, 0] += a * dx
        force_acc[k, 1] += a * dy


@kernel
def add_vortex(force_acc: np.ndarray, rows: np.ndarray, pos: np.ndarray, vel: np.ndarray, rate: np.ndarray,
               cx: float, cy: float, cos_a: float, sin_a: float, spin: float) -> None:
    """Pop's vortex: drag toward a swirling wind, ``force_acc += (w - v) * rate``, row by row.

    ``w = spin * R(a) (pos - centre)``, the offset from the centre turned by
    the spiral angle ``a`` (given as its cosine and sine) and scaled by
    ``spin``; ``rate[i]`` is the drag rate of row ``rows[i]``.
    """
    for i in range(len(rows)):
        k = rows[i]
        ox = pos[k, 0] - cx
        oy = pos[k, 1] - cy
        wx = spin * (cos_a * ox - sin_a * oy)
        wy = spin * (sin_a * ox + cos_a * oy)
        force_acc[k, 0] += (wx - vel[k, 0]) * rate[i]
        force_acc[k, 1] += (wy - vel[k, 1]) * rate[i]
