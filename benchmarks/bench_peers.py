"""popecs physics + collisions against pymunk's ``Space.step`` on the same scene, side by side in one run.

The scene (issue 12's): ``N`` discs of radius 0.5 covering 10% of a square
box, restitution 0.81 between two discs (popecs multiplies the two
bounciness values, pymunk the two elasticities: 0.9 each), 0.9 against a
wall (popecs: the disc's bounciness at a ``bounce`` border edge; pymunk: 0.9
x a wall elasticity of 1), gravity 25 down, no friction, no speed limit,
``dt = 1/120``. The discs start with random velocities on a jittered
grid (one disc per 2.8-unit cell, so none overlap), the same state for both.

- ``popecs``: a World with that Border, Gravity, the physics systems and
  the collision system (broadphase, narrowphase, response), stepped in
  priority order; its baseline is ``pymunk``, so the ratio column is how
  many times faster popecs is.
- ``pymunk``: a ``pymunk.Space`` with one dynamic body and Circle per disc
  and four static Segment walls, its defaults otherwise (bounding-box tree,
  10 iterations, collision slop 0.1), advanced by ``Space.step(dt)``.

Time is CPU time (``time.process_time``) per step, medians after warm-up.
popecs's physics and collision loops are numba kernels compiled on their
first call (or loaded from the on-disk cache). Before any timing, a small
scene with overlapping discs is stepped once so that every kernel of the
step is compiled or loaded; its CPU time is the first popecs row's
``jit_ms`` (a few seconds when the cache is cold, ~0.1-0.5 s to load it),
and it never falls in a median. Each popecs row also says what its own
first warm-up step cost (``first_step_ms``). After the timed steps a few
more popecs steps are timed part by part, to show where the step goes:
``physics_ms`` (forces, integrate, ageing, lifecycle), ``detect_ms``
(broadphase + narrowphase) and ``response_ms`` (the rest of the collision
step: response, walls, edges, bookkeeping).
Both simulations run forward (no state restored between steps), in
alternating blocks of steps, so machine load falls on both alike; both take
the same number of steps, so they end at the same simulated time and each
row carries its kinetic energy (``ke``) and whether every disc is still in
the box (``inside``), to show the scenes stayed alike. pymunk is a peer
that must be installed (``pip install -e '.[benchmarks]'``, or the ``test``
extra): without it this benchmark fails, saying so, rather than report a
table without its baseline.
"""
from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType
from typing import Any

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, row_from_samples
from popecs.collisions import collision_plugin
from popecs.ecs import World
from popecs.physics import Border, Gravity, physics_systems

NAME = "peers"
DESCRIPTION = "physics + collisions vs pymunk Space.step: discs r 0.5, 10% cover, restitution 0.81, dt 1/120"
RADIUS = 0.5
COVER = 0.10
BOUNCINESS = 0.9          # per disc: 0.9 * 0.9 = 0.81 between two discs, 0.9 against a wall
WALL_ELASTICITY = 1.0     # pymunk's wall shapes: 0.9 (disc) * 1.0 = 0.9, as popecs's bounce edge
GRAVITY = 25.0
DENSITY = 1.0             # popecs's rule, mass = density * radius**3, used by both
DT = 1 / 120
SPEED = 3.0               # the initial velocities' standard deviation per axis
#: quick mode leaves pymunk out at an N whose estimated run (set-up + steps) is longer than this
QUICK_PYMUNK_BUDGET_S = 30.0


@dataclass(frozen=True)
class Scene:
    """The shared start: positions, velocities and the box ``width`` x ``height`` (lower-left corner at 0, 0)."""

    pos: np.ndarray
    vel: np.ndarray
    width: float
    height: float

    @property
    def n(self) -> int:
        """How many discs."""
        return len(self.pos)

    @property
    def cover(self) -> float:
        """The fraction of the box the discs cover."""
        return self.n * math.pi * RADIUS**2 / (self.width * self.height)

    @property
    def mass(self) -> float:
        """Every disc's mass (popecs's ``density * radius**3``)."""
        return DENSITY * RADIUS**3


def scene(n: int, seed: int = 0) -> Scene:
    """``n`` discs on a jittered grid of square cells sized for COVER, in a box just holding the grid."""
    rng = np.random.default_rng(seed)
    cell = math.sqrt(math.pi * RADIUS**2 / COVER)  # one disc per cell covers COVER of it
    cols = math.ceil(math.sqrt(n))
    rows = math.ceil(n / cols)
    k = rng.permutation(cols * rows)[:n]
    slack = cell / 2 - RADIUS  # the jitter that keeps every disc inside its own cell
    centre = np.column_stack([(k % cols + 0.5) * cell, (k // cols + 0.5) * cell])
    pos = centre + rng.uniform(-slack, slack, (n, 2)) * 0.95
    vel = rng.normal(0.0, SPEED, (n, 2))
    return Scene(pos, vel, cols * cell, rows * cell)


class PopecsScene:
    """The scene as a popecs World: Border, Gravity, physics systems and the collision system."""

    def __init__(self, s: Scene, seed: int = 0) -> None:
        world = World(seed=seed, border=Border.sized(s.width, s.height), capacity=s.n)
        world.add_force("gravity", Gravity(GRAVITY, (0.0, -1.0)))
        systems = [*physics_systems(world), collision_plugin(world)]
        world.spawn_many(s.n, body={"radius": RADIUS, "density": DENSITY, "bounciness": BOUNCINESS,
                                    "max_speed": math.inf, "forces": ("gravity",)},
                         positions=s.pos, velocities=s.vel)
        self.world = world
        self.systems = sorted(systems, key=lambda system: -system.priority)  # esper's order: highest first
        self.border = world.border

    def step(self) -> None:
        """One fixed step: forces, integrate (with the border's bounce), ageing, lifecycle, collisions."""
        for system in self.systems:
            system.process(DT)

    def positions(self) -> np.ndarray:
        """Every disc's centre, (N, 2)."""
        return self.world.columns.pos.copy()

    def kinetic_energy(self) -> float:
        """Total kinetic energy of the discs."""
        cols = self.world.columns
        return float(0.5 * (cols.mass * (cols.vel**2).sum(axis=1)).sum())

    def close(self) -> None:
        """Release the world."""
        self.world.close()


def warm_kernels() -> float:
    """Step a small scene with overlapping discs once, so every kernel of the step is compiled or loaded; CPU ms."""
    t0 = time.process_time()
    rng = np.random.default_rng(1)
    s = Scene(rng.uniform(0.0, 4.0, (40, 2)), rng.normal(0.0, 50.0, (40, 2)), 4.0, 4.0)
    sim = PopecsScene(s)
    sim.step()
    sim.step()
    sim.close()
    return (time.process_time() - t0) * 1000.0


def import_pymunk() -> ModuleType:
    """pymunk, or an error that says how to install it."""
    try:
        import pymunk
    except ModuleNotFoundError as exc:
        raise ModuleNotFoundError("pymunk is not installed: the peers benchmark needs it as its baseline; "
                                  "pip install -e '.[benchmarks]' (or the test extra)") from exc
    return pymunk


class PymunkScene:
    """The scene as a pymunk Space: a dynamic body + Circle per disc, four static Segment walls."""

    def __init__(self, s: Scene) -> None:
        pymunk = import_pymunk()
        space = pymunk.Space()
        space.gravity = (0.0, -GRAVITY)
        moment = pymunk.moment_for_circle(s.mass, 0.0, RADIUS)
        self.bodies = []
        shapes: list[Any] = []
        for (x, y), (vx, vy) in zip(s.pos.tolist(), s.vel.tolist(), strict=True):
            body = pymunk.Body(s.mass, moment)
            body.position = (x, y)
            body.velocity = (vx, vy)
            circle = pymunk.Circle(body, RADIUS)
            circle.elasticity = BOUNCINESS
            circle.friction = 0.0
            self.bodies.append(body)
            shapes += (body, circle)
        # walls 1 unit thick whose inner faces are the box's sides
        w, h, t = s.width, s.height, 1.0
        for a, b in (((-t, -t), (w + t, -t)), ((-t, h + t), (w + t, h + t)),
                     ((-t, -t), (-t, h + t)), ((w + t, -t), (w + t, h + t))):
            wall = pymunk.Segment(space.static_body, a, b, t)
            wall.elasticity = WALL_ELASTICITY
            wall.friction = 0.0
            shapes.append(wall)
        space.add(*shapes)
        self.space = space
        self.border = Border.sized(w, h)

    def step(self) -> None:
        """One ``Space.step(dt)``."""
        self.space.step(DT)

    def positions(self) -> np.ndarray:
        """Every disc's centre, (N, 2)."""
        return np.array([tuple(b.position) for b in self.bodies], dtype=float).reshape(-1, 2)

    def kinetic_energy(self) -> float:
        """Total kinetic energy of the discs, 1/2 m v^2 (Chipmunk's ``Body.kinetic_energy`` leaves out the 1/2)."""
        vel = np.array([tuple(b.velocity) for b in self.bodies], dtype=float).reshape(-1, 2)
        return float(0.5 * (np.array([b.mass for b in self.bodies]) * (vel**2).sum(axis=1)).sum())

    def close(self) -> None:
        """Nothing to release."""


def wall_overlap(positions: np.ndarray, border: Border) -> float:
    """How far the deepest disc reaches past a side of ``border`` (0 when every disc is wholly inside)."""
    lo = np.array([border.xmin, border.ymin]) + RADIUS
    hi = np.array([border.xmax, border.ymax]) - RADIUS
    return float(max(0.0, (lo - positions).max(), (positions - hi).max()))


def inside(positions: np.ndarray, border: Border, tolerance: float = RADIUS / 2) -> bool:
    """Whether every disc stays in ``border``: none reaches more than ``tolerance`` past a side.

    pymunk lets a falling disc sink into a wall for a few steps (its solver
    removes overlap gradually, allowing ``collision_slop``); popecs's bounce
    edge never lets one past, so the default tolerance is half a radius.
    """
    return wall_overlap(positions, border) <= tolerance


def cpu_steps(step: Callable[[], None], count: int) -> list[float]:
    """CPU milliseconds (``time.process_time``) of each of ``count`` calls of ``step``."""
    samples = []
    for _ in range(count):
        t0 = time.process_time()
        step()
        samples.append((time.process_time() - t0) * 1000.0)
    return samples


def side_by_side(sims: dict[str, Any], *, warmup: int, runs: int, blocks: int
                 ) -> tuple[dict[str, list[float]], dict[str, float]]:
    """Per-step CPU ms of each simulation: ``warmup`` untimed steps each, then ``runs`` timed, in alternating blocks.

    Also returns each simulation's first warm-up step (ms): where a compiled
    kernel is compiled or loaded, outside the timed steps.
    """
    first: dict[str, float] = {}
    for name, sim in sims.items():
        first[name] = cpu_steps(sim.step, 1)[0]
        for _ in range(warmup - 1):
            sim.step()
    samples: dict[str, list[float]] = {name: [] for name in sims}
    per_block = [runs // blocks + (k < runs % blocks) for k in range(blocks)]
    for count in per_block:
        for name, sim in sims.items():
            samples[name] += cpu_steps(sim.step, count)
    return samples, first


def breakdown(sim: PopecsScene, steps: int) -> dict[str, float]:
    """Median CPU ms per part of ``steps`` more popecs steps: physics, detection (broad + narrow), the rest."""
    from popecs.collisions.system import CollisionSystem

    parts: dict[str, list[float]] = {"physics_ms": [], "detect_ms": [], "response_ms": []}
    for _ in range(steps):
        physics = collide = detect = 0.0
        for system in sim.systems:
            if isinstance(system, CollisionSystem):
                inner = system._contacts
                spent: list[float] = []

                def timed(*args: Any, inner: Any = inner, spent: list[float] = spent) -> Any:
                    t = time.process_time()
                    out = inner(*args)
                    spent.append(time.process_time() - t)
                    return out

                system._contacts = timed  # type: ignore[method-assign]
                t0 = time.process_time()
                system.process(DT)
                collide += time.process_time() - t0
                del system._contacts
                detect += sum(spent)
            else:
                t0 = time.process_time()
                system.process(DT)
                physics += time.process_time() - t0
        parts["physics_ms"].append(physics * 1000.0)
        parts["detect_ms"].append(detect * 1000.0)
        parts["response_ms"].append((collide - detect) * 1000.0)
    return {name: round(float(np.median(v)), 3) for name, v in parts.items()}


def run(ctx: BenchContext) -> list[Row]:
    """Rows for popecs and pymunk at each N (ratio: pymunk's median over popecs's)."""
    import_pymunk()  # fail at once, and visibly, when the baseline is missing
    rows: list[Row] = []
    pymunk_ms_per_body = 0.0  # the last pymunk step time per disc, to estimate the next N's cost
    jit_ms: float | None = warm_kernels()
    for n in ctx.sizes([1_000, 10_000, 100_000], tiny=[200]):
        runs = {1_000: 10, 10_000: 3}.get(n, 1) * ctx.runs() if not ctx.tiny else 2
        warmup = ctx.warmup()
        s = scene(n)
        sims: dict[str, Any] = {"popecs": PopecsScene(s)}
        # set-up is ~30 us per pymunk body here; the steps grow a little faster than N
        estimate_s = n * 30e-6 + (warmup + runs) * pymunk_ms_per_body * n * 2 / 1000
        left_out = None
        if ctx.quick and pymunk_ms_per_body and estimate_s > QUICK_PYMUNK_BUDGET_S:
            left_out = f"left out in quick mode (estimated {estimate_s:.0f} s > {QUICK_PYMUNK_BUDGET_S:g} s)"
            ctx.progress(f"{NAME}: pymunk {left_out} at n={n}")
        else:
            ctx.progress(f"{NAME}: building the pymunk space, n={n}")
            sims["pymunk"] = PymunkScene(s)
        ctx.progress(f"{NAME} [{'+'.join(sims)}] n={n}")
        samples, first = side_by_side(sims, warmup=warmup, runs=runs, blocks=1 if ctx.tiny else 4)
        simulated = (warmup + runs) * DT
        for name, sim in sims.items():
            rows.append(row_from_samples(NAME, name, n, samples[name], baseline="pymunk" if name == "popecs" else None,
                                         ke=round(sim.kinetic_energy(), 1),
                                         inside=inside(sim.positions(), sim.border),
                                         wall_overlap=round(wall_overlap(sim.positions(), sim.border), 3),
                                         simulated_s=round(simulated, 3), cover=round(s.cover, 4)))
            if left_out is not None:
                rows[-1].extra["pymunk"] = left_out  # shown in the table; the target reads "not measured"
            if name == "popecs":  # the compile (or cache load) fell on the first warm-up step, not the medians
                if jit_ms is not None:
                    rows[-1].extra["jit_ms"] = round(jit_ms, 1)
                    jit_ms = None
                rows[-1].extra["first_step_ms"] = round(first[name], 2)
                rows[-1].extra.update(breakdown(sim, 2 if ctx.tiny else max(3, runs // 2)))
            sim.close()
        if "pymunk" in sims:
            pymunk_ms_per_body = rows[-1].median_ms / n
    return compare(rows)


if __name__ == "__main__":
    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print("..", m, file=sys.stderr))))
