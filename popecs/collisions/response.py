"""Pop's collision response for every physical contact of a step: an iterated solver that lets piles rest.

**Two bodies.** For a contact with unit normal ``n`` (from i to j) the
velocities along ``n`` are exchanged as in an impact with restitution
``e = b_i * b_j`` (the product of the two bounciness values: two bouncy
balls stay bouncy, a dead one kills the bounce). With inverse masses
``w_i``, ``w_j`` and the approach speed ``u = (v_i - v_j) . n > 0``::

    v_i -= (1 + e) u  w_i / (w_i + w_j)  n
    v_j += (1 + e) u  w_j / (w_i + w_j)  n

Equal masses with ``e = 1`` swap their normal velocities; momentum is
conserved for free pairs, and energy too at ``e = 1``. Fixed and absorber
bodies count as infinite mass (``w = 0``): they keep their velocity and the
other body reflects off them; two such bodies do nothing to each other.
Pairs already separating along ``n`` get no impulse, and sensors (non-solid
bodies) get nothing. Overlapping pairs are then pushed apart along ``n`` by
their depth (times ``separation``), shared by inverse mass.

**Many bodies** (:func:`solve`). A body in several contacts is solved by
*sequential impulses* (Gauss-Seidel): the contacts are visited in their
given order (the broadphase's, which depends only on the positions), each
one correcting the velocities the previous ones left, for up to
``velocity_iterations`` passes, alternating direction (past two contacts). Each contact keeps
its accumulated normal impulse, clamped at >= 0 (a contact can push, never
pull), and aims for the approach speed ``-e u0``, where ``u0`` is its
approach speed at the start of the step (so restitution comes from the
impact, not from what other contacts did in between). Then, apart from the
velocities (the *split impulse* of Box2D, pymunk and Bullet: pushing
overlaps apart adds no energy), up to ``position_iterations`` passes project
the overlaps apart by inverse mass, each contact measuring the overlap the
earlier pushes left. A ball squeezed between two others therefore gets
pushes that do not cancel, and a stack passes its weight down to the floor
within one step. An isolated pair meets its one constraint in the first
pass, so the two-body laws above hold as before (to rounding). Bodies
linked by contacts form islands, each iterated on its own until a pass
changes less than 1% of the step's largest approach speed (or overlap),
and resting contacts under acceleration get a last bottom-up *shock
propagation* sweep (see the kernels' module), so a pile's weight reaches the
floor in one sweep.

Contacts closer than ``contact_margin`` but not yet overlapping take part
too: the position passes keep the solve from pushing a body into a
neighbour it would not otherwise see, and, under acceleration, the
velocity passes let them close the gap but keep no approach (one that
would meet its neighbour this step faster than the rest speed bounces
now, a step early).

**The floor.** Static walls and the border's ``bounce`` and ``clamp`` edges
are constraints in the same passes, as bodies of infinite mass at rest
(planes along the wall face or edge, for the bodies of the step's contacts
within a radius of one). So the bottom ball of a stack, pushed down by the
balls above it, is held by the floor inside the iteration, not corrected
after it. An obstacle not yet touched only keeps the solve from driving a
body into it; a body's own approach is left alone (its bounce is the
wall's and the edge's business).

**Resting contacts.** A contact bounces only when its approach speed ``u0``
exceeds its *rest speed* ``rest_steps * dt * |a|``, where ``|a|`` is the
larger acceleration (own plus forces) of its two bodies: the speed the
bodies' own accelerations add in ``rest_steps`` steps (default 2). Slower
impacts are inelastic (``e = 0`` for that step), so a ball resting under
gravity does not bounce on its neighbour every step, while a body with no
acceleration (a gas, an isolated pair) bounces at any speed: the two-body
laws stay exact there.

Every pass is plain IEEE arithmetic in a fixed order (a numba kernel,
:mod:`popecs.collisions._response_kernels`) and no state is kept between
steps: the result depends only on the inputs.
:func:`resolve_jacobi` is the previous response (every change computed from
the start state and summed), kept as the baseline of ``benchmarks/bench_piles.py``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from popecs.collisions._response_kernels import solve_contacts, solve_then_edges
from popecs.collisions.narrowphase import Contacts
from popecs.physics.border import Border, apply_edges, edge_bounds

if TYPE_CHECKING:
    from popecs.collisions.walls import Walls
    from popecs.ecs.columns import Columns

#: default number of velocity passes (sequential impulses) per step
VELOCITY_ITERATIONS = 10
#: default number of position passes (overlap projection) per step
POSITION_ITERATIONS = 10
#: default rest speed, in steps of each body's own acceleration
REST_STEPS = 2.0
#: default distance (world units) under which touching-but-not-overlapping pairs reach the solver
CONTACT_MARGIN = 0.05

_NO_ACC = np.empty((0, 2))
_NO_ROWS = np.empty(0, dtype=np.intp)
_NO_NORMALS = np.empty((0, 2))
_NO_VALUES = np.empty(0)
_NO_EDGES = np.empty(0, dtype=np.int8)
#: per edge code (bounce, wrap, clamp, die): the restitution factor of that edge as a plane, NaN: no plane
EDGE_BOUNCE = np.array([1.0, np.nan, 0.0, np.nan])
_NO_BOUNDS = (0.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Planes:
    """Static half-plane constraints for the solver: body ``row`` may not pass the face along ``normal``.

    ``normal`` (P, 2) points from the body into the obstacle; ``depth`` is how
    far the body overlaps it now (negative: the gap); ``bounciness`` the
    obstacle's (times the body's for the restitution). Walls make these
    (:meth:`popecs.collisions.walls.Walls.planes`).
    """

    row: np.ndarray
    normal: np.ndarray
    depth: np.ndarray
    bounciness: np.ndarray

    @classmethod
    def empty(cls) -> Planes:
        """No planes."""
        return cls(_NO_ROWS, _NO_NORMALS, _NO_VALUES, _NO_VALUES)

    def __len__(self) -> int:
        return len(self.row)


@dataclass(frozen=True)
class Edges:
    """The border as solver constraints: its bounds and each row's edge codes (``bounce`` and ``clamp`` hold)."""

    border: Border
    edge_x: np.ndarray
    edge_y: np.ndarray


def check_iterations(where: str, velocity_iterations: int, position_iterations: int, rest_steps: float) -> None:
    """Raise ValueError naming ``where`` unless the solver options are usable."""
    for name, value in (("velocity_iterations", velocity_iterations), ("position_iterations", position_iterations)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 1 <= value <= 1000:
            raise ValueError(f"{where} {name} must be a whole number from 1 to 1000, got {value!r}")
    if not (isinstance(rest_steps, (int, float, np.number)) and np.isfinite(rest_steps) and rest_steps >= 0):
        raise ValueError(f"{where} rest_steps must be a finite number >= 0 (steps of a body's own "
                         f"acceleration under which contacts do not bounce), got {rest_steps!r}")


def inverse_mass(mass: np.ndarray, immovable: np.ndarray) -> np.ndarray:
    """1/mass per row, 0 for rows that collisions cannot move (fixed or absorber)."""
    inv = 1.0 / mass
    if immovable.any():
        inv[immovable] = 0.0
    return inv


def solve(pos: np.ndarray, vel: np.ndarray, mass: np.ndarray, bounciness: np.ndarray, immovable: np.ndarray,
          contacts: Contacts, *, solid: np.ndarray | None = None, radius: np.ndarray | None = None,
          acc: np.ndarray | None = None, force_acc: np.ndarray | None = None, planes: Planes | None = None,
          edges: Edges | None = None, margin: float = 0.0, dt: float = 0.0, separation: float = 1.0,
          velocity_iterations: int = VELOCITY_ITERATIONS, position_iterations: int = POSITION_ITERATIONS,
          rest_steps: float = REST_STEPS) -> tuple[int, np.ndarray]:
    """Solve a step's contacts (and walls and edges) in place on ``vel`` and ``pos``.

    Returns ``(physical, held)``: the number of body contacts that got the
    response (overlapping, both solid), and for each of ``planes`` the
    deepest overlap it held back (0: it only stopped an approach; -1: it did
    nothing). ``immovable`` marks rows (fixed or absorber) that keep their
    velocity and position; ``solid`` (default: all) marks non-sensors;
    ``radius`` is needed with ``edges``; ``acc`` + ``force_acc`` (default:
    none) give the accelerations for the rest speed, ``dt`` the step.
    Contacts closer than ``margin`` but not overlapping take part too, only
    to keep the solve from pushing one body into the other unseen (a
    neighbour's push); they get no impulse of their own.
    """
    if not 0.0 <= separation <= 1.0:
        raise ValueError(f"separation must be in [0, 1], got {separation!r}")
    check_iterations("solve", velocity_iterations, position_iterations, rest_steps)
    if edges is not None and radius is None:
        raise ValueError("solve needs the radius column to hold bodies at the border's edges")
    return _solve(pos, vel, mass, bounciness, immovable, immovable,
                  solid if solid is not None else np.ones(len(pos), dtype=np.bool_), contacts, radius, acc, force_acc,
                  planes, edges, margin, dt, separation, velocity_iterations, position_iterations, rest_steps)


def _solve(pos: np.ndarray, vel: np.ndarray, mass: np.ndarray, bounciness: np.ndarray, fixed: np.ndarray,
           absorber: np.ndarray, solid: np.ndarray, contacts: Contacts, radius: np.ndarray | None,
           acc: np.ndarray | None, force_acc: np.ndarray | None, planes: Planes | None, edges: Edges | None,
           margin: float, dt: float, separation: float, velocity_iterations: int, position_iterations: int,
           rest_steps: float) -> tuple[int, np.ndarray]:
    """:func:`solve` without the checks: the arrays straight to the kernel."""
    planes = planes if planes is not None else Planes.empty()
    held = np.empty(len(planes))
    if edges is None:
        bounds, edge_x, edge_y = _NO_BOUNDS, _NO_EDGES, _NO_EDGES
    else:
        b = edges.border
        bounds = (float(b.xmin), float(b.xmax), float(b.ymin), float(b.ymax))
        edge_x, edge_y = edges.edge_x, edges.edge_y
    normal = contacts.normal if contacts.normal.flags.c_contiguous else np.ascontiguousarray(contacts.normal)
    physical = solve_contacts(
        pos, vel, mass, bounciness, fixed, absorber, solid, acc if acc is not None else _NO_ACC,
        force_acc if force_acc is not None else _NO_ACC, contacts.i, contacts.j, normal, contacts.depth,
        planes.row, np.ascontiguousarray(planes.normal), planes.depth, planes.bounciness,
        bounds, edge_x, edge_y, EDGE_BOUNCE, radius if radius is not None else _NO_VALUES, float(margin),
        float(dt), float(rest_steps), float(separation), int(velocity_iterations), int(position_iterations), held)
    return int(physical), held


SOLVERS = ("iterated", "jacobi")


def respond(columns: Columns, border: Border, walls: Walls, contacts: Contacts, solid: np.ndarray, dt: float, *,
            solver: str = "iterated", separation: float = 1.0, margin: float = CONTACT_MARGIN,
            velocity_iterations: int = VELOCITY_ITERATIONS,
            position_iterations: int = POSITION_ITERATIONS, rest_steps: float = REST_STEPS
            ) -> tuple[int, int, np.ndarray]:
    """The collision system's whole physical response to one step's ``contacts``, on the world's columns.

    Returns ``(physical, wall_hits, dead)``: the body contacts that got the
    response, the (body, wall) hits recorded in ``walls.last_hits``, and
    the rows that ended on a ``die`` edge. ``solver="iterated"``: the walls'
    swept test first (nothing tunnels), then :func:`solve` with the walls
    and the border's edges as constraints, then the edge strategies (the last
    word). ``"jacobi"``: the previous response (:func:`resolve_jacobi`, then
    the walls, then the edges), kept for comparison.
    """
    cols = columns
    pos, vel, radius, bounciness = cols.pos, cols.vel, cols.radius, cols.bounciness
    fixed, absorber = cols.fixed, cols.absorber
    if solver != "jacobi" and not len(walls):  # the common case in one compiled call: the solve, then the edges
        normal = contacts.normal if contacts.normal.flags.c_contiguous else np.ascontiguousarray(contacts.normal)
        physical, dead = solve_then_edges(
            pos, vel, cols.mass, bounciness, fixed, absorber, solid, cols.acc, cols.force_acc, contacts.i, contacts.j,
            normal, contacts.depth, (float(border.xmin), float(border.xmax), float(border.ymin), float(border.ymax)),
            cols.edge_x, cols.edge_y, EDGE_BOUNCE, radius, float(margin), float(dt), float(rest_steps),
            float(separation), int(velocity_iterations), int(position_iterations), edge_bounds(border))
        return int(physical), 0, dead
    wall_hits = 0
    if solver == "jacobi":
        physical_rows = (contacts.depth > 0) & solid[contacts.i] & solid[contacts.j]
        physical = int(np.count_nonzero(physical_rows))
        if physical:
            resolve_jacobi(pos, vel, cols.mass, bounciness, fixed | absorber, contacts.select(physical_rows),
                           separation=separation)
        if len(walls):
            wall_hits = walls.apply(pos, cols.prev_pos, vel, radius, bounciness, solid & ~fixed, cols.layer,
                                    cols.mask, (0.5 * border.width, 0.5 * border.height))
    else:
        planes, plane_walls = None, _NO_ROWS
        if len(walls):  # the swept test first (nothing tunnels), then the walls as constraints of the solve
            wall_hits = walls.apply(pos, cols.prev_pos, vel, radius, bounciness, solid & ~fixed, cols.layer,
                                    cols.mask, (0.5 * border.width, 0.5 * border.height))
            if len(contacts):
                near = contacts.depth > -margin
                rows = np.unique(np.concatenate((contacts.i[near], contacts.j[near])))
                planes, plane_walls = walls.planes(rows, pos, radius, solid & ~(fixed | absorber), cols.layer,
                                                   cols.mask)
        physical, held = _solve(pos, vel, cols.mass, bounciness, fixed, absorber, solid, contacts, radius, cols.acc,
                                cols.force_acc, planes, Edges(border, cols.edge_x, cols.edge_y), margin, dt,
                                separation, velocity_iterations, position_iterations, rest_steps)
        if planes is not None and len(planes) and (held >= 0).any():
            at = np.flatnonzero(held >= 0)
            walls.record(planes.row[at], plane_walls[at], planes.normal[at], held[at])
            wall_hits = len(walls.last_hits)
    dead = _NO_ROWS
    if physical or wall_hits:
        # pushing apart may have nudged a body past the border: the edge strategies have the last word
        # (a whole-column check, ~40 us at 10k; only bodies past an edge are touched)
        # fixed bodies never move (the integrator skips them too): an edge must not push one that overlaps it
        fixed_rows = np.flatnonzero(fixed)
        kept = (pos[fixed_rows], vel[fixed_rows]) if len(fixed_rows) else None
        dead = apply_edges(border, pos, vel, radius, bounciness, cols.edge_x, cols.edge_y)
        if kept is not None:
            pos[fixed_rows], vel[fixed_rows] = kept
            dead = dead[~fixed[dead]]
    return physical, wall_hits, dead


def resolve(pos: np.ndarray, vel: np.ndarray, mass: np.ndarray, bounciness: np.ndarray,
            immovable: np.ndarray, contacts: Contacts, *, separation: float = 1.0,
            velocity_iterations: int = VELOCITY_ITERATIONS, position_iterations: int = POSITION_ITERATIONS) -> None:
    """Apply the velocity exchange and the push-apart of ``contacts`` to ``vel`` and ``pos`` in place.

    The iterated solver (:func:`solve`) without walls, edges or
    accelerations: every overlapping contact counts, every impact bounces.
    ``immovable`` marks rows (fixed or absorber) that keep their velocity and
    position. ``separation`` is the fraction of each overlap removed this
    step (1: all of it).
    """
    solve(pos, vel, mass, bounciness, immovable, contacts, separation=separation,
          velocity_iterations=velocity_iterations, position_iterations=position_iterations)


def scatter_add(target: np.ndarray, rows: np.ndarray, delta: np.ndarray) -> None:
    """``target[rows[k]] += delta[k]`` for (N, 2) ``target``, summing repeated rows (unbuffered ``np.add.at``).

    On a C-contiguous target this is one ``np.add.at`` on the flat view,
    which touches only the rows named and makes no N-sized temporaries.
    """
    if len(rows) == 0:
        return
    if target.flags.c_contiguous:
        flat_rows = np.empty(2 * len(rows), dtype=np.intp)
        flat_rows[0::2] = rows
        flat_rows[0::2] *= 2
        flat_rows[1::2] = flat_rows[0::2]
        flat_rows[1::2] += 1
        np.add.at(target.reshape(-1), flat_rows, np.ascontiguousarray(delta).reshape(-1))
    else:
        np.add.at(target, rows, delta)


def resolve_jacobi(pos: np.ndarray, vel: np.ndarray, mass: np.ndarray, bounciness: np.ndarray,
            immovable: np.ndarray, contacts: Contacts, *, separation: float = 1.0) -> None:
    """The previous response, kept as a baseline: every contact's change from the start state, summed.

    A body in several contacts gets the sum of the changes each contact asks
    for, all computed from the velocities and positions at the start
    (Jacobi-style accumulation with ``np.add.at``), so pushes on a ball
    between two others cancel and stacks sink into each other. Same laws
    and arguments as :func:`resolve` otherwise.

    ``immovable`` marks rows (fixed or absorber) that keep their velocity and
    position. ``separation`` is the fraction of each overlap removed this
    step (1: all of it).
    """
    if len(contacts) == 0:
        return
    if not 0.0 <= separation <= 1.0:
        raise ValueError(f"separation must be in [0, 1], got {separation!r}")
    i, j, normal, depth = contacts.i, contacts.j, contacts.normal, contacts.depth
    inv = inverse_mass(mass, immovable)
    wi, wj = inv[i], inv[j]
    wsum = wi + wj
    movable = wsum > 0
    if not movable.all():
        keep = np.flatnonzero(movable)
        i, j, depth, wi, wj, wsum = i[keep], j[keep], depth[keep], wi[keep], wj[keep], wsum[keep]
        normal = np.take(normal, keep, axis=0)
        if len(i) == 0:
            return
    share_i = wi / wsum
    share_j = wj / wsum

    # velocity exchange along the normal, for approaching pairs only
    rel = np.take(vel, i, axis=0)  # np.take: much faster than vel[i] for (N, 2) rows
    rel -= np.take(vel, j, axis=0)
    u = np.einsum("ij,ij->i", rel, normal)
    impulse = np.where(u > 0, (1.0 + bounciness[i] * bounciness[j]) * u, 0.0)
    # push-apart along the normal, for overlapping pairs only
    push = np.maximum(depth, 0.0) * separation

    rows = np.concatenate((i, j))
    dvel = np.concatenate((-impulse * share_i, impulse * share_j))[:, None] * np.concatenate((normal, normal))
    dpos = np.concatenate((-push * share_i, push * share_j))[:, None] * np.concatenate((normal, normal))
    scatter_add(vel, rows, dvel)
    scatter_add(pos, rows, dpos)
