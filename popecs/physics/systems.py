"""The physics systems: forces, integration with edges, and ageing, all over whole columns."""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from popecs.ecs import priorities
from popecs.ecs.system import System
from popecs.physics.border import apply_edges

if TYPE_CHECKING:
    from popecs.ecs.world import World


class ForceSystem(System):
    """Sums each body's forces into ``force_acc`` (acceleration = sum F / m)."""

    priority = priorities.FORCES

    def process(self, dt: float) -> None:
        cols = self.world.columns
        n = len(cols)
        force_acc = cols.force_acc
        force_acc[:] = 0.0
        if n == 0 or not self.world.forces:
            return
        masks = cols.forces
        for bit, force in enumerate(self.world.forces.values()):
            flag = np.uint32(1 << bit)
            has = (masks & flag) != 0
            count = int(np.count_nonzero(has))
            if count == 0:
                continue
            rows = slice(None) if count == n else np.flatnonzero(has)
            acc = np.asarray(force.acceleration(cols, rows, dt))
            if acc.ndim == 1:  # one vector for all: add it column by column (no (N, 2) broadcast)
                force_acc[rows, 0] += acc[0]
                force_acc[rows, 1] += acc[1]
            else:
                force_acc[rows] += acc


class IntegrateSystem(System):
    """Moves bodies: v += a dt, clamp to max speed, x += v dt, then the border's edge strategies.

    Fixed bodies do not move. Bodies that hit a ``die`` edge are queued for deletion.
    """

    priority = priorities.INTEGRATE
    _buffer: np.ndarray | None = None

    def _scratch(self, n: int) -> np.ndarray:
        if self._buffer is None or len(self._buffer) < n:
            self._buffer = np.empty((max(n, 1024) * 2, 2))
        return self._buffer[:n]

    def process(self, dt: float) -> None:
        world = self.world
        cols = world.columns
        if len(cols) == 0:
            return
        pos, vel = cols.pos, cols.vel
        cols.prev_pos[:] = pos
        cols.prev_heading[:] = cols.heading
        # fixed bodies (usually a few: walls, a hoop) ride along in the bulk update and are put back after
        fixed_rows = np.flatnonzero(cols.fixed)
        fixed_vel = vel[fixed_rows] if len(fixed_rows) else None
        dv = np.add(cols.acc, cols.force_acc, out=self._scratch(len(cols)))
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
        dead = apply_edges(world.border, pos, vel, cols.radius, cols.bounciness, cols.edge_x, cols.edge_y)
        if fixed_vel is not None:
            vel[fixed_rows] = fixed_vel
            pos[fixed_rows] = cols.prev_pos[fixed_rows]
            if len(dead):
                dead = dead[~cols.fixed[dead]]
        if len(dead):
            world.delete_rows_later(dead)


class AgeSystem(System):
    """Ages bodies and queues those past their lifetime for deletion."""

    priority = priorities.INTEGRATE - 1

    def process(self, dt: float) -> None:
        cols = self.world.columns
        if len(cols) == 0:
            return
        age = cols.age
        age += dt
        expired = np.flatnonzero(age >= cols.lifetime)
        if len(expired):
            self.world.delete_rows_later(expired)


class LifecycleSystem(System):
    """Applies the step's deferred deletes and spawns at one fixed point (Pop's service requests)."""

    priority = priorities.LIFECYCLE

    def process(self, dt: float) -> None:
        self.world.flush()


def physics_systems(world: World) -> list[System]:
    """The standard physics and lifecycle systems for ``world``."""
    return [ForceSystem(world), IntegrateSystem(world), AgeSystem(world), LifecycleSystem(world)]
