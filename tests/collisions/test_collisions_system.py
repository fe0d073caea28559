"""The system as a whole: plugin, stats, options, and the benchmark kept from rotting."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.collisions import CollisionSystem, collision_plugin, collisions_of
from popecs.ecs import BodySpec, World, priorities


def test_plugin_is_one_system_per_world(make_sim):
    sim = make_sim()
    assert collision_plugin(sim.world) is sim.collisions
    assert collisions_of(sim.world) is sim.collisions
    assert sim.collisions.priority == priorities.COLLISIONS
    with pytest.raises(ValueError, match="already has a collision system"):
        collision_plugin(sim.world, skin=0.1)
    other = World()
    try:
        with pytest.raises(LookupError, match="no collision system"):
            collisions_of(other)
    finally:
        other.close()


def test_bad_options_say_what_was_expected():
    world = World()
    try:
        with pytest.raises(ValueError, match="skin"):
            CollisionSystem(world, skin=-1)
        with pytest.raises(ValueError, match="separation"):
            CollisionSystem(world, separation=2)
    finally:
        world.close()


def test_stats_count_the_step(make_sim):
    sim = make_sim()
    for x in (0.0, 0.8, 5.0):
        sim.world.spawn(body=BodySpec(position=(x, 0), radius=0.5))
    sim.step()
    stats = sim.collisions.stats.as_dict()
    assert stats["bodies"] == 3 and stats["pairs"] == 1 and stats["contacts"] == 1 and stats["physical"] == 1
    assert stats["candidates"] >= stats["pairs"]


def test_set_solid_turns_a_body_into_a_sensor(make_sim):
    sim = make_sim()
    a = sim.world.spawn(body=BodySpec(position=(0, 0), velocity=(1, 0), radius=0.5))
    sim.world.spawn(body=BodySpec(position=(0.8, 0), radius=0.5))
    sim.collisions.set_solid(a, False)
    sim.step()
    assert sim.collisions.stats.contacts == 1 and sim.collisions.stats.physical == 0
    assert sim.world.velocity(a).x == pytest.approx(1.0)


def test_benchmark_runs_in_tiny_mode():
    from benchmarks import bench_collisions
    from benchmarks.harness import BenchContext

    rows = bench_collisions.run(BenchContext(tiny=True))
    variants = {r.variant for r in rows}
    assert variants == {"bulk", "bulk-moving", "brute-force", "per-entity"}
    assert all(np.isfinite(r.median_ms) for r in rows)
    bulk = next(r for r in rows if r.variant == "bulk")
    assert bulk.extra["pairs"] > 0
