"""Pop's steering forces: vortex, seek, evade, spring and object gravity, over whole columns.

Each is a :class:`~popecs.physics.forces.Force` (a registered dataclass, so
save files rebuild it) whose per-step work is one compiled pass
(:mod:`popecs.physics._target_kernels`) over the bodies it acts on. The ones
that aim at something name their target the ways
:mod:`popecs.physics.targets` lists (the player, the nearest body of a tag,
a named entity, a fixed point, or each body's own chain target), resolved
for all bodies at once.

Pop's laws (force.cpp), and where popecs differs:

- **vortex** (cForceVortex): drag toward a wind that is the body's offset
  from the eye turned by the spiral angle; here the wind is also scaled by
  ``spin`` (1/s), and the drag is integrated exactly over the step like
  :class:`~popecs.physics.forces.Drag` (Pop's drag has an extra radius**2).
- **seek** (cForceObjectSeek, with Reynolds' trick and mass scaling):
  acceleration ``a * unit(max_speed * dir - v)``.
- **evade** (cForceClassEvade): the same away from the nearest body of a
  tag, ignoring one that moves away, dodging sideways from one coming
  straight on, and darting at ``dart`` times the max speed while fleeing.
  Pop multiplies by its intensity twice (as written in force.cpp); here
  ``acceleration`` is the acceleration, so Pop's EvadeBullet (8, twice) is
  ``acceleration = 64``.
- **spring** (cForceObjectSpringRod): a damped spring at a rest length;
  ``rod = true`` adds Pop's snap (never closer than the rest length).
- **object_gravity** (cForceObjectGravity): ``G * m_target / d**2`` toward
  a body (a moving sun).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from popecs.ecs import validate as v
from popecs.ecs.columns import ColumnSpec, Columns
from popecs.ecs.components import component
from popecs.physics import _target_kernels
from popecs.physics.forces import FORCE_TYPES, Force
from popecs.physics.targets import (TARGET_COLUMN, TARGET_COLUMN_SPEC, NamedEntity, Targets, check_target,
                                    resolve_targets)

if TYPE_CHECKING:
    from popecs.ecs.world import World

__all__ = ["DART_COLUMN", "Evade", "ObjectGravity", "Seek", "Spring", "TargetedForce", "Vortex"]

#: the column where a darting evader keeps its standard max speed (NaN: not darting)
DART_COLUMN = "standard_max_speed"
_DART_SPEC = ColumnSpec(np.float64, (), math.nan)


def _rows(masks: np.ndarray, flag: np.uint32) -> np.ndarray:
    """The rows whose ``masks`` have ``flag``, ascending intp."""
    return np.flatnonzero(masks & flag)


def _drag_rate(coefficient: float, mass: np.ndarray, dt: float) -> np.ndarray:
    """Drag's per-row rate: ``coefficient / mass``, or ``(1 - exp(-k dt)) / dt`` of it over a step (exact decay)."""
    rate = coefficient / mass
    if dt > 0:
        rate = np.expm1(-rate * dt)
        rate *= -1.0 / dt
    return rate


@component
@dataclass
class Vortex(Force):
    """Pop's vortex: drag toward a swirling wind, ``force = strength * (w - v)``.

    The wind at a body is its offset from ``center`` turned by
    ``spiral_angle`` and scaled by ``spin``: at a quarter turn (pi/2) a pure
    counter-clockwise swirl of ``spin`` rad/s, less than that spirals
    outward, more (Pop's default 0.6 pi) inward, and a negative angle turns
    clockwise. Integrated exactly over the step, like :class:`Drag`.
    """

    strength: float = 0.5
    spiral_angle: float = 0.6 * math.pi
    center: tuple[float, float] = (0.0, 0.0)
    spin: float = 1.0

    def __post_init__(self) -> None:
        self.strength = v.non_negative("Vortex.strength", self.strength)
        self.spiral_angle = v.finite_scalar("Vortex.spiral_angle", self.spiral_angle)
        self.center = v.vec2("Vortex.center", self.center)
        self.spin = v.finite_scalar("Vortex.spin", self.spin)
        self._cos, self._sin = math.cos(self.spiral_angle), math.sin(self.spiral_angle)

    def acceleration(self, columns: Columns, rows: np.ndarray | slice, dt: float) -> np.ndarray:
        """The numpy form: drag toward ``spin * R(spiral_angle) (pos - center)`` at each body."""
        pos, vel = columns.pos[rows], columns.vel[rows]
        rate = _drag_rate(self.strength, columns.mass[rows], dt)
        ox = pos[:, 0] - self.center[0]
        oy = pos[:, 1] - self.center[1]
        wx = self.spin * (self._cos * ox - self._sin * oy)
        wy = self.spin * (self._sin * ox + self._cos * oy)
        return np.stack([(wx - vel[:, 0]) * rate, (wy - vel[:, 1]) * rate], axis=1)

    def add_to(self, force_acc: np.ndarray, columns: Columns, masks: np.ndarray, flag: np.uint32, dt: float) -> None:
        """The rates in numpy (its ``expm1``), the swirl in one compiled pass: :meth:`acceleration`'s arithmetic."""
        if type(self).acceleration is not Vortex.acceleration:
            super().add_to(force_acc, columns, masks, flag, dt)
            return
        rows = _rows(masks, flag)
        if len(rows) == 0:
            return
        rate = _drag_rate(self.strength, columns.mass[rows], dt)
        _target_kernels.add_vortex(force_acc, rows, columns.pos, columns.vel, rate, self.center[0], self.center[1],
                                   self._cos, self._sin, self.spin)


@dataclass
class TargetedForce(Force):
    """Base of the forces that aim at a target: the player, the nearest of a tag, a named entity, a point, a chain.

    ``target`` picks the kind (:data:`popecs.physics.targets.TARGET_KINDS`);
    ``tag`` is the tag for ``"nearest"``, ``name`` the entity for
    ``"entity"``, ``point`` the point for ``"point"``; targets farther than
    ``max_distance`` are ignored. Subclasses implement :meth:`add_targeted`.
    """

    target: str = "player"
    tag: str = ""
    name: str = ""
    point: tuple[float, float] = (0.0, 0.0)
    max_distance: float = math.inf

    def __post_init__(self) -> None:
        self.target, self.tag, self.name, self.point, self.max_distance = check_target(
            type(self).__name__, self.target, self.tag, self.name, self.point, self.max_distance)
        self._named = NamedEntity(self.name)

    def attach(self, world: World) -> None:
        """A chain target reads each body's :data:`~popecs.physics.targets.TARGET_COLUMN`: make sure it exists."""
        if self.target == "chain":
            world.add_column(TARGET_COLUMN, TARGET_COLUMN_SPEC)

    def acceleration(self, columns: Columns, rows: np.ndarray | slice, dt: float) -> np.ndarray:
        """Not available from the columns alone: the target is found in the world (use :meth:`add_to_world`)."""
        raise TypeError(f"{type(self).__name__} finds its target in the world: the force system calls "
                        "add_to_world (or use acceleration_of(world, entity))")

    def add_to(self, force_acc: np.ndarray, columns: Columns, masks: np.ndarray, flag: np.uint32, dt: float) -> None:
        """Not available from the columns alone (see :meth:`acceleration`)."""
        raise TypeError(f"{type(self).__name__} finds its target in the world: the force system calls "
                        "add_to_world (or use acceleration_of(world, entity))")

    def targets(self, world: World, rows: np.ndarray) -> Targets:
        """Where the target of each body in ``rows`` is, found for all of them at once."""
        if self.target == "chain":
            world.add_column(TARGET_COLUMN, TARGET_COLUMN_SPEC)  # (a world whose forces were set without attach)
        return resolve_targets(world, rows, self.target, self.tag, self._named, self.point, self.max_distance)

    def add_to_world(self, world: World, force_acc: np.ndarray, masks: np.ndarray, flag: np.uint32,
                     dt: float) -> None:
        """Resolve the targets of the bodies with ``flag``, then add the force to them (one compiled pass)."""
        rows = _rows(masks, flag)
        if len(rows):
            self.add_targeted(world, force_acc, rows, self.targets(world, rows), dt)

    def add_targeted(self, world: World, force_acc: np.ndarray, rows: np.ndarray, targets: Targets,
                     dt: float) -> None:
        """Add the force to ``rows`` given their ``targets``; what a subclass implements."""
        raise NotImplementedError


@component
@dataclass
class Seek(TargetedForce):
    """Pop's seek: accelerate toward the target, ``intensity * unit(s * dir - v)`` (Reynolds' steering).

    ``s`` is the body's max speed (or ``speed``, when lower): the body
    steers its velocity toward full speed at the target, so it turns as well
    as it speeds up. With both infinite it accelerates straight at it.
    Mass does not matter (Pop scales the force with the mass). Near the
    wanted velocity the acceleration shrinks so that one step reaches it
    rather than overshooting (Pop's full-strength steering chatters there).
    """

    intensity: float = 5.0
    speed: float = math.inf

    def __post_init__(self) -> None:
        super().__post_init__()
        self.intensity = v.non_negative("Seek.intensity", self.intensity)
        self.speed = v.non_negative("Seek.speed", self.speed, allow_inf=True)

    def add_targeted(self, world: World, force_acc: np.ndarray, rows: np.ndarray, targets: Targets,
                     dt: float) -> None:
        """One compiled pass: :func:`popecs.physics._target_kernels.add_seek`."""
        cols = world.columns
        _target_kernels.add_seek(force_acc, rows, cols.pos, cols.vel, cols.max_speed, targets.pos, targets.index,
                                 self.intensity, self.speed, float(dt))


@component
@dataclass
class Evade(Force):
    """Pop's class evade: accelerate away from the nearest body with ``tag`` within ``radius``.

    An enemy moving away (the cosine between its motion and the line to the
    body below ``ignore_cos``) is ignored; one coming straight on (cosine
    above ``dodge_cos``) is dodged sideways, each body always to the same
    side (a personality bit from its entity id). While fleeing the body
    darts: its max speed is ``dart`` times its standard one (kept in the
    :data:`DART_COLUMN` column, and given back when it stops fleeing), and it
    steers at ``intensity * unit(max_speed * away - v)``. A body never evades
    itself. Pop's EvadeBullet is ``tag = "Bullet"``, ``dart = 2`` and
    ``intensity = 64`` (Pop applies its 8 twice).
    """

    tag: str = "Bullet"
    radius: float = math.inf
    intensity: float = 8.0
    dart: float = 2.0
    ignore_cos: float = -0.8
    dodge_cos: float = math.cos(math.pi / 40)

    def __post_init__(self) -> None:
        if not isinstance(self.tag, str) or not self.tag.isidentifier():
            raise v.ComponentValueError(f"Evade.tag must be a tag name (an identifier such as \"Bullet\"), "
                                        f"got {self.tag!r}")
        self.radius = v.non_negative("Evade.radius", self.radius, allow_inf=True)
        if self.radius == 0:
            raise v.ComponentValueError(f"Evade.radius must be > 0 (inf: no limit), got {self.radius!r}")
        self.intensity = v.non_negative("Evade.intensity", self.intensity)
        self.dart = v.positive("Evade.dart", self.dart)
        for key in ("ignore_cos", "dodge_cos"):
            value = v.finite_scalar(f"Evade.{key}", getattr(self, key))
            if not -1.0 <= value <= 1.0:
                raise v.ComponentValueError(f"Evade.{key} must be a cosine in [-1, 1], got {value!r}")
            setattr(self, key, value)

    def attach(self, world: World) -> None:
        """Add the :data:`DART_COLUMN` column, where darting bodies keep their standard max speed."""
        world.add_column(DART_COLUMN, _DART_SPEC)

    def acceleration(self, columns: Columns, rows: np.ndarray | slice, dt: float) -> np.ndarray:
        """Not available from the columns alone: the enemies are found in the world (use :meth:`add_to_world`)."""
        raise TypeError("Evade finds its enemies in the world: the force system calls add_to_world "
                        "(or use acceleration_of(world, entity))")

    def add_to(self, force_acc: np.ndarray, columns: Columns, masks: np.ndarray, flag: np.uint32, dt: float) -> None:
        """Not available from the columns alone (see :meth:`acceleration`)."""
        raise TypeError("Evade finds its enemies in the world: the force system calls add_to_world "
                        "(or use acceleration_of(world, entity))")

    def enemies(self, world: World, rows: np.ndarray) -> np.ndarray:
        """The row of each body's nearest enemy within ``radius`` (-1: none), found for all at once."""
        return resolve_targets(world, rows, "nearest", self.tag, max_distance=self.radius).index

    def add_to_world(self, world: World, force_acc: np.ndarray, masks: np.ndarray, flag: np.uint32,
                     dt: float) -> None:
        """Find every evader's nearest enemy, then flee (and dart) in one compiled pass."""
        rows = _rows(masks, flag)
        if len(rows) == 0:
            return
        world.add_column(DART_COLUMN, _DART_SPEC)  # (a world whose forces were set without attach)
        cols = world.columns
        _target_kernels.add_evade(force_acc, rows, cols.pos, cols.vel, cols.heading, cols.max_speed,
                                  cols.column(DART_COLUMN), cols.entity, self.enemies(world, rows), self.intensity,
                                  self.dart, self.ignore_cos, self.dodge_cos, float(dt))


@component
@dataclass
class Spring(TargetedForce):
    """A damped spring to the target at a rest length: ``F = stiffness * (d - rest_length) + damping * dv``.

    The pull is along the line to the target, ``dv`` is the target's
    velocity less the body's, and the acceleration is ``F / mass``: a body
    on a spring to a fixed point oscillates at ``sqrt(stiffness / mass)``
    rad/s. ``rod = true`` is Pop's spring rod: a body closer than the rest
    length is put back at it. ``target = "chain"`` links a worm's segments.
    """

    stiffness: float = 1.0
    rest_length: float = 1.0
    damping: float = 0.0
    rod: bool = False

    def __post_init__(self) -> None:
        super().__post_init__()
        self.stiffness = v.non_negative("Spring.stiffness", self.stiffness)
        self.rest_length = v.non_negative("Spring.rest_length", self.rest_length)
        self.damping = v.non_negative("Spring.damping", self.damping)
        if not isinstance(self.rod, bool):
            raise v.ComponentValueError(f"Spring.rod must be true or false, got {self.rod!r}")

    def add_targeted(self, world: World, force_acc: np.ndarray, rows: np.ndarray, targets: Targets,
                     dt: float) -> None:
        """One compiled pass: :func:`popecs.physics._target_kernels.add_spring`."""
        cols = world.columns
        _target_kernels.add_spring(force_acc, rows, cols.pos, cols.vel, cols.mass, targets.pos, targets.vel,
                                   targets.index, self.stiffness, self.rest_length, self.damping, self.rod)


@component
@dataclass
class ObjectGravity(TargetedForce):
    """Pop's object gravity: a ``1/d**2`` pull toward a target body, ``intensity * m_target / d**2``.

    (Newton's ``G m1 m2 / d**2`` as an acceleration: the body's own mass
    cancels.) The target is usually a body that moves (``target = "entity"``,
    ``name = "sun"``, or the nearest planet); a fixed point has mass 1.
    Distances below ``min_distance`` count as it.
    """

    intensity: float = 5.0
    min_distance: float = 0.5

    def __post_init__(self) -> None:
        super().__post_init__()
        self.intensity = v.finite_scalar("ObjectGravity.intensity", self.intensity)
        self.min_distance = v.positive("ObjectGravity.min_distance", self.min_distance)

    def add_targeted(self, world: World, force_acc: np.ndarray, rows: np.ndarray, targets: Targets,
                     dt: float) -> None:
        """One compiled pass: :func:`popecs.physics._target_kernels.add_object_gravity`."""
        _target_kernels.add_object_gravity(force_acc, rows, world.columns.pos, targets.pos, targets.mass,
                                           targets.index, self.intensity, self.min_distance)


# the configuration's force types ([forces.NAME] type = ...): popecs.physics imports this module, so any import
# of popecs.physics.forces sees them
FORCE_TYPES.update({"vortex": Vortex, "seek": Seek, "evade": Evade, "spring": Spring,
                    "object_gravity": ObjectGravity})
