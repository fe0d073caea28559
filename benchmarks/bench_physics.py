"""Physics step (forces + integrate + edges + ageing) in bulk over the columns vs a plain per-entity esper Processor.

``bulk`` is popecs's physics systems: gravity and drag each one compiled pass
(drag's rates from numpy), integrate + edges one pass, ageing one pass
(numba kernels, compiled or loaded in the warm-up calls, never in a median).
``per-entity`` is the same physics one entity at a time in a plain esper Processor.
"""
from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import esper
import numpy as np

from benchmarks.harness import BenchContext, Row, compare, timed_row
from popecs.ecs import World
from popecs.physics import Border, Drag, Gravity, physics_systems

NAME = "physics"
DESCRIPTION = "one physics step: gravity + drag, integrate, max speed, bounce edges, ageing"


def bulk_world(n: int, seed: int = 0) -> tuple[World, list]:
    """A world of ``n`` bodies with gravity and drag in a long 12-high border."""
    rng = np.random.default_rng(seed)
    world = World(seed=seed, border=Border.sized(max(100.0, n / 10), 12), capacity=n)
    world.add_force("gravity", Gravity(25, (-0.3, -1)))
    world.add_force("drag", Drag(0.5))
    w = world.border.width
    for _ in range(n):
        world.spawn(body=dict(position=(rng.uniform(1, w - 1), rng.uniform(1, 11)), velocity=rng.normal(size=2),
                              radius=rng.uniform(0.3, 0.8), bounciness=0.9, max_speed=10.0,
                              forces=("gravity", "drag")))
    return world, physics_systems(world)


@dataclass
class PlainBody:
    """The per-entity baseline's component: every field a Python attribute."""

    x: float
    y: float
    vx: float
    vy: float
    radius: float
    mass: float
    bounciness: float
    max_speed: float = math.inf
    age: float = 0.0


class PlainPhysicsProcessor(esper.Processor):
    """The same physics, one entity at a time, as a straightforward esper game would write it."""

    def __init__(self, border: Border, gravity: tuple[float, float], drag: float) -> None:
        self.border, self.gravity, self.drag = border, gravity, drag

    def process(self, dt: float) -> None:
        gx, gy = self.gravity
        b = self.border
        for _, body in esper.get_component(PlainBody):
            ax = gx + self.drag * (-body.vx) / body.mass
            ay = gy + self.drag * (-body.vy) / body.mass
            body.vx += ax * dt
            body.vy += ay * dt
            speed = math.hypot(body.vx, body.vy)
            if speed > body.max_speed:
                body.vx *= body.max_speed / speed
                body.vy *= body.max_speed / speed
            body.x += body.vx * dt
            body.y += body.vy * dt
            r = body.radius
            if body.x < b.xmin + r:
                body.x, body.vx = 2 * (b.xmin + r) - body.x, abs(body.vx) * body.bounciness
            elif body.x > b.xmax - r:
                body.x, body.vx = 2 * (b.xmax - r) - body.x, -abs(body.vx) * body.bounciness
            if body.y < b.ymin + r:
                body.y, body.vy = 2 * (b.ymin + r) - body.y, abs(body.vy) * body.bounciness
            elif body.y > b.ymax - r:
                body.y, body.vy = 2 * (b.ymax - r) - body.y, -abs(body.vy) * body.bounciness
            body.age += dt


def plain_world(n: int, seed: int = 0) -> PlainPhysicsProcessor:
    """An esper world of ``n`` PlainBody entities, made current."""
    rng = np.random.default_rng(seed)
    name = f"bench-plain-{n}"
    esper.switch_world(name)
    esper.clear_database()
    border = Border.sized(max(100.0, n / 10), 12)
    for _ in range(n):
        r = rng.uniform(0.3, 0.8)
        vx, vy = rng.normal(size=2)
        esper.create_entity(PlainBody(rng.uniform(1, border.width - 1), rng.uniform(1, 11), vx, vy, r, r**3, 0.9, 10.0))
    g = np.array([-0.3, -1.0])
    g = g / np.linalg.norm(g) * 25
    return PlainPhysicsProcessor(border, (g[0], g[1]), 0.5)


def run(ctx: BenchContext) -> list[Row]:
    """Rows for bulk vs per-entity at each N."""
    rows = []
    dt = 1 / 120
    for n in ctx.sizes([1_000, 10_000, 100_000], tiny=[200]):
        world, systems = bulk_world(n)

        def bulk_step():
            for s in systems:
                s.process(dt)

        rows.append(timed_row(NAME, "bulk", n, bulk_step, ctx, baseline="per-entity"))
        world.close()
        proc = plain_world(n)
        runs = max(2, ctx.runs() // (3 if n >= 100_000 else 1))
        rows.append(timed_row(NAME, "per-entity", n, lambda: proc.process(dt), ctx, runs=runs))
        esper.switch_world("default")
        esper.delete_world(f"bench-plain-{n}")
    return compare(rows)


if __name__ == "__main__":
    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print("..", m, file=sys.stderr))))
