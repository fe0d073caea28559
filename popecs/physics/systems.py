"""The physics systems: forces, integration with edges, and ageing, all over whole columns."""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from popecs.ecs import priorities
from popecs.ecs.system import System
from popecs.physics import _kernels
from popecs.physics.border import edge_bounds

if TYPE_CHECKING:
    from popecs.ecs.world import World


class ForceSystem(System):
    """Sums each body's forces into ``force_acc`` (acceleration = sum F / m).

    Each world force adds its part with :meth:`popecs.physics.forces.Force.add_to_world`
    (one compiled call for gravity, drag and each steering force), in the order the forces were added.
    """

    priority = priorities.FORCES

    def process(self, dt: float) -> None:
        """Zero ``force_acc``, then let every world force add its acceleration to the bodies it acts on."""
        cols = self.world.columns
        n = len(cols)
        forces = self.world.forces
        if not forces or n == 0:
            cols.force_acc.fill(0.0)
            return
        raw = cols.raw
        force_acc, masks = raw("force_acc"), raw("forces")
        todo = iter(enumerate(forces.values()))
        first = next(todo)[1]
        acc = first.uniform_acceleration()
        if acc is not None:  # the zeroing and the first (uniform) force in one pass
            _kernels.set_uniform(n, force_acc, masks, np.uint32(1), acc[0], acc[1])
        else:
            force_acc[:n] = 0.0
            first.add_to_world(self.world, force_acc[:n], masks[:n], np.uint32(1), dt)
        for bit, force in todo:
            force.add_to_world(self.world, force_acc[:n], masks[:n], np.uint32(1 << bit), dt)


class IntegrateSystem(System):
    """Moves bodies: v += a dt, clamp to max speed, x += v dt, then the border's edge strategies.

    Fixed bodies do not move. Bodies that hit a ``die`` edge are queued for
    deletion. One compiled pass over the rows
    (:func:`popecs.physics._kernels.integrate`; the numpy form it matches
    bit for bit is :func:`popecs.physics.reference.integrate_reference`).
    """

    priority = priorities.INTEGRATE

    def process(self, dt: float) -> None:
        """Advance every body by ``dt``."""
        world = self.world
        cols = world.columns
        n = len(cols)
        if n == 0:
            return
        raw = cols.raw  # the whole backing arrays: the kernel reads rows 0..n-1 (no slice views to make)
        dead = _kernels.integrate(n, raw("pos"), raw("vel"), raw("acc"), raw("force_acc"), raw("prev_pos"),
                                  raw("heading"), raw("prev_heading"), raw("max_speed"), raw("fixed"), raw("radius"),
                                  raw("bounciness"), raw("edge_x"), raw("edge_y"), float(dt), edge_bounds(world.border))
        if len(dead):
            world.delete_rows_later(dead)


class AgeSystem(System):
    """Ages bodies and queues those past their lifetime for deletion (one compiled pass)."""

    priority = priorities.INTEGRATE - 1

    def process(self, dt: float) -> None:
        """Add ``dt`` to every age; queue the rows that reached their lifetime."""
        cols = self.world.columns
        if len(cols) == 0:
            return
        expired = _kernels.age(cols.age, cols.lifetime, float(dt))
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
