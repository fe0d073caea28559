"""A sweep on a local Ray cluster gives the table the same sweep gives on a local process pool, row for row.

Ray starts once for this module (two CPUs, no dashboard). The sweep is the
issue's: 1,000 seeds x 2 settings, a short run each (2 frames), in groups
of 250 seeds per task, so 2,000 runs cost a few seconds of CPU.
"""
from __future__ import annotations

import pytest
import ray

from popecs.sweep import LOCAL_RAY, GameRef, run_sweep, settings_product, write_csv

SEEDS = range(1000)
FRAMES = 2
SETTINGS = ["rules.first_balls=2,4"]  # the balls placed at start: the two settings differ from the first step


@pytest.fixture(scope="module")
def ray_cluster():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        yield ray
    finally:
        ray.shutdown()


def test_a_sweep_of_1000_seeds_x_2_settings_on_ray_equals_the_local_table(ray_cluster, tmp_path):
    game = GameRef.find("ballworld")
    settings = settings_product(SETTINGS)
    on_ray = run_sweep(game, settings, SEEDS, FRAMES, "random", ray=LOCAL_RAY, workers=2, group_size=250)
    local = run_sweep(game, settings, SEEDS, FRAMES, "random", workers=2, group_size=250)
    assert len(on_ray) == len(local) == 2000
    assert on_ray == local  # row for row: settings, seed, every --json key and the state digest
    assert [(r["rules.first_balls"], r["seed"]) for r in local] == [(n, s) for n in (2, 4) for s in SEEDS]
    assert len({r["state_digest"] for r in local}) == 2000  # real runs: every (setting, seed) is its own world
    assert {r["entities"] - r["rules.first_balls"] for r in local} == {2}  # the player, the hoop and those balls
    write_csv(on_ray, tmp_path / "ray.csv", ["rules.first_balls"])
    write_csv(local, tmp_path / "local.csv", ["rules.first_balls"])
    assert (tmp_path / "ray.csv").read_bytes() == (tmp_path / "local.csv").read_bytes()
    # without digests each task steps its 250 seeds as one batch of worlds: the same rows, less the digest
    batched = run_sweep(game, settings, SEEDS, FRAMES, "random", ray=LOCAL_RAY, workers=2, group_size=250,
                        digest=False)
    assert batched == [{k: v for k, v in r.items() if k != "state_digest"} for r in local]


def test_the_command_line_with_ray_writes_the_table_the_local_one_does(ray_cluster, tmp_path, capsys):
    from popecs.cli import main as popecs

    flags = ["sweep", "ballworld", "--seeds", "6", "--set", "rules.first_balls=1,3", "--frames", "2", "--policy",
             "random", "--group-size", "2"]
    assert popecs([*flags, "--ray", "--out", str(tmp_path / "ray.csv")]) == 0  # uses the module's running cluster
    assert "12 runs in" in capsys.readouterr().err
    assert ray_cluster.is_initialized()  # a cluster the sweep did not start is left running
    assert popecs([*flags, "--workers", "1", "--out", str(tmp_path / "local.csv")]) == 0
    assert (tmp_path / "ray.csv").read_bytes() == (tmp_path / "local.csv").read_bytes()
