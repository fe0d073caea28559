"""benchmarks/bench_games.py times every game the gallery finds, and one target covers all of their rows."""
from __future__ import annotations

import pytest

from benchmarks import bench_games
from benchmarks.harness import BenchContext, Row
from benchmarks.targets import GAME_FRAME_MS, TARGETS, Target, evaluate, evaluate_one, game_frame
from popecs import gallery
from popecs.config.scaffold import create_game
from tests.gl_check import headless_gl_problem


def game_row(game: str, ms: float, n: int = 10) -> Row:
    return Row("games", game, n, ms, ms, ms, 3)


def test_a_target_per_game_reads_its_row_at_any_number_of_bodies():
    rows = [game_row("ballworld", 9.0, n=5), game_row("arena", 17.0, n=12)]
    verdicts = {v.target.variant: v for v in evaluate(rows, [game_frame("ballworld"), game_frame("arena"),
                                                             game_frame("spacewar")])}
    assert verdicts["ballworld"].status == "met" and verdicts["ballworld"].value == 9.0
    assert verdicts["arena"].status == "missed" and verdicts["arena"].text.startswith("missed by 1.00 ms")
    assert verdicts["spacewar"].status == "not measured" and "no games/spacewar row" in verdicts["spacewar"].detail


def test_the_every_game_target_checks_the_worst_row_and_names_it():
    every = next(t for t in TARGETS if t.name == "games" and t.variant == "*")
    assert every.issue == 14 and every.limit == GAME_FRAME_MS
    rows = [game_row("a", 3.0), game_row("b", 20.0, n=400), game_row("c", 5.0), Row("other", "x", 1, 99, 99, 99, 1)]
    missed = evaluate_one(every, rows)
    assert missed.status == "missed" and missed.value == 20.0 and "worst of 3: b" in missed.detail
    met = evaluate_one(every, [game_row("a", 3.0), game_row("c", 5.0)])
    assert met.status == "met" and met.value == 5.0 and "worst of 2: c" in met.detail
    assert evaluate_one(every, rows[3:]).status == "not measured"


def test_a_pattern_max_extra_target_takes_the_largest_value():
    target = Target(14, "draw calls", "max_extra", "games", "*", None, 10.0, key="draw_calls")
    rows = [Row("games", g, 1, 1, 1, 1, 1, extra={"draw_calls": k}) for g, k in (("a", 4), ("b", 12), ("c", 7))]
    verdict = evaluate_one(target, rows)
    assert verdict.status == "missed" and verdict.value == 12 and "worst of 3: b" in verdict.detail


def test_the_shipped_games_have_their_targets():
    labelled = {t.variant for t in TARGETS if t.issue == 14 and t.name == "games"}
    assert {"ballworld", "arena", "*"} <= labelled


@pytest.mark.gl
def test_a_new_game_gets_its_benchmark_row_with_no_edit(extra_games):
    reason = headless_gl_problem()
    if reason is not None:
        pytest.skip(f"no headless OpenGL: {reason}")
    create_game("benchgame", extra_games)
    found = [g for g in gallery.discover() if g.name == "benchgame"]
    assert found and found[0].playable
    steps = []
    (row,) = bench_games.game_rows(found, BenchContext(tiny=True, progress=steps.append))
    assert row.name == "games" and row.variant == "benchgame" and row.runs == 2
    assert row.n >= 3  # the player, the coins and hazards its spawners start with
    assert row.extra["autopilot"] == "none" and row.extra["steps"] == 2 and row.extra["draw_calls"] >= 1
    assert row.extra["step_ms"] > 0 and row.extra["draw_ms"] > 0 and row.min_ms <= row.median_ms <= row.max_ms
    assert any("benchgame" in s for s in steps)


def test_the_autopilot_is_found_beside_the_game_or_is_none():
    assert callable(bench_games.find_autopilot("games.ballworld"))
    assert callable(bench_games.find_autopilot("games.arena"))
