"""Collision step (broadphase + narrowphase + response) in bulk vs a brute-force numpy O(N^2) check vs per-entity esper.

Setup (the issue's): radii uniform in 0.3-0.8, discs covering 10% of a long
world 12 high (its length chosen so the total disc area is 10% of
length x 12), random velocities. Every timed call (but ``bulk-moving``) starts
from the same state (restored, untimed), so it times one step of the same world.

- ``bulk``: :class:`popecs.collisions.CollisionSystem.process` on a real
  World (the banded sort-and-sweep broadphase and the circle narrowphase in
  one compiled call, then the response; no handlers, no walls). The first
  call, which compiles or loads the kernels, is in the warm-up, never in a
  median.
- ``bulk-moving``: the same, but the bodies move between timed calls (as
  the integrate step would move them), so the warm-started sort has work.
- ``brute-force``: the same narrowphase and response, but the pairs come
  from testing every pair with numpy, in row chunks (memory N x 2048); up
  to 10k bodies (100k would take minutes).
- ``per-entity``: a straightforward esper Processor: a dict grid of cells,
  then a Python loop over bodies and neighbour cells with Pop's response
  pair by pair.
"""
from __future__ import annotations

import math
import os
import sys
from collections.abc import Callable
from typing import Any

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import esper
import numpy as np

from benchmarks.bench_physics import PlainBody  # the same plain per-entity component as the physics baseline
from benchmarks.harness import BenchContext, Row, compare, timed_row
from popecs.collisions import CollisionSystem, brute_force_pairs, circle_contacts, collision_plugin, resolve
from popecs.ecs import World
from popecs.physics import Border

NAME = "collisions"
DESCRIPTION = "one collision step (broadphase + response), radii 0.3-0.8 covering 10% of a long 12-high world"
HEIGHT = 12.0
COVER = 0.10
BRUTE_MAX_N = 10_000


def scene(n: int, seed: int = 0) -> dict[str, np.ndarray]:
    """Positions, velocities, radii and masses of ``n`` discs covering COVER of a HEIGHT-high world."""
    rng = np.random.default_rng(seed)
    radius = rng.uniform(0.3, 0.8, n)
    length = math.pi * float((radius**2).sum()) / (COVER * HEIGHT)
    pos = np.column_stack([rng.uniform(0, length, n), rng.uniform(0, HEIGHT, n)])
    return {"pos": pos, "vel": rng.normal(0, 2, (n, 2)), "radius": radius, "mass": radius**3,
            "length": np.float64(length)}


def bulk_world(n: int, seed: int = 0, components: Callable[[], tuple[Any, ...]] = tuple
               ) -> tuple[World, CollisionSystem, dict]:
    """A real World holding the scene, with its collision system (each body also gets ``components()``)."""
    s = scene(n, seed)
    world = World(seed=seed, border=Border.sized(float(s["length"]), HEIGHT), capacity=n)
    system = collision_plugin(world)
    for _ in range(n):
        world.spawn(*components(), body={"bounciness": 0.9})
    cols = world.columns
    cols.pos[:] = s["pos"]
    cols.prev_pos[:] = s["pos"]
    cols.vel[:] = s["vel"]
    cols.radius[:] = s["radius"]
    cols.mass[:] = s["mass"]
    return world, system, s


def brute_force_step(cols) -> None:
    """The same step with the pairs found by an O(N^2) numpy test."""
    i, j = brute_force_pairs(cols.pos, cols.radius, cols.layer, cols.mask)
    c = circle_contacts(cols.pos, cols.radius, i, j)
    resolve(cols.pos, cols.vel, cols.mass, cols.bounciness, cols.fixed | cols.absorber, c.select(c.depth > 0))


class PlainCollisionProcessor(esper.Processor):
    """Collisions one entity at a time, as a straightforward esper game would write them."""

    def __init__(self, cell: float = 1.6) -> None:
        self.cell = cell

    def process(self, dt: float) -> None:
        cell = self.cell
        bodies = [b for _, b in esper.get_component(PlainBody)]
        grid: dict[tuple[int, int], list[int]] = {}
        for k, b in enumerate(bodies):
            grid.setdefault((int(b.x // cell), int(b.y // cell)), []).append(k)
        for k, a in enumerate(bodies):
            cx, cy = int(a.x // cell), int(a.y // cell)
            for gx in (cx - 1, cx, cx + 1):
                for gy in (cy - 1, cy, cy + 1):
                    for m in grid.get((gx, gy), ()):
                        if m <= k:
                            continue
                        b = bodies[m]
                        dx, dy = b.x - a.x, b.y - a.y
                        reach = a.radius + b.radius
                        d2 = dx * dx + dy * dy
                        if d2 >= reach * reach:
                            continue
                        dist = math.sqrt(d2)
                        nx, ny = (dx / dist, dy / dist) if dist > 0 else (1.0, 0.0)
                        wa, wb = 1.0 / a.mass, 1.0 / b.mass
                        u = (a.vx - b.vx) * nx + (a.vy - b.vy) * ny
                        if u > 0:
                            j = (1 + a.bounciness * b.bounciness) * u / (wa + wb)
                            a.vx -= j * wa * nx
                            a.vy -= j * wa * ny
                            b.vx += j * wb * nx
                            b.vy += j * wb * ny
                        push = (reach - dist) / (wa + wb)
                        a.x -= push * wa * nx
                        a.y -= push * wa * ny
                        b.x += push * wb * nx
                        b.y += push * wb * ny


def plain_world(n: int, seed: int = 0) -> tuple[PlainCollisionProcessor, list[PlainBody], dict]:
    """An esper world of ``n`` PlainBody entities (the same scene), made current."""
    s = scene(n, seed)
    esper.switch_world(f"bench-plain-collisions-{n}")
    esper.clear_database()
    discs = []
    for (x, y), (vx, vy), r, m in zip(s["pos"].tolist(), s["vel"].tolist(), s["radius"].tolist(), s["mass"].tolist(),
                                      strict=True):
        d = PlainBody(x, y, vx, vy, r, m, 0.9)
        esper.create_entity(d)
        discs.append(d)
    return PlainCollisionProcessor(), discs, s


def run(ctx: BenchContext) -> list[Row]:
    """Rows for bulk, brute-force and per-entity at each N."""
    rows: list[Row] = []
    dt = 1 / 120
    for n in ctx.sizes([1_000, 10_000, 100_000], quick=[1_000, 10_000, 100_000], tiny=[300]):
        world, system, s = bulk_world(n)
        cols = world.columns

        def restore() -> None:
            cols.pos[:] = s["pos"]
            cols.vel[:] = s["vel"]

        bulk = timed_row(NAME, "bulk", n, lambda: system.process(dt), ctx, setup=restore, baseline="per-entity")
        restore()
        system.process(dt)
        bulk.extra.update(pairs=system.stats.pairs, contacts=system.stats.contacts)
        rows.append(bulk)

        def move() -> None:  # the integrate step's motion, untimed: the sort's warm start is no longer exact
            cols.prev_pos[:] = cols.pos
            cols.pos[:] += cols.vel * dt

        restore()
        moving = timed_row(NAME, "bulk-moving", n, lambda: system.process(dt), ctx, setup=move,
                           baseline="per-entity")
        rows.append(moving)
        restore()
        if n <= BRUTE_MAX_N:
            runs = 2 if ctx.tiny else max(2, ctx.runs() // (4 if n >= 10_000 else 1))
            brute = timed_row(NAME, "brute-force", n, lambda: brute_force_step(cols), ctx, runs=runs, setup=restore)
            brute.extra["bulk_speedup"] = f"{brute.median_ms / bulk.median_ms:.0f}x"
            rows.append(brute)
        world.close()

        if n < 100_000 or not ctx.quick:
            proc, discs, _ = plain_world(n)
            start = [(d.x, d.y, d.vx, d.vy) for d in discs]

            def restore_plain() -> None:
                for d, (x, y, vx, vy) in zip(discs, start, strict=True):
                    d.x, d.y, d.vx, d.vy = x, y, vx, vy

            runs = 2 if (ctx.tiny or n >= 100_000) else max(2, ctx.runs() // (4 if n >= 10_000 else 1))
            rows.append(timed_row(NAME, "per-entity", n, lambda: proc.process(dt), ctx, runs=runs,
                                  setup=restore_plain))
            esper.switch_world("default")
            esper.delete_world(f"bench-plain-collisions-{n}")
    return compare(rows)


if __name__ == "__main__":
    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print("..", m, file=sys.stderr))))
