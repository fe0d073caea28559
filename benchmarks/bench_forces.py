"""Pop's steering forces in bulk: one physics step (forces + integrate + ageing) of N bodies feeling one force.

Each variant is a world of N bodies with one of the steering forces of
:mod:`popecs.physics.steering` (targets resolved for all of them at once,
then one compiled pass) stepped by popecs's physics systems:

- ``seek/player``: N seekers toward the player (issue 13's target);
- ``seek/per-entity``: the same seek law one entity at a time in a plain
  esper Processor (the baseline a hand-written System would be);
- ``seek/nearest``: N homing bodies, each toward the nearest of 100 tagged
  targets (the bulk nearest query, :func:`popecs.physics.targets.nearest`);
- ``evade``: N critters fleeing the nearest of 100 bullets within 3 units;
- ``spring/chain``: N segments of 100 worms, each on a spring to the one before;
- ``vortex``: N bodies in a vortex;
- ``object_gravity``: N bodies pulled by a named sun.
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
from popecs.ecs.components import Name, Player, tag
from popecs.physics import (Border, Evade, Force, ObjectGravity, Seek, Spring, Vortex, link_chain,
                            physics_systems)

NAME = "forces"
DESCRIPTION = "one physics step of N bodies under one steering force (seek, evade, spring, vortex, object gravity)"

SIDE = 200.0
Target = tag("BenchTarget")
Bullet = tag("Bullet")


def force_world(n: int, variant: str, seed: int = 0) -> tuple[World, list]:
    """A square world of ``n`` bodies under the variant's force, with whatever it aims at."""
    rng = np.random.default_rng(seed)
    world = World(seed=seed, border=Border.sized(SIDE, SIDE, (-SIDE / 2, -SIDE / 2)), capacity=n + 200)
    force: Force
    if variant == "seek/player":
        force = Seek(intensity=5.0)
        world.spawn(Player(), body=dict(position=(0.0, 0.0), fixed=True))
    elif variant == "seek/nearest":
        force = Seek(target="nearest", tag="BenchTarget", intensity=20.0)
        world.spawn_many(100, lambda: (Target(),), positions=rng.uniform(-90, 90, (100, 2)), body=dict(fixed=True))
    elif variant == "evade":
        force = Evade(tag="Bullet", radius=3.0, intensity=64.0)
        world.spawn_many(100, lambda: (Bullet(),), positions=rng.uniform(-90, 90, (100, 2)),
                         velocities=rng.normal(0, 10, (100, 2)), body=dict(max_speed=22.0))
    elif variant == "spring/chain":
        force = Spring(target="chain", stiffness=40.0, rest_length=0.6, damping=4.0)
    elif variant == "vortex":
        force = Vortex(strength=1.0, spiral_angle=0.6 * math.pi, spin=0.5)
    elif variant == "object_gravity":
        force = ObjectGravity(target="entity", name="sun", intensity=1.0)
        world.spawn(Name("sun"), body=dict(position=(0.0, 0.0), mass=500.0, velocity=(0.3, 0.0)))
    else:
        raise ValueError(f"unknown variant {variant!r}")
    world.add_force("force", force)
    ids = world.spawn_many(n, positions=rng.uniform(-95, 95, (n, 2)), velocities=rng.normal(0, 1, (n, 2)),
                           body=dict(forces=("force",), max_speed=3.0))
    if variant == "spring/chain":
        for worm in np.array_split(ids, 100):
            link_chain(world, worm)
    return world, physics_systems(world)


@dataclass
class PlainSeeker:
    """The per-entity baseline's component: every field a Python attribute."""

    x: float
    y: float
    vx: float
    vy: float
    max_speed: float = 3.0


class PlainSeekProcessor(esper.Processor):
    """Seek toward the player and move, one entity at a time, as a straightforward esper System would."""

    def __init__(self, target: tuple[float, float], intensity: float) -> None:
        self.target, self.intensity = target, intensity

    def process(self, dt: float) -> None:
        tx, ty = self.target
        a = self.intensity
        for _, b in esper.get_component(PlainSeeker):
            dx, dy = tx - b.x, ty - b.y
            d = math.hypot(dx, dy)
            if d > 0:
                fx, fy = b.max_speed * dx / d - b.vx, b.max_speed * dy / d - b.vy
                f = math.hypot(fx, fy)
                if f > 0:
                    k = min(a, f / dt) / f
                    b.vx += fx * k * dt
                    b.vy += fy * k * dt
            speed = math.hypot(b.vx, b.vy)
            if speed > b.max_speed:
                b.vx *= b.max_speed / speed
                b.vy *= b.max_speed / speed
            b.x += b.vx * dt
            b.y += b.vy * dt


def plain_world(n: int, seed: int = 0) -> PlainSeekProcessor:
    """An esper world of ``n`` PlainSeeker entities, made current."""
    rng = np.random.default_rng(seed)
    esper.switch_world(f"bench-seek-{n}")
    esper.clear_database()
    for (x, y), (vx, vy) in zip(rng.uniform(-95, 95, (n, 2)), rng.normal(0, 1, (n, 2)), strict=True):
        esper.create_entity(PlainSeeker(float(x), float(y), float(vx), float(vy)))
    return PlainSeekProcessor((0.0, 0.0), 5.0)


VARIANTS = ("seek/player", "seek/nearest", "evade", "spring/chain", "vortex", "object_gravity")


def run(ctx: BenchContext) -> list[Row]:
    """Rows for each force's bulk step at each N, and the per-entity seek baseline."""
    rows = []
    dt = 1 / 120
    for n in ctx.sizes([1_000, 10_000, 100_000], quick=[10_000], tiny=[200]):
        for variant in VARIANTS:
            world, systems = force_world(n, variant)

            def step():
                for s in systems:
                    s.process(dt)

            baseline = "seek/per-entity" if variant == "seek/player" else None
            rows.append(timed_row(NAME, variant, n, step, ctx, baseline=baseline))
            world.close()
        proc = plain_world(n)
        runs = max(2, ctx.runs() // (3 if n >= 100_000 else 1))
        rows.append(timed_row(NAME, "seek/per-entity", n, lambda: proc.process(dt), ctx, runs=runs))
        esper.switch_world("default")
        esper.delete_world(f"bench-seek-{n}")
    return compare(rows)


if __name__ == "__main__":
    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print("..", m, file=sys.stderr))))
