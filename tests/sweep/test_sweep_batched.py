"""A group stepped as one batch of worlds gives, row for row, the single runs' rows (less the state digest).

The harsh setting (no grace period, a bump kills, eight balls a second)
ends most runs inside the frame count, so the batch must read each world
at the step its game ends, as a single game freezes there.
"""
from __future__ import annotations

import pytest

from popecs.sweep import GameRef, read_csv, run_group, setting_config
from popecs.sweep.batched import random_draws
from popecs.sweep.policies import RandomPolicy, play_actions
from popecs.sweep.runs import batchable

HARSH = {"rules.grace": 0.0, "rules.bump_damage": 5.0, "spawners.balls.rate": 8.0}
DEFAULT = {"spawners.balls.rate": 0.5}


@pytest.fixture(scope="module")
def game():
    return GameRef.find("ballworld")


def _without_digest(rows):
    for row in rows:
        assert len(row.pop("state_digest")) == 64
    return rows


@pytest.mark.parametrize(("policy", "settings", "frames", "ended"), [
    ("random", HARSH, 480, 4), ("random", DEFAULT, 120, 0), ("none", HARSH, 240, 2), ("none", DEFAULT, 60, 0)])
def test_a_batched_group_gives_the_single_runs_rows(game, policy, settings, frames, ended):
    seeds = range(3, 9)
    batched = run_group(game, settings, seeds, frames, policy, digest=False)
    single = _without_digest(run_group(game, settings, seeds, frames, policy))
    assert batched == single  # every key (score, health, time, player, counters, ...) and its value
    assert sum(r["game_over"] for r in single) >= ended
    if ended:  # some games ended before the last frame: their clocks stopped there, their step counts did not
        over = [r for r in single if r["game_over"]]
        assert all(r["time"] < frames / 60 and r["steps"] == 2 * frames for r in over)


def test_batched_random_draws_are_the_random_policys(game):
    actions = play_actions(setting_config(game, {}))
    draws = random_draws([11, 12], 5, len(actions)) < 0.5
    for k, seed in enumerate((11, 12)):
        policy = RandomPolicy(actions, seed)
        expected = [{a for a, d in zip(actions, row, strict=True) if d} for row in draws[k]]
        assert [policy(None, s) for s in range(5)] == expected


def test_only_exact_policies_are_batched(game):
    config = setting_config(game, {})
    assert batchable(config, "random") and batchable(config, "none")
    assert not batchable(config, "autopilot") and not batchable(config, "games.ballworld.autopilot:autopilot")
    stress = run_group(game, {"rules.extra_balls": 3}, [0], 2, "random", digest=False)  # a batch refuses these
    assert stress == _without_digest(run_group(game, {"rules.extra_balls": 3}, [0], 2, "random"))
    rows = run_group(game, {}, [0, 1], 2, "autopilot", digest=False)  # single games, the digest left out
    assert [sorted(r) for r in rows] == [sorted(r) for r in _without_digest(run_group(game, {}, [0, 1], 2))]


def test_the_command_line_without_digests_writes_the_single_runs_table(tmp_path):
    from popecs.cli import main as popecs

    flags = ["sweep", "ballworld", "--seeds", "3", "--set", "rules.bump_damage=1,5", "--set", "rules.grace=0",
             "--frames", "240", "--policy", "random", "--workers", "1", "--quiet"]
    assert popecs([*flags, "--no-digest", "--out", str(tmp_path / "batched.csv")]) == 0
    assert popecs([*flags, "--out", str(tmp_path / "single.csv")]) == 0
    batched, single = read_csv(tmp_path / "batched.csv"), _without_digest(read_csv(tmp_path / "single.csv"))
    assert batched == single and len(batched) == 6
