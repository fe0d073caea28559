"""Spawning and deleting: one flush of 1,000 deletes + 1,000 spawns, Ballworld's start-up with N balls, the HUD status.

Rows (name ``lifecycle``):

- ``flush/bulk``: at N live bodies, queue 1,000 deletes (``delete_rows_later``)
  and 1,000 spawns (one ``spawn_many_later`` call), then ``flush``; timed
  together (making the 1,000 bodies' components included). ``extra.flush_ms``
  is the median of the ``flush()`` call alone. ``flush/per-entity``: the
  same through ``delete_later`` and ``spawn_later`` one entity at a time (the
  old path, kept for small rules). ``flush/bulk-distinct``: ``flush/bulk``
  with a factory whose Names differ per entity (``Name("ball7")``...), so
  its bodies cannot share one template (see ``popecs.ecs.shared``) and each
  keeps its own component tuple: the cost when sharing does not apply.
- ``startup/game``: ``ConfiguredGame`` of Ballworld with ``rules.extra_balls = N``
  (what ``ballworld --balls N`` does before its first frame) plus its first
  fixed step. ``startup/per-entity``: the same world filled by calling the
  spawner's one-ball ``spawn_one`` N times.
- ``status/game``: ``game.status()`` (the HUD's per-frame figures) at N balls.

Every body carries a Name and a tag like a prefab's, so the esper side is paid.
"""
from __future__ import annotations

import itertools
import os
import sys
import time
from typing import Any

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, row_from_samples, timed_row
from popecs.ecs import World
from popecs.ecs.body import BodySpec
from popecs.ecs.components import Name, tag
from popecs.physics import Border

NAME = "lifecycle"
DESCRIPTION = "one flush (1,000 deletes + 1,000 spawns) at N bodies; Ballworld start-up and HUD status with N balls"
BATCH = 1_000
Ball = tag("Ball")


def _spec() -> BodySpec:
    return BodySpec(radius=0.4, bounciness=0.9, max_speed=10.0)


def flush_world(n: int, seed: int = 0, factory: Any = None) -> World:
    """A world of ``n`` bodies (Name + Ball tag each), filled in bulk where the world can."""
    world = World(seed=seed, border=Border.sized(max(100.0, n / 10), 12), capacity=n + 2 * BATCH)
    rng = np.random.default_rng(seed)
    pos = np.column_stack([rng.uniform(1, world.border.width - 1, n), rng.uniform(1, 11, n)])
    if hasattr(world, "spawn_many"):
        world.spawn_many(n, factory or (lambda: (Name("ball"), Ball())), body=_spec(), positions=pos)
    else:
        spec = _spec()
        for p in pos:
            spec.position = (float(p[0]), float(p[1]))
            world.spawn(Name("ball"), Ball(), body=spec)
    return world


def _distinct_names() -> Any:
    """A factory whose every entity gets its own Name ("ball0", "ball1", ...): nothing to share."""
    numbers = itertools.count()
    return lambda: (Name(f"ball{next(numbers)}"), Ball())


def _flush_cycle(world: World, bulk: bool, flush_times: list[float] | None = None, factory: Any = None) -> None:
    rng = world.rng
    n = len(world.columns)
    rows = rng.choice(n, BATCH, replace=False)
    pos = np.column_stack([rng.uniform(1, 50, BATCH), rng.uniform(1, 11, BATCH)])
    if bulk:
        world.delete_rows_later(rows)
        world.spawn_many_later(BATCH, factory or (lambda: (Name("ball"), Ball())), body=_spec(), positions=pos)
    else:
        spec = _spec()
        for e in world.columns.entity[rows].tolist():
            world.delete_later(e)
        for p in pos:
            spec.position = (float(p[0]), float(p[1]))
            world.spawn_later(Name("ball"), Ball(), body=spec)
    t0 = time.perf_counter()
    world.flush()
    if flush_times is not None:
        flush_times.append((time.perf_counter() - t0) * 1000.0)


def _ballworld(n: int, per_entity: bool) -> Any:
    from games.ballworld import CONFIG
    from popecs.config.game import ConfiguredGame
    from popecs.config.loader import load_config

    cfg = load_config(CONFIG)
    cfg.rules["extra_balls"] = 0 if per_entity else n
    game: Any = ConfiguredGame(cfg)
    if per_entity:
        spec = dict(cfg.spawners["balls"], relative_to="")
        b = game.world.border
        spec["x"], spec["y"] = [b.xmin + 1.0, b.xmax - 1.0], [b.ymin + 1.0, b.ymax - 1.0]
        for _ in range(n):
            game.spawners.spawn_one(spec, later=False)
    game.run_steps(1)
    return game


def run(ctx: BenchContext) -> list[Row]:
    """Flush, start-up and status rows."""
    rows: list[Row] = []
    for n in ctx.sizes([10_000, 100_000], quick=[100_000], tiny=[3_000]):
        variants = [("bulk", True, "per-entity", False), ("bulk-distinct", True, "per-entity", True),
                    ("per-entity", False, None, False)]
        for variant, bulk, base, distinct in variants:
            if bulk and not hasattr(World, "spawn_many"):
                continue
            factory = _distinct_names() if distinct else None
            world = flush_world(n, factory=factory)
            flush_times: list[float] = []

            def cycle(world: World = world, bulk: bool = bulk, flush_times: list[float] = flush_times,
                      factory: Any = factory) -> None:
                _flush_cycle(world, bulk, flush_times, factory)

            row = timed_row(NAME, f"flush/{variant}", n, cycle, ctx, baseline=f"flush/{base}" if base else None)
            row.extra["flush_ms"] = round(float(np.median(flush_times[-row.runs:])), 3)
            rows.append(row)
            world.close()
    for n in ctx.sizes([10_000, 100_000], quick=[100_000], tiny=[500]):
        for variant, per_entity in (("game", False), ("per-entity", True)):
            runs = 1 if (ctx.tiny or n >= 100_000) else 3
            # 100k one ball at a time takes tens of seconds: in quick mode it is run at 10k and scaled
            n_run = n // 10 if per_entity and n >= 100_000 and ctx.quick else n
            samples, game = [], None
            for _ in range(runs):
                ctx.progress(f"{NAME} [startup/{variant}] n={n_run}")
                t0 = time.perf_counter()
                game = _ballworld(n_run, per_entity)
                samples.append((time.perf_counter() - t0) * 1000.0 * (n / n_run))
            rows.append(row_from_samples(NAME, f"startup/{variant}", n, samples,
                                         baseline=None if per_entity else "startup/per-entity",
                                         scaled_from=n_run))
            if not per_entity and game is not None:
                rows.append(timed_row(NAME, "status/game", n, game.status, ctx))
            if game is not None:
                game.world.close()
    return compare(rows)


if __name__ == "__main__":
    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print("..", m, file=sys.stderr))))
