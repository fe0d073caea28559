"""The car, spaceship and cursor listeners: one ListenerSystem step over N bodies (a third of each kind).

- ``bulk``: the ListenerSystem as a game runs it: one ``listen_many`` per
  kind (the car and spaceship a compiled loop each, the cursor numpy over
  the columns), the settings kept as arrays between steps.
- ``bulk-regather``: the same, but every setting gathered from the
  components again each step (what it costs when every step changes a
  setting, and what it cost before the settings were kept).
- ``per-entity``: each listener's one-entity ``listen`` called row by row.

Left and Up are held and the mouse is over the world, so every kind works.
"""
from __future__ import annotations

import os
import sys

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, timed_row
from popecs.ecs import World
from popecs.input import Car, Cursor, InputSample, InputState, Spaceship, mouse_axes
from popecs.input import _listen
from popecs.input.listeners import ListenerSystem
from popecs.physics import Border

NAME = "listeners"
DESCRIPTION = "one listener step of N car / spaceship / cursor bodies: bulk (settings kept) vs regathered vs per-entity"
KINDS = (Car, Spaceship, Cursor)
#: above this N the per-entity variant is left out in --quick runs
PER_ENTITY_QUICK_MAX_N = 10_000


def listener_world(n: int, seed: int = 0) -> tuple[World, ListenerSystem]:
    """A 200 x 200 world of ``n`` bodies, kinds in turn, with Left + Up held and the mouse at (3, 4)."""
    rng = np.random.default_rng(seed)
    world = World(seed=seed, border=Border(-100.0, -100.0, 100.0, 100.0), capacity=n)
    for i in range(n):
        world.spawn(KINDS[i % 3](), body=dict(position=tuple(rng.uniform(-90, 90, 2)),
                                                 velocity=tuple(rng.uniform(-3, 3, 2)), max_speed=50.0))
    InputState.of(world).update(InputSample.of({"left", "up"}, mouse_axes(3.0, 4.0)), 0.0)
    return world, ListenerSystem(world, KINDS)


def one_at_a_time(world: World) -> None:
    """Every listener's one-entity ``listen``, row by row."""
    state, cols, dt = InputState.of(world), world.columns, 1 / 120
    for kind in KINDS:
        for e in world.ids_with(kind).tolist():
            comp, row = world.component(e, kind), world.row_of(e)
            if kind is Cursor:
                comp.listen(state, cols, row, dt, 0.0, border=world.border)
            else:
                comp.listen(state, cols, row, dt, 0.0)


def _stale() -> None:
    _listen._VERSION[0] += 1  # as if a setting had been assigned: the next step gathers them all again


def run(ctx: BenchContext) -> list[Row]:
    """Rows for bulk, bulk-regather and per-entity at each N."""
    rows: list[Row] = []
    dt = 1 / 120
    for n in ctx.sizes([1_000, 10_000, 100_000], quick=[1_000, 10_000, 100_000], tiny=[300]):
        world, system = listener_world(n)
        rows.append(timed_row(NAME, "bulk", n, lambda s=system: s.process(dt), ctx, baseline="per-entity"))
        rows.append(timed_row(NAME, "bulk-regather", n, lambda s=system: s.process(dt), ctx, setup=_stale,
                              baseline="per-entity"))
        if not (ctx.quick and n > PER_ENTITY_QUICK_MAX_N):
            runs = max(2, ctx.runs() // (3 if n >= 100_000 else 1))
            rows.append(timed_row(NAME, "per-entity", n, lambda w=world: one_at_a_time(w), ctx, runs=runs))
        world.close()
    return compare(rows)


if __name__ == "__main__":
    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print("..", m, file=sys.stderr))))
