"""Compiled kernels for the physics step (see :mod:`popecs.accel`): one call per system instead of dozens.

Each kernel does, row by row, exactly the arithmetic of the whole-column
numpy form it replaces (the same operations in the same order, IEEE, no
fused multiply-add), so results are bit-identical to it; the tests hold
them to that against the numpy references kept in
:mod:`popecs.physics.reference`.

- :func:`edges`: Pop's edge strategies against the border (bounce, wrap,
  clamp, die) on both axes.
- :func:`integrate`: v += a dt, non-finite guard, max speed, x += v dt,
  non-finite guard, edges; fixed bodies keep position and velocity.
- :func:`age`: age += dt, and the rows that reached their lifetime.
- :func:`add_uniform` / :func:`add_drag`: the common forces into ``force_acc``.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel
from popecs.ecs import validate as v

BOUNCE, WRAP, CLAMP, DIE = (v.EDGE_CODES[n] for n in ("bounce", "wrap", "clamp", "die"))


@kernel
def _floor_mod(a: float, w: float) -> float:
    """numpy's float ``np.mod(a, w)``: the remainder with the sign of ``w``."""
    m = float(np.fmod(a, w))
    if m != 0.0:
        if (w < 0.0) != (m < 0.0):
            m += w
    else:
        m = math.copysign(0.0, w)
    return m


@kernel
def _edge(p: float, vel: float, r: float, code: int, b: float, lo_edge: float, hi_edge: float,
          top: float) -> tuple[float, float, bool]:
    """One body on one axis: (position, velocity, hit) after its edge strategy; ``top`` is just below hi_edge."""
    out_lo = (p - r) < lo_edge
    out_hi = (p + r) > hi_edge
    if not (out_lo or out_hi):
        return p, vel, False
    lo = lo_edge + r
    hi = hi_edge - r
    if lo > hi:  # a body wider than the border sits in the middle
        mid = 0.5 * (lo_edge + hi_edge)
        lo = mid
        hi = mid
    q = p
    if code == BOUNCE:
        if out_lo:
            p = 2 * lo - p
            vel = abs(vel) * b
        else:
            p = 2 * hi - p
            vel = -abs(vel) * b
    elif code != WRAP:  # clamp and die stop at the edge
        # (numpy's maximum / minimum of equal values give the second: +0.0 for -0.0; NaN stays NaN)
        if out_lo:
            if vel <= 0.0:
                vel = 0.0
        elif vel >= 0.0:
            vel = 0.0
    if p <= lo:  # np.clip with array bounds: a tie gives the bound
        p = lo
    if p >= hi:
        p = hi
    if code == WRAP:  # wrapping uses the centre: only centres past the border itself move to the other side
        if q < lo_edge or q >= hi_edge:
            p = lo_edge + _floor_mod(q - lo_edge, hi_edge - lo_edge)
            if p >= top:
                p = top
        else:
            p = q
    return p, vel, True


@kernel
def edges(pos: np.ndarray, vel: np.ndarray, radius: np.ndarray, bounciness: np.ndarray, edge_x: np.ndarray,
          edge_y: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """Apply every body's edge strategies in place; returns the rows that hit a ``die`` edge (sorted).

    ``bounds`` is (xmin, xmax, ymin, ymax, x_top, y_top), the tops being the
    largest floats below xmax and ymax.
    """
    n = len(radius)
    xmin, xmax, ymin, ymax, x_top, y_top = bounds[0], bounds[1], bounds[2], bounds[3], bounds[4], bounds[5]
    dead = np.empty(n, dtype=np.intp)  # allocated once, never regrown in the loop (that would slow every row)
    n_dead = 0
    for k in range(n):
        r, b = radius[k], bounciness[k]
        px, vx, hit_x = _edge(pos[k, 0], vel[k, 0], r, edge_x[k], b, xmin, xmax, x_top)
        py, vy, hit_y = _edge(pos[k, 1], vel[k, 1], r, edge_y[k], b, ymin, ymax, y_top)
        if hit_x:
            pos[k, 0] = px
            vel[k, 0] = vx
        if hit_y:
            pos[k, 1] = py
            vel[k, 1] = vy
        if (hit_x and edge_x[k] == DIE) or (hit_y and edge_y[k] == DIE):
            dead[n_dead] = k
            n_dead += 1
    return dead[:n_dead]


@kernel
def integrate(n: int, pos: np.ndarray, vel: np.ndarray, acc: np.ndarray, force_acc: np.ndarray,
              prev_pos: np.ndarray, heading: np.ndarray, prev_heading: np.ndarray, max_speed: np.ndarray,
              fixed: np.ndarray, radius: np.ndarray, bounciness: np.ndarray, edge_x: np.ndarray,
              edge_y: np.ndarray, dt: float, bounds: np.ndarray) -> np.ndarray:
    """One integration step, in place, of rows ``0..n-1``; returns the (non-fixed) rows that hit a ``die`` edge.

    The arrays may be longer than ``n`` (the columns' whole backing arrays).

    ``bounds`` is (xmin, xmax, ymin, ymax, x_top, y_top), the tops being the
    largest floats below xmax and ymax. Per body: remember the position and
    heading; then, unless fixed, ``v += (acc + force_acc) * dt`` (a
    non-finite component becomes 0), clamp ``|v|`` to ``max_speed``,
    ``x += v * dt`` (a non-finite component goes back, its velocity 0), and
    the edge strategies.
    """
    xmin, xmax, ymin, ymax, x_top, y_top = bounds[0], bounds[1], bounds[2], bounds[3], bounds[4], bounds[5]
    dead = np.empty(n, dtype=np.intp)  # allocated once, never regrown in the loop (that would slow every row)
    n_dead = 0
    for k in range(n):
        px0, py0 = pos[k, 0], pos[k, 1]
        prev_pos[k, 0] = px0
        prev_pos[k, 1] = py0
        prev_heading[k] = heading[k]
        if fixed[k]:
            continue
        vx = vel[k, 0] + (acc[k, 0] + force_acc[k, 0]) * dt
        vy = vel[k, 1] + (acc[k, 1] + force_acc[k, 1]) * dt
        if not math.isfinite(vx):  # an overflow (absurd forces): stop the body rather than spread inf/NaN
            vx = 0.0
        if not math.isfinite(vy):
            vy = 0.0
        ms = max_speed[k]
        if vx * vx + vy * vy > ms * ms:
            speed = math.hypot(vx, vy)  # no overflow where speed**2 would
            f = ms / speed
            vx *= f
            vy *= f
        px = px0 + vx * dt
        py = py0 + vy * dt
        if not math.isfinite(px):  # overflowed past any border: put it back where it was
            px = px0
            vx = 0.0
        if not math.isfinite(py):
            py = py0
            vy = 0.0
        r, b = radius[k], bounciness[k]
        px, vx, hit_x = _edge(px, vx, r, edge_x[k], b, xmin, xmax, x_top)
        py, vy, hit_y = _edge(py, vy, r, edge_y[k], b, ymin, ymax, y_top)
        pos[k, 0] = px
        pos[k, 1] = py
        vel[k, 0] = vx
        vel[k, 1] = vy
        if (hit_x and edge_x[k] == DIE) or (hit_y and edge_y[k] == DIE):
            dead[n_dead] = k
            n_dead += 1
    return dead[:n_dead]


@kernel
def age(age: np.ndarray, lifetime: np.ndarray, dt: float) -> np.ndarray:
    """``age += dt`` in place; returns the rows whose age reached their lifetime, sorted."""
    n = len(age)
    count = 0
    for k in range(n):
        a = age[k] + dt
        age[k] = a
        if a >= lifetime[k]:
            count += 1
    expired = np.empty(count, dtype=np.intp)
    if count:
        count = 0
        for k in range(n):
            if age[k] >= lifetime[k]:
                expired[count] = k
                count += 1
    return expired


@kernel
def set_uniform(n: int, force_acc: np.ndarray, masks: np.ndarray, flag: np.uint32, ax: float, ay: float) -> int:
    """``force_acc[:n] = 0``, then ``+= (ax, ay)`` on the rows whose ``masks`` have ``flag``, in one pass; how many.

    The first force of a step: the zeroing and its addition at once (``0.0 + ax``, as zero-then-add gives).
    """
    count = 0
    for k in range(n):
        if masks[k] & flag:
            force_acc[k, 0] = 0.0 + ax
            force_acc[k, 1] = 0.0 + ay
            count += 1
        else:
            force_acc[k, 0] = 0.0
            force_acc[k, 1] = 0.0
    return count


@kernel
def add_uniform(force_acc: np.ndarray, masks: np.ndarray, flag: np.uint32, ax: float, ay: float) -> int:
    """``force_acc += (ax, ay)`` on the rows whose ``masks`` have ``flag``; returns how many."""
    count = 0
    for k in range(len(masks)):
        if masks[k] & flag:
            force_acc[k, 0] += ax
            force_acc[k, 1] += ay
            count += 1
    return count


@kernel
def add_drag(force_acc: np.ndarray, masks: np.ndarray, flag: np.uint32, vel: np.ndarray, rate: np.ndarray,
             wind_x: float, wind_y: float) -> int:
    """``force_acc += (wind - v) * rate`` on the rows with ``flag`` (drag; see :class:`popecs.physics.forces.Drag`).

    ``rate`` (one per row) comes from numpy's ``expm1``, which is not
    libm's to the last bit, so the drag stays bit-identical to its numpy form.
    """
    count = 0
    for k in range(len(masks)):
        if masks[k] & flag:
            force_acc[k, 0] += (wind_x - vel[k, 0]) * rate[k]
            force_acc[k, 1] += (wind_y - vel[k, 1]) * rate[k]
            count += 1
    return count
