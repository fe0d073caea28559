"""The peers benchmark keeps numba's compile (or cache load) out of its medians and says where the step goes."""
from __future__ import annotations

import numpy as np

from benchmarks import bench_peers as peers
from benchmarks.harness import BenchContext
from popecs.collisions import collisions_of


def test_the_popecs_row_carries_its_warm_up_and_breakdown():
    rows = peers.run(BenchContext(tiny=True))
    popecs = next(r for r in rows if r.variant == "popecs")
    extra = popecs.extra
    for key in ("jit_ms", "first_step_ms", "physics_ms", "detect_ms", "response_ms"):
        assert key in extra and extra[key] >= 0.0, key
    assert extra["jit_ms"] > 0.0  # the kernels were compiled or loaded before the scene's first step


def test_the_warm_up_scene_is_crowded_enough_to_run_the_whole_collision_step():
    """Its discs overlap, so the response and its edge pass run (and compile) before anything is timed."""
    rng = np.random.default_rng(1)
    sim = peers.PopecsScene(peers.Scene(rng.uniform(0.0, 4.0, (40, 2)), rng.normal(0.0, 50.0, (40, 2)), 4.0, 4.0))
    sim.step()
    assert collisions_of(sim.world).stats.physical > 0
    sim.close()
    assert peers.warm_kernels() > 0.0
