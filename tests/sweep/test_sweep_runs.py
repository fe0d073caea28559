"""A sweep's rows are the game's own ``--json`` runs; policies, settings and the table behave as documented."""
from __future__ import annotations

import json

import pytest

from games.ballworld import CONFIG
from games.ballworld.__main__ import main as ballworld
from popecs.sweep import (GameRef, SweepError, make_groups, read_csv, run_group, run_sweep, settings_product,
                          setting_config, write_csv)
from popecs.sweep.engine import auto_group_size
from popecs.sweep.policies import play_actions, policy_maker


@pytest.fixture(scope="module")
def game():
    return GameRef.find("ballworld")


def _json_run(capsys, argv):
    assert ballworld(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_a_row_is_the_json_of_the_same_headless_run(game, capsys):
    rows = run_group(game, {}, [3, 4], 30, "autopilot")  # the second run reuses the group's configuration
    for row, seed in zip(rows, (3, 4), strict=True):
        ran = _json_run(capsys, ["--headless", "--autopilot", "--frames", "30", "--seed", str(seed), "--json",
                                 "--quiet"])
        assert row == {"seed": seed, **ran}
    assert next(iter(rows[0])) == "seed" and rows[0]["state_digest"] != rows[1]["state_digest"]


def test_a_row_with_a_setting_is_the_json_of_a_configuration_that_says_so(game, capsys, tmp_path):
    text = CONFIG.read_text()
    assert "\nfirst_balls = 3" in text
    changed = tmp_path / "world.toml"
    changed.write_text(text.replace("\nfirst_balls = 3", "\nfirst_balls = 6"))
    [row] = run_group(game, {"rules.first_balls": 6}, [5], 20, "autopilot")
    ran = _json_run(capsys, ["--headless", "--autopilot", "--frames", "20", "--seed", "5", "--json", "--quiet",
                             "--config", str(changed)])
    assert row == {"rules.first_balls": 6, "seed": 5, **ran}
    assert row["entities"] == 8 and row["balls_spawned"] == 6  # the player, the hoop and six balls


def test_the_random_policy_presses_the_play_actions_reproducibly(game):
    assert play_actions(setting_config(game, {})) == ["left", "right", "hop"]  # not pause or restart
    a = run_group(game, {}, [1, 2], 40, "random")
    assert a == run_group(game, {}, [1, 2], 40, "random")
    idle = run_group(game, {}, [1, 2], 40, "none")
    assert [r["player"] for r in a] != [r["player"] for r in idle]  # it moved the player
    assert a[0]["player"] != a[1]["player"]  # each seed presses its own keys
    assert idle[0]["player"] == idle[1]["player"] == [2.0, 0.4]  # nobody plays: the player stands at the start


def test_a_module_function_policy_plays_like_the_autopilot_it_names(game):
    named = run_group(game, {}, [7], 30, "games.ballworld.autopilot:autopilot")
    assert named == run_group(game, {}, [7], 30, "autopilot")


@pytest.mark.parametrize("spec, words", [
    ("bogus", "expected autopilot, random, none or MODULE:FN"),
    ("no_such_module_here:fn", "cannot import 'no_such_module_here'"),
    ("games.ballworld.autopilot:nothing", "has no 'nothing'; its functions: "),
    ("games.ballworld.autopilot:HORIZON", "is a float, expected a function fn(world, step)"),
])
def test_a_bad_policy_says_what_is_wrong(game, spec, words):
    with pytest.raises(SweepError, match="--policy") as err:
        policy_maker(spec, game, setting_config(game, {}))
    assert words in str(err.value)


def test_groups_cover_every_setting_and_seed_once_in_order():
    settings = settings_product(["rules.grace=1,2,3"])
    groups = make_groups(settings, range(10), 4)
    assert [(g.index, g.seeds) for g in groups] == [(i, s) for i in range(3) for s in
                                                    ((0, 1, 2, 3), (4, 5, 6, 7), (8, 9))]
    assert auto_group_size(settings=2, seeds=1000, workers=2) == 250  # 4 tasks per worker
    assert auto_group_size(settings=3, seeds=200, workers=2) == 67


def test_the_table_holds_settings_seed_and_summary_and_reads_back(game, tmp_path):
    rows = run_sweep(game, settings_product(["rules.first_balls=1,2"]), range(3), 2, "none", workers=1,
                     group_size=2)
    path = write_csv(rows, tmp_path / "t.csv", ["rules.first_balls"])
    header = path.read_text().splitlines()[0].split(",")
    assert header[:2] == ["rules.first_balls", "seed"] and header[2:] == sorted(header[2:])
    assert "state_digest" in header and not {"seconds", "runs_per_s", "wall"} & set(header)  # no timings
    assert read_csv(path) == rows
    assert [(r["rules.first_balls"], r["seed"]) for r in rows] == [(1, 0), (1, 1), (1, 2), (2, 0), (2, 1), (2, 2)]
