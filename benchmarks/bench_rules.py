"""A Ball-Ball enter+stay collision rule: what the handlers add to a collision step, bulk vs one call per pair.

The scene is the collisions benchmark's (radii 0.3-0.8 covering 10% of a
long 12-high world, random velocities), every body a ``Ball``. Each timed
call restores the same positions and velocities (untimed) and runs one
:meth:`popecs.collisions.CollisionSystem.process`, so it times one step of
the same world; about 1,900 pairs touch at 10k bodies.

- ``no-rule``: the step without any rule (the baseline: what the physics costs).
- ``per-pair``: enter and stay rules in the one-pair form, ``handler(world, contact)``
  once per touching pair (what a pymunk ``begin``/``pre_solve`` callback or a
  straightforward esper game does).
- ``bulk``: the same two rules with ``bulk=True``: ``handler(world, events)`` once
  per rule and step, with all the events as arrays.

The handlers do the same small piece of work (count the contacts of each
ball in a column), so the rows show what dispatch costs. ``extra.added_ms``
is the median of (this variant's sample - the ``no-rule`` sample taken just
before it): the variants' samples are interleaved (one of each in turn), so
load on the machine hits them alike and drops out of the difference.
"""
from __future__ import annotations

import os
import sys
import time

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np

from benchmarks.bench_collisions import bulk_world
from benchmarks.harness import BenchContext, Row, compare, row_from_samples
from popecs.ecs import World, tag
from popecs.ecs.columns import ColumnSpec

NAME = "rules"
DESCRIPTION = "collision step with a Ball-Ball enter+stay rule: bulk handler vs one call per pair"
VARIANTS = ("no-rule", "per-pair", "bulk")
#: timed runs per variant at least (cheap: a few ms each), so the added time is a steady median
RUNS = 21
#: above this N the per-pair variant is left out in --quick runs (it takes ~12 us a contact)
PER_PAIR_QUICK_MAX_N = 10_000

Ball = tag("Ball")
HITS = "bench_hits"


def rule_world(n: int, variant: str, seed: int = 0) -> tuple[World, object, dict]:
    """A World holding the scene (every body a Ball) with ``variant``'s rules registered."""
    world, system, s = bulk_world(n, seed, components=lambda: (Ball(),))
    world.add_column(HITS, ColumnSpec(np.int64, (), 0))
    cols = world.columns
    hits = cols.column(HITS)

    def count_pair(w, contact) -> None:
        hits[w.row_of(contact.entity_a)] += 1
        hits[w.row_of(contact.entity_b)] += 1

    def count_bulk(w, events) -> None:
        np.add.at(hits, events.row_a, 1)
        np.add.at(hits, events.row_b, 1)

    if variant == "per-pair":
        system.on_enter(Ball, Ball, count_pair)
        system.on_stay(Ball, Ball, count_pair)
    elif variant == "bulk":
        system.on_enter(Ball, Ball, count_bulk, bulk=True)
        system.on_stay(Ball, Ball, count_bulk, bulk=True)
    return world, system, s


def run(ctx: BenchContext) -> list[Row]:
    """Rows for no-rule, per-pair and bulk at each N, sampled interleaved."""
    rows: list[Row] = []
    dt = 1 / 120
    for n in ctx.sizes([1_000, 10_000, 100_000], quick=[1_000, 10_000, 100_000], tiny=[300]):
        variants = [v for v in VARIANTS if not (v == "per-pair" and ctx.quick and n > PER_PAIR_QUICK_MAX_N)]
        setups = {v: rule_world(n, v) for v in variants}

        def step(variant: str) -> float:
            world, system, s = setups[variant]
            cols = world.columns
            cols.pos[:] = s["pos"]
            cols.vel[:] = s["vel"]
            t0 = time.perf_counter()
            system.process(dt)
            return (time.perf_counter() - t0) * 1000.0

        ctx.progress(f"{NAME} {'/'.join(variants)} n={n}")
        for _ in range(ctx.warmup()):
            for v in variants:
                step(v)
        samples: dict[str, list[float]] = {v: [] for v in variants}
        for _ in range(ctx.runs() if ctx.tiny else max(ctx.runs(), RUNS)):
            for v in variants:
                samples[v].append(step(v))
        base = np.array(samples["no-rule"])
        for v in variants:
            system = setups[v][1]
            extra: dict[str, object] = {"contacts": system.stats.contacts, "handler_calls": system.stats.handler_calls}
            if v != "no-rule":  # the median of the paired differences: each sample minus the no-rule one beside it
                extra["added_ms"] = round(float(np.median(np.array(samples[v]) - base)), 3)
            rows.append(row_from_samples(NAME, v, n, samples[v], baseline="per-pair" if v == "bulk" else None,
                                         **extra))
        for world, _, _ in setups.values():
            world.close()
    return compare(rows)


if __name__ == "__main__":
    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print("..", m, file=sys.stderr))))
