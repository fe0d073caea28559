"""Compiled kernels for :mod:`popecs.physics.targets` and the target-seeking forces.

- :func:`nearest_sorted`: for each query point, the nearest of a set of
  points sorted along one axis (a sweep outward from the query's place in
  that order, stopping once the axis gap alone exceeds the best distance).
"""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel


@kernel
def nearest_sorted(qs: np.ndarray, qt: np.ndarray, ss: np.ndarray, st: np.ndarray, order: np.ndarray,
                   start: np.ndarray, max_d2: float, exclude: np.ndarray, out_index: np.ndarray,
                   out_dist: np.ndarray) -> None:
    """Nearest target of each query, written to ``out_index`` (-1: none within reach) and ``out_dist``.

    Targets are given sorted by their sweep coordinate ``ss`` (``st`` the
    other coordinate, ``order`` their original indices); queries by
    ``qs, qt`` in the same axes, ``start[i]`` the query's insertion point in
    ``ss``. A target counts when its squared distance is ``<= max_d2``;
    equal distances go to the lowest original index. ``exclude[i]`` is an
    original target index query ``i`` must not get (-1: none), e.g. itself.
    Squared distances are ``ds * ds + dt * dt``, so the axis gap squared is
    a lower bound that ends the sweep on each side.
    """
    m = len(ss)
    for i in range(len(qs)):
        s, t, skip = qs[i], qt[i], exclude[i]
        best = max_d2
        best_j = -1
        p = start[i]
        for side in range(2):
            j = p if side == 0 else p - 1
            step = 1 if side == 0 else -1
            while 0 <= j < m:
                ds = ss[j] - s
                gap = ds * ds
                if gap > best:
                    break
                oj = order[j]
                if oj != skip:
                    dt = st[j] - t
                    d2 = gap + dt * dt
                    if best_j < 0:
                        if d2 <= best:
                            best = d2
                            best_j = oj
                    elif d2 < best or (d2 == best and oj < best_j):
                        best = d2
                        best_j = oj
                j += step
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
