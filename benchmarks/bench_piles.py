"""Piles that rest: how well the collision response holds stacks, piles and an elastic gas, and what it costs.

Quality rows (variant ``iterated``: today's solver, ``jacobi``: the old
one-pass response, :func:`popecs.collisions.response.resolve_jacobi`, run in
the same collision system), each a real World stepped 10 s at dt 1/120
under the physics systems:

- ``stack``: 10 balls (radius 0.5, bounciness 0.5) stacked on the border's
  bounce floor under gravity 9.8; ``stack-wall``: the same on a static wall;
  ``pile``: 60 balls (radii 0.4-0.6) dropped into a 6-wide box;
  ``pile-wall``: the same on a wall floor. ``overlap`` is the worst overlap
  of the last second as a fraction of the two radii (the target: <= 0.05).
- ``gas``: 300 elastic balls (bounciness 1, no gravity) in a bounce box, 20%
  cover: ``drift`` is the largest |KE / KE0 - 1| seen (the target: <= 0.01).
- ``pairs``: 2,000 random isolated two-body impacts (unequal masses,
  bounciness 1, some fixed bodies): ``momentum_error`` and ``energy_error``
  are the worst relative errors (the target: <= 1e-12).

The quality rows' time is wall ms per step of the whole scene (physics,
collisions and the measuring; per impact for ``pairs``), ratio against the
same scene under ``jacobi``: a loaded machine makes these rough.

Timing rows (``respond`` / ``jacobi`` baseline): the response alone
(:func:`popecs.collisions.response.resolve` against
:func:`~popecs.collisions.response.resolve_jacobi`) on the overlapping
contacts of N discs of radius 0.5 placed at random over 10% of a 12-high
world (~0.19 N contacts: ~19k at 100k), from the same state each call.
"""
from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable
from typing import Any

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, timed_row
from popecs.collisions import CollisionSystem, collision_plugin
from popecs.collisions.response import resolve, resolve_jacobi
from popecs.ecs import BodySpec, World
from popecs.physics import Border, Gravity, physics_systems

NAME = "piles"
DESCRIPTION = "stacks, piles and an elastic gas held by the iterated response; the response's cost"
DT = 1 / 120
SECONDS = 10.0
G = 9.8


class PileSim:
    """A World with the physics systems and its collision system, stepped in priority order."""

    def __init__(self, world: World, collisions: CollisionSystem) -> None:
        self.world = world
        self.collisions = collisions
        self.systems = sorted([*physics_systems(world), collisions], key=lambda s: -s.priority)

    def step(self, n: int = 1, dt: float = DT) -> None:
        """Run ``n`` steps of every system."""
        for _ in range(n):
            for system in self.systems:
                system.process(dt)
            self.world.time += dt
            self.world.step_count += 1

    def worst_overlap(self) -> float:
        """The largest overlap between two solid bodies now, as a fraction of their radius sum."""
        cols = self.world.columns
        pos, radius = cols.pos, cols.radius
        d = pos[None, :, :] - pos[:, None, :]
        dist = np.hypot(d[..., 0], d[..., 1])
        reach = radius[None, :] + radius[:, None]
        frac = (reach - dist) / reach
        np.fill_diagonal(frac, -np.inf)
        return float(max(frac.max(initial=-np.inf), 0.0))

    def kinetic_energy(self) -> float:
        """Sum of m v^2 / 2 over every body."""
        cols = self.world.columns
        return float(0.5 * (cols.mass * (cols.vel**2).sum(axis=1)).sum())


def _sim(border: Border, legacy: bool, **options: Any) -> PileSim:
    world = World(border=border, seed=1)
    system = collision_plugin(world, solver="jacobi" if legacy else "iterated", **options)
    return PileSim(world, system)


def stack_scene(count: int = 10, *, wall: bool = False, legacy: bool = False, bounciness: float = 0.5,
                **options: Any) -> PileSim:
    """``count`` balls of radius 0.5 stacked touching on the floor (the border's, or a wall's) under gravity."""
    border = Border.sized(8.0, 2.0 * count + 6.0, (-4.0, 0.0))
    sim = _sim(border, legacy, **options)
    sim.world.add_force("gravity", Gravity(G))
    floor = 0.0
    if wall:
        floor = 1.0
        sim.collisions.add_wall(-4.0, 0.5, 4.0, floor, bounciness=1.0, name="floor")
    for k in range(count):
        sim.world.spawn(body=BodySpec(position=(0.0, floor + 0.5 + k * 1.0), radius=0.5, bounciness=bounciness,
                                      forces=("gravity",), max_speed=100.0))
    return sim


def pile_scene(count: int = 60, *, wall: bool = False, legacy: bool = False, seed: int = 5,
               bounciness: float = 0.5, **options: Any) -> PileSim:
    """``count`` balls (radii 0.4-0.6) dropped from a loose grid into a box 6 wide, under gravity."""
    rng = np.random.default_rng(seed)
    border = Border.sized(6.0, 30.0, (-3.0, 0.0))
    sim = _sim(border, legacy, **options)
    sim.world.add_force("gravity", Gravity(G))
    floor = 0.0
    if wall:
        floor = 1.0
        sim.collisions.add_wall(-3.0, 0.5, 3.0, floor, bounciness=1.0, name="floor")
    per_row = 4
    for k in range(count):
        x = -2.25 + 1.5 * (k % per_row) + rng.uniform(-0.2, 0.2)
        y = floor + 1.0 + 1.3 * (k // per_row)
        sim.world.spawn(body=BodySpec(position=(x, y), velocity=tuple(rng.normal(0, 0.5, 2)),
                                      radius=float(rng.uniform(0.4, 0.6)), bounciness=bounciness,
                                      forces=("gravity",), max_speed=100.0))
    return sim


def gas_scene(count: int = 300, *, legacy: bool = False, seed: int = 2, cover: float = 0.2,
              **options: Any) -> PileSim:
    """``count`` elastic balls (bounciness 1, radii 0.3-0.5, no forces) in a square bounce box covering ``cover``."""
    rng = np.random.default_rng(seed)
    radius = rng.uniform(0.3, 0.5, count)
    side = math.sqrt(math.pi * float((radius**2).sum()) / cover)
    sim = _sim(Border.sized(side, side, (0.0, 0.0)), legacy, **options)
    # a jittered grid, so nothing starts overlapping
    per_row = math.ceil(math.sqrt(count))
    cell = side / per_row
    k = np.arange(count)
    pos = np.column_stack([(k % per_row + 0.5) * cell, (k // per_row + 0.5) * cell])
    pos += rng.uniform(-1, 1, (count, 2)) * np.maximum(0.5 * cell - radius, 0.0)[:, None]
    vel = rng.normal(0.0, 3.0, (count, 2))
    for p, u, r in zip(pos.tolist(), vel.tolist(), radius.tolist(), strict=True):
        sim.world.spawn(body=BodySpec(position=tuple(p), velocity=tuple(u), radius=r, bounciness=1.0,
                                      max_speed=1000.0))
    return sim


def run_for_overlap(sim: PileSim, seconds: float = SECONDS) -> float:
    """Step ``seconds``; the worst overlap fraction seen in the last second."""
    steps = round(seconds / DT)
    tail = round(1.0 / DT)
    sim.step(steps - tail)
    worst = 0.0
    for _ in range(tail):
        sim.step()
        worst = max(worst, sim.worst_overlap())
    return worst


def run_for_drift(sim: PileSim, seconds: float = SECONDS) -> float:
    """Step ``seconds``; the largest |KE / KE0 - 1| seen."""
    ke0 = sim.kinetic_energy()
    worst = 0.0
    for _ in range(round(seconds / DT)):
        sim.step()
        worst = max(worst, abs(sim.kinetic_energy() / ke0 - 1.0))
    return worst


def isolated_pairs(count: int = 2000, seed: int = 9,
                   respond: Callable[..., None] = resolve) -> tuple[float, float]:
    """Worst relative momentum and energy errors of ``count`` random two-body impacts at bounciness 1.

    Free pairs only for momentum; energy over every pair (a fixed partner,
    at rest, reflects the other body, which keeps its energy).
    """
    from popecs.collisions import circle_contacts

    rng = np.random.default_rng(seed)
    worst_p = worst_e = 0.0
    for _ in range(count):
        normal_angle = rng.uniform(0, 2 * math.pi)
        n = np.array([math.cos(normal_angle), math.sin(normal_angle)])
        radius = rng.uniform(0.2, 1.0, 2)
        gap = (radius.sum()) * rng.uniform(0.6, 0.999)
        pos = np.array([[0.0, 0.0], gap * n])
        vel = rng.normal(0, 5, (2, 2))
        mass = rng.uniform(0.1, 10.0, 2)
        fixed = np.array([False, rng.uniform() < 0.2])
        if fixed[1]:
            vel[1] = 0.0  # a fixed body at rest: the other keeps its energy
        c = circle_contacts(pos, radius, np.array([0]), np.array([1]))
        p0 = (mass[:, None] * vel).sum(axis=0)
        e0 = float(0.5 * (mass[~fixed] * (vel[~fixed]**2).sum(axis=1)).sum())
        respond(pos, vel, mass, np.ones(2), fixed, c)
        e1 = float(0.5 * (mass[~fixed] * (vel[~fixed]**2).sum(axis=1)).sum())
        if not fixed.any():
            p1 = (mass[:, None] * vel).sum(axis=0)
            worst_p = max(worst_p, float(np.abs(p1 - p0).max() / (np.abs(mass[:, None] * vel).sum() + 1e-300)))
        worst_e = max(worst_e, abs(e1 / e0 - 1.0))
    return worst_p, worst_e


def contact_world(n: int, seed: int = 0) -> tuple[World, CollisionSystem, dict[str, np.ndarray]]:
    """``n`` discs of radius 0.5 placed at random over 10% of a 12-high world (the peers' disc and cover).

    Random placement (not the peers' grid) gives ~0.19 overlapping contacts
    per body (~19k at 100k), a mix of pairs and small clusters.
    """
    rng = np.random.default_rng(seed)
    height = 12.0
    length = math.pi * 0.25 * n / (0.1 * height)
    world = World(seed=seed, border=Border.sized(length, height), capacity=n)
    system = collision_plugin(world)
    world.spawn_many(n, body=BodySpec(radius=0.5, bounciness=0.9, max_speed=100.0),
                     positions=np.column_stack([rng.uniform(0, length, n), rng.uniform(0, height, n)]),
                     velocities=rng.normal(0, 3, (n, 2)))
    cols = world.columns
    return world, system, {"pos": cols.pos.copy(), "vel": cols.vel.copy()}


def run(ctx: BenchContext) -> list[Row]:
    """Quality rows (stack, pile, gas, pairs; iterated vs jacobi) and timing rows (respond vs jacobi)."""
    from popecs.collisions import circle_contacts

    rows: list[Row] = []
    seconds = 1.0 if ctx.tiny else SECONDS
    scenes: list[tuple[str, Callable[[bool], PileSim], str]] = [
        ("stack", lambda legacy: stack_scene(legacy=legacy), "overlap"),
        ("stack-wall", lambda legacy: stack_scene(wall=True, legacy=legacy), "overlap"),
        ("pile", lambda legacy: pile_scene(legacy=legacy), "overlap"),
        ("pile-wall", lambda legacy: pile_scene(wall=True, legacy=legacy), "overlap"),
        ("gas", lambda legacy: gas_scene(legacy=legacy), "drift"),
    ]
    steps = round(seconds / DT)
    for label, make, key in scenes:
        for legacy in (False, True):
            variant = f"{label}/{'jacobi' if legacy else 'iterated'}"
            ctx.progress(f"{NAME} [{variant}]")
            sim = make(legacy)
            t0 = time.perf_counter()
            value = run_for_overlap(sim, seconds) if key == "overlap" else run_for_drift(sim, seconds)
            per_step = (time.perf_counter() - t0) * 1000.0 / steps  # whole steps, the measuring included
            count = len(sim.world.columns)
            sim.world.close()
            rows.append(Row(NAME, variant, count, per_step, per_step, per_step, steps,
                            baseline=f"{label}/jacobi" if not legacy else None,
                            extra={key: round(value, 6), "simulated_s": seconds}))
    count = 200 if ctx.tiny else 2000
    for legacy in (False, True):
        variant = f"pairs/{'jacobi' if legacy else 'iterated'}"
        ctx.progress(f"{NAME} [{variant}]")
        t0 = time.perf_counter()
        p_err, e_err = isolated_pairs(count, respond=resolve_jacobi if legacy else resolve)
        per_pair = (time.perf_counter() - t0) * 1000.0 / count
        rows.append(Row(NAME, variant, 2, per_pair, per_pair, per_pair, count,
                        extra={"momentum_error": float(f"{p_err:.3g}"), "energy_error": float(f"{e_err:.3g}")}))

    for n in ctx.sizes([1_000, 10_000, 100_000], tiny=[1_000]):
        world, system, start = contact_world(n)
        cols = world.columns
        i, j = system.broadphase.pairs(cols.pos, cols.radius, cols.layer, cols.mask)
        contacts = circle_contacts(cols.pos, cols.radius, i, j)
        contacts = contacts.select(contacts.depth > 0)
        immovable = cols.fixed | cols.absorber

        def restore() -> None:
            cols.pos[:] = start["pos"]
            cols.vel[:] = start["vel"]

        new = timed_row(NAME, "respond", n, lambda: resolve(cols.pos, cols.vel, cols.mass, cols.bounciness,
                                                            immovable, contacts),
                        ctx, setup=restore, baseline="jacobi", contacts=len(contacts))
        old = timed_row(NAME, "jacobi", n, lambda: resolve_jacobi(cols.pos, cols.vel, cols.mass, cols.bounciness,
                                                                  immovable, contacts),
                        ctx, setup=restore, contacts=len(contacts))
        rows += [new, old]
        world.close()
    return compare(rows)


if __name__ == "__main__":
    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print("..", m, file=sys.stderr))))
