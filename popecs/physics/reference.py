"""The physics step in plain whole-column numpy: the references the compiled kernels are tested against.

:mod:`popecs.physics._kernels` does the same arithmetic row by row; the
tests hold the kernels to bit-identical results against these functions
over random scenes (edges of every kind, fixed bodies, absurd speeds).
They are not on any per-step path.
"""
from __future__ import annotations

import numpy as np

from popecs.ecs.border import Border
from popecs.ecs.columns import Columns
from popecs.physics.border import BOUNCE, WRAP, DIE

__all__ = ["age_reference", "apply_edges_reference", "integrate_reference", "object_gravity_reference",
           "seek_reference", "spring_reference"]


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


def apply_edges_reference(border: Border, pos: np.ndarray, vel: np.ndarray, radius: np.ndarray,
                bounciness: np.ndarray, edge_x: np.ndarray, edge_y: np.ndarray) -> np.ndarray:
    """:func:`popecs.physics.border.apply_edges` in numpy, axis by axis."""
    dead_x = _edge_axis(pos[:, 0], vel[:, 0], radius, bounciness, edge_x, border.xmin, border.xmax)
    dead_y = _edge_axis(pos[:, 1], vel[:, 1], radius, bounciness, edge_y, border.ymin, border.ymax)
    parts = [d for d in (dead_x, dead_y) if d is not None]
    if not parts:
        return np.empty(0, dtype=np.intp)
    return np.unique(np.concatenate(parts))



def integrate_reference(cols: Columns, border: Border, dt: float) -> np.ndarray:
    """:class:`popecs.physics.systems.IntegrateSystem`'s step in numpy on ``cols``; returns the rows to delete."""
    pos, vel = cols.pos, cols.vel
    cols.prev_pos[:] = pos
    cols.prev_heading[:] = cols.heading
    # fixed bodies (usually a few: walls, a hoop) ride along in the bulk update and are put back after
    fixed_rows = np.flatnonzero(cols.fixed)
    fixed_vel = vel[fixed_rows] if len(fixed_rows) else None
    dv = np.add(cols.acc, cols.force_acc)
    dv *= dt
    vel += dv
    if not np.isfinite(vel).all():  # an overflow (absurd forces): stop those bodies rather than spread inf/NaN
        vel[~np.isfinite(vel)] = 0.0
    max_speed = cols.max_speed
    vx, vy = vel[:, 0], vel[:, 1]
    with np.errstate(over="ignore"):  # a huge speed squares to inf: still "over", and clamped by hypot below
        speed2 = vx * vx
        speed2 += vy * vy
    over = speed2 > max_speed * max_speed
    if over.any():
        idx = np.flatnonzero(over)
        speed = np.hypot(vel[idx, 0], vel[idx, 1])  # hypot: no overflow where speed**2 would
        vel[idx] *= (max_speed[idx] / speed)[:, None]
    pos += np.multiply(vel, dt, out=dv)
    if not np.isfinite(pos).all():  # overflowed past any border: put those back where they were
        bad = ~np.isfinite(pos)
        pos[bad] = cols.prev_pos[bad]
        vel[bad] = 0.0
    dead = apply_edges_reference(border, pos, vel, cols.radius, cols.bounciness, cols.edge_x, cols.edge_y)
    if fixed_vel is not None:
        vel[fixed_rows] = fixed_vel
        pos[fixed_rows] = cols.prev_pos[fixed_rows]
        if len(dead):
            dead = dead[~cols.fixed[dead]]
    return dead


def age_reference(cols: Columns, dt: float) -> np.ndarray:
    """:class:`popecs.physics.systems.AgeSystem`'s step in numpy; returns the rows past their lifetime."""
    age = cols.age
    age += dt
    return np.flatnonzero(age >= cols.lifetime)


# -- the steering forces (popecs.physics.steering), one numpy expression per law ------------------------------------
# Each takes the bodies' columns and, per body, its target's position (and velocity / mass) with ``has`` saying
# whether it has one, and returns the acceleration; the compiled kernels must give exactly these numbers.

def _toward(pos: np.ndarray, tpos: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    dx = tpos[:, 0] - pos[:, 0]
    dy = tpos[:, 1] - pos[:, 1]
    return dx, dy, np.sqrt(dx * dx + dy * dy)


def seek_reference(pos: np.ndarray, vel: np.ndarray, max_speed: np.ndarray, tpos: np.ndarray, has: np.ndarray,
                   intensity: float, speed: float, dt: float) -> np.ndarray:
    """Seek: ``a * unit(min(speed, max_speed) * dir - v)`` (``intensity * dir`` at infinite speed).

    ``a = min(intensity, |f| / dt)`` where ``f`` is that wanted velocity change (no overshoot in one step).
    """
    dx, dy, d = _toward(pos, tpos)
    live = has & (d > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        ux, uy = dx / d, dy / d
        s = np.minimum(speed, max_speed)
        fx, fy = s * ux - vel[:, 0], s * uy - vel[:, 1]
        f = np.sqrt(fx * fx + fy * fy)
        a = np.where(f < intensity * dt, f / dt, intensity) if dt > 0 else np.full(len(f), intensity)
        ax = np.where(np.isinf(s), intensity * ux, a * (fx / f))
        ay = np.where(np.isinf(s), intensity * uy, a * (fy / f))
    live &= np.isinf(s) | (f > 0)
    return np.where(live[:, None], np.stack([ax, ay], axis=1), 0.0)


def spring_reference(pos: np.ndarray, vel: np.ndarray, mass: np.ndarray, tpos: np.ndarray, tvel: np.ndarray,
                     has: np.ndarray, stiffness: float, rest_length: float, damping: float) -> np.ndarray:
    """Spring (no rod): ``(stiffness * (d - rest_length) * u + damping * (v_t - v)) / mass``."""
    dx, dy, d = _toward(pos, tpos)
    fx = damping * (tvel[:, 0] - vel[:, 0])
    fy = damping * (tvel[:, 1] - vel[:, 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        pull = np.where(d > 0, stiffness * (d - rest_length) / d, 0.0)
    fx = np.where(d > 0, fx + pull * dx, fx)
    fy = np.where(d > 0, fy + pull * dy, fy)
    return np.where(has[:, None], np.stack([fx / mass, fy / mass], axis=1), 0.0)


def object_gravity_reference(pos: np.ndarray, tpos: np.ndarray, tmass: np.ndarray, has: np.ndarray,
                             intensity: float, min_distance: float) -> np.ndarray:
    """Object gravity: ``intensity * m_t / max(d, min_distance)**2`` along the unit vector to the target."""
    dx, dy, d = _toward(pos, tpos)
    r = np.maximum(d, min_distance)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = intensity * tmass / (r * r) / d
    live = has & (d > 0)
    return np.where(live[:, None], np.stack([a * dx, a * dy], axis=1), 0.0)
