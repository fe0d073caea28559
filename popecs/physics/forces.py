"""Forces: Pop's cForce family as bulk numpy operations.

A force computes the acceleration it gives a set of rows (Pop:
acceleration = sum of forces / mass). Each world force has a bit; a body's
``forces`` column says which forces act on it. Write your own force by
subclassing :class:`Force` (a dataclass, so save files can rebuild it) and
decorating it with :func:`popecs.ecs.components.component`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from popecs.ecs import validate as v
from popecs.ecs.columns import Columns
from popecs.ecs.components import component
from popecs.physics import _kernels

if TYPE_CHECKING:
    from popecs.ecs.world import World


class Force:
    """Base of all forces: ``acceleration(columns, rows, dt)`` returns (k, 2) or a broadcastable (2,).

    ``dt`` is the step the acceleration will be applied over, so stiff forces
    (strong drag on a light body) can stay stable instead of overshooting.
    Forces that need more than the columns (another body as their target)
    override :meth:`add_to_world`, which the force system calls each step.
    """

    def attach(self, world: World) -> None:
        """Called once by :meth:`World.add_force <popecs.ecs.world.World.add_force>`: add columns this force needs.

        The default needs none. A force keeping per-body state (the evade
        force's dart speed, the chain target) adds its column here, so the
        world has it before any body is saved or loaded.
        """

    def add_to_world(self, world: World, force_acc: np.ndarray, masks: np.ndarray, flag: np.uint32,
                     dt: float) -> None:
        """Add this force's acceleration to ``force_acc`` on the rows whose ``masks`` have ``flag``.

        What the force system calls each step (``force_acc`` and ``masks``
        are the live rows' columns). The default is :meth:`add_to` on the
        world's columns; forces with targets override this.
        """
        self.add_to(force_acc, world.columns, masks, flag, dt)

    def acceleration_of(self, world: World, entity: int, dt: float = 0.0) -> tuple[float, float]:
        """The acceleration this force gives the one body ``entity`` now (a thin view of the bulk form).

        It runs :meth:`add_to_world` with only that body selected, so a
        force's side effects on that body happen as in a step (the evade
        force's dart speed, a spring rod's snap).
        """
        cols = world.columns
        row = world.row_of(entity)
        n = len(cols)
        masks = np.zeros(n, dtype=np.uint32)
        masks[row] = 1
        acc = np.zeros((n, 2))
        self.add_to_world(world, acc, masks, np.uint32(1), dt)
        return float(acc[row, 0]), float(acc[row, 1])

    def acceleration(self, columns: Columns, rows: np.ndarray | slice, dt: float) -> np.ndarray:
        """Acceleration this force gives the bodies in ``rows`` over the next ``dt`` seconds (force / mass)."""
        raise NotImplementedError

    def uniform_acceleration(self) -> tuple[float, float] | None:
        """The one acceleration this force gives every body it acts on, or None when it varies (the default)."""
        return None

    def add_to(self, force_acc: np.ndarray, columns: Columns, masks: np.ndarray, flag: np.uint32, dt: float) -> None:
        """Add this force's acceleration to ``force_acc`` on the rows whose ``masks`` have ``flag``.

        The default asks :meth:`acceleration` for those rows (a slice when it
        acts on every body); forces with a compiled form override this.
        """
        has = (masks & flag) != 0
        count = int(np.count_nonzero(has))
        if count == 0:
            return
        rows = slice(None) if count == len(masks) else np.flatnonzero(has)
        acc = np.asarray(self.acceleration(columns, rows, dt))
        if acc.ndim == 1:  # one vector for all: add it column by column (no (N, 2) broadcast)
            force_acc[rows, 0] += acc[0]
            force_acc[rows, 1] += acc[1]
        else:
            force_acc[rows] += acc


def _unit(direction: tuple[float, float], where: str) -> tuple[float, float]:
    dx, dy = v.vec2(where, direction)
    norm = math.hypot(dx, dy)
    if norm == 0:
        raise v.ComponentValueError(f"{where} must be a non-zero vector, got {direction!r}")
    return dx / norm, dy / norm


@component
@dataclass
class Gravity(Force):
    """Uniform gravity: force = intensity * mass * direction, so every body accelerates alike."""

    intensity: float = 25.0
    direction: tuple[float, float] = (0.0, -1.0)

    def __post_init__(self) -> None:
        self.intensity = v.finite_scalar("Gravity.intensity", self.intensity)
        dx, dy = v.vec2("Gravity.direction", self.direction)  # kept as given, for save files
        self.direction = (dx, dy)
        self._acc = np.array(_unit(self.direction, "Gravity.direction")) * self.intensity

    def acceleration(self, columns: Columns, rows: np.ndarray | slice, dt: float) -> np.ndarray:
        """The same acceleration for every body: intensity along the direction."""
        return self._acc

    def uniform_acceleration(self) -> tuple[float, float] | None:
        """Intensity along the direction (None for a subclass with its own ``acceleration``)."""
        if type(self).acceleration is not Gravity.acceleration:
            return None
        return float(self._acc[0]), float(self._acc[1])

    def add_to(self, force_acc: np.ndarray, columns: Columns, masks: np.ndarray, flag: np.uint32, dt: float) -> None:
        """One compiled pass adding the constant acceleration (a subclass's own ``acceleration`` is honoured)."""
        acc = self.uniform_acceleration()
        if acc is None:
            super().add_to(force_acc, columns, masks, flag, dt)
            return
        _kernels.add_uniform(force_acc, masks, flag, acc[0], acc[1])


@component
@dataclass
class Drag(Force):
    """Drag toward a wind velocity: force = coefficient * (wind - velocity).

    Integrated exactly over the step (the velocity relaxes toward the wind as
    exp(-coefficient / mass * t)), so even a huge coefficient on a feather
    never overshoots: it just reaches the wind.
    """

    coefficient: float = 0.5
    wind: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        self.coefficient = v.non_negative("Drag.coefficient", self.coefficient)
        self.wind = v.vec2("Drag.wind", self.wind)
        self._wind = np.array(self.wind)

    def acceleration(self, columns: Columns, rows: np.ndarray | slice, dt: float) -> np.ndarray:
        """The acceleration that moves each velocity as far toward the wind as exact decay would in ``dt``."""
        vel = columns.vel[rows]
        rate = self.coefficient / columns.mass[rows]
        if dt > 0:
            # (1 - exp(-k dt)) / dt, written with expm1 for small k dt; tends to k as dt -> 0
            rate = np.expm1(-rate * dt)
            rate *= -1.0 / dt
        out = np.empty(vel.shape)
        for axis in (0, 1):  # column by column: numpy broadcasts (N, 2) against (2,) slowly
            np.subtract(self._wind[axis], vel[:, axis], out=out[:, axis])
            out[:, axis] *= rate
        return out

    def add_to(self, force_acc: np.ndarray, columns: Columns, masks: np.ndarray, flag: np.uint32, dt: float) -> None:
        """The rates in numpy (its ``expm1``), the rest in one compiled pass: :meth:`acceleration`'s arithmetic."""
        if type(self).acceleration is not Drag.acceleration:
            super().add_to(force_acc, columns, masks, flag, dt)
            return
        rate = self.coefficient / columns.mass
        if dt > 0:
            rate = np.expm1(-rate * dt)
            rate *= -1.0 / dt
        _kernels.add_drag(force_acc, masks, flag, columns.vel, rate, float(self.wind[0]), float(self.wind[1]))


@component
@dataclass
class PointGravity(Force):
    """Attraction toward a point: force = intensity * mass / max(d, min_distance)**2 along the line to it."""

    intensity: float = 10.0
    center: tuple[float, float] = (0.0, 0.0)
    min_distance: float = 0.5
    _center: np.ndarray = field(init=False, repr=False, compare=False, default_factory=lambda: np.zeros(2))

    def __post_init__(self) -> None:
        self.intensity = v.finite_scalar("PointGravity.intensity", self.intensity)
        self.center = v.vec2("PointGravity.center", self.center)
        self.min_distance = v.positive("PointGravity.min_distance", self.min_distance)
        self._center = np.array(self.center)

    def acceleration(self, columns: Columns, rows: np.ndarray | slice, dt: float) -> np.ndarray:
        """Toward the centre, falling off with the square of the distance."""
        delta = self._center - columns.pos[rows]
        dist = np.maximum(np.hypot(delta[:, 0], delta[:, 1]), self.min_distance)
        accel: np.ndarray = delta * (self.intensity / dist**3)[:, None]
        return accel


FORCE_TYPES: dict[str, type[Force]] = {"gravity": Gravity, "drag": Drag, "point_gravity": PointGravity}
