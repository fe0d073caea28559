"""Bullets in flight: one whole game step (physics, collisions, the armed system, the flush) with N shots flying.

The scene: a 100 x 100 bounce box holding N shots (radius 0.125, speed
10-20, in random directions; 60% plain, 30% rubber, 10% missiles homing on
the nearest target), two teams of 4 auto shooters each (firing every 0.1 s,
Pop's 8 live shots each), and 8 large fixed targets with Health that the
shots hit and die on (the plain ones and the missiles). The shots are on
their own collision layer, meeting ships and targets but not each other
(Pop's bullets ignore their siblings), so the broadphase tests N shots
against 16 bodies instead of sorting N; the team filter keeps shots off
their own side; plain shots and missiles are sensors.

- ``bulk``: ``game.step()`` of a Game with the physics systems, the
  collision system and the :class:`popecs.combat.ArmedSystem` (firing,
  damage, stops, missile steering).
- ``no-combat``: the same bodies and systems without the armed system (and
  so without its team column): what N bodies cost anyway.

Both worlds are stepped in turn (one sample of each), so load on the
machine hits them alike; ``extra.added_ms`` is the median of the paired
differences, what shooting adds. Shots die as they hit and the shooters add
more, so N drifts by a few percent over the run (``extra.shots_end``).
"""
from __future__ import annotations

import math
import os
import sys
import time

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, row_from_samples
from popecs.collisions import collision_plugin
from popecs.combat import Armed, ArmedSystem, Shot, Weapon, body_spawner
from popecs.combat.weapons import MISSILE, PLAIN, RUBBER
from popecs.ecs import BodySpec, World
from popecs.ecs.components import Health, tag
from popecs.loop import Game
from popecs.physics import Border

NAME = "bullets"
DESCRIPTION = "a game step with N shots in flight (physics + collisions + armed system), 8 targets, 8 shooters"
VARIANTS = ("no-combat", "bulk")
SIZE = 100.0
RUNS = 31
DT = 1.0 / 120.0

Target = tag("Target")
LAYER_BODIES, LAYER_SHOTS = 1, 2


def bullets_game(n: int, combat: bool, seed: int = 0) -> tuple[Game, World]:
    """A Game with N shots in flight, 8 targets and 8 shooters (armed only when ``combat``)."""
    rng = np.random.default_rng(seed)
    world = World(seed=seed, border=Border.sized(SIZE, SIZE), capacity=n + 64)
    game = Game(world, step=DT)
    collisions = game.add_system(collision_plugin(world))
    # shots on their own layer (bit 2) meeting ships and targets (bit 1), not each other: Pop's bullets ignore
    # their siblings, and the broadphase then sweeps N shots against 16 bodies instead of sorting N
    bullet = BodySpec(radius=0.125, max_speed=22.0, bounciness=1.0, layer=LAYER_SHOTS, mask=LAYER_BODIES)
    if combat:
        loadouts = [Armed((Weapon("shot", auto=True, wait=0.1, aim="nearest", target="Target", lifetime=3.0),), 1),
                     Armed((Weapon("shot", auto=True, wait=0.1, aim="nearest", target="Target", lifetime=3.0),), 2),
                     Armed((Weapon("shot", kind="missile", auto=True, wait=5.0, target="Target"),), 1)]
        spawn, radius = body_spawner(world, {"shot": bullet})
        game.add_system(ArmedSystem(world, loadouts, spawn, radius, collisions))
    for k in range(8):
        x, y = (k + 0.5) * SIZE / 8, SIZE * (0.3 if k % 2 else 0.7)
        extra = {"team": 0} if combat else {}
        world.spawn(Target(), Health(1e9, 1e9, safe_wait=0.0),
                    body=BodySpec(position=(x, y), radius=1.5, fixed=True, extra=extra))
    for k in range(8):
        extra = {"armed": 1 + k % 2, "team": 1 + k % 2} if combat else {}
        world.spawn(body=BodySpec(position=((k + 0.5) * SIZE / 8, SIZE / 2), radius=0.4, fixed=True,
                                  heading=float(rng.uniform(-math.pi, math.pi)), extra=extra))
    pos = rng.uniform(1.0, SIZE - 1.0, (n, 2))
    angle = rng.uniform(-math.pi, math.pi, n)
    speed = rng.uniform(10.0, 20.0, n)
    vel = np.column_stack([np.cos(angle), np.sin(angle)]) * speed[:, None]
    columns = {}
    if combat:
        kind = np.where(rng.random(n) < 0.6, PLAIN, np.where(rng.random(n) < 0.75, RUBBER, MISSILE)).astype(np.int8)
        team = np.full(n, -1, dtype=np.int32)  # one side's stream: it passes through itself
        columns = {"shot": kind, "team": team, "shot_damage": np.ones(n), "shot_weapon": np.where(
            kind == MISSILE, 2, np.where(team == -1, 0, 1)).astype(np.int16), "solid": kind == RUBBER}
    world.spawn_many(n, (lambda: (Shot(),)) if combat else None, body=bullet, positions=pos, velocities=vel,
                     columns=columns)
    return game, world


def run(ctx: BenchContext) -> list[Row]:
    """Rows for no-combat and bulk at each N, sampled interleaved."""
    rows: list[Row] = []
    for n in ctx.sizes([1_000, 10_000, 30_000], quick=[1_000, 10_000], tiny=[300]):
        setups = {v: bullets_game(n, v == "bulk") for v in VARIANTS}

        def step(variant: str) -> float:
            game = setups[variant][0]
            t0 = time.perf_counter()
            game.step()
            return (time.perf_counter() - t0) * 1000.0

        ctx.progress(f"{NAME} {'/'.join(VARIANTS)} n={n}")
        for _ in range(ctx.warmup() + 2):
            for v in VARIANTS:
                step(v)
        samples: dict[str, list[float]] = {v: [] for v in VARIANTS}
        for _ in range(ctx.runs() if ctx.tiny else max(ctx.runs(), RUNS)):
            for v in VARIANTS:
                samples[v].append(step(v))
        base = np.array(samples["no-combat"])
        for v in VARIANTS:
            world = setups[v][1]
            extra: dict[str, object] = {"bodies_end": len(world.columns)}
            if v == "bulk":
                extra["added_ms"] = round(float(np.median(np.array(samples[v]) - base)), 3)
                extra["shots_end"] = int(np.count_nonzero(world.columns.column("shot")))
                extra["shots_fired"] = int(world.resources["combat"]["shots"])
                extra["stopped"] = int(world.resources["combat"]["stopped"])
            rows.append(row_from_samples(NAME, v, n, samples[v], baseline="no-combat" if v == "bulk" else None,
                                         **extra))
        for _, world in setups.values():
            world.close()
    return compare(rows)


if __name__ == "__main__":
    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print("..", m, file=sys.stderr))))
