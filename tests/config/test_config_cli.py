"""The command line stops at start-up with one line and exit code 2 for a broken configuration or flag."""
import json
import subprocess
import sys

import pytest

from tests.config.test_config_errors import REPO, broken


def run(*args, game="ballworld", timeout=600):  # a hang guard, not a speed limit
    """Run ``python -m games.<game> ARGS`` from the repository; returns the finished process."""
    return subprocess.run([sys.executable, "-m", f"games.{game}", *map(str, args)], cwd=REPO, capture_output=True,
                          text=True, timeout=timeout)


def one_line(proc):
    """The single stderr line of a run that stopped at start-up (exit code 2, nothing on stdout)."""
    assert proc.returncode == 2, proc.stderr
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    return lines[0]


def test_bad_binding_stops_headless_runs_too(tmp_path):
    path = broken(tmp_path, 'pause = ["P"]', "pause = 5")
    line = one_line(run("--headless", "--frames", 5, "--config", path))
    assert line.startswith("ballworld: ") and str(path) in line and "[input.bindings.pause]" in line


def test_unknown_hud_field_names_the_available_ones(tmp_path):
    path = broken(tmp_path, 'fields = ["score", "health", "hoops"]', 'fields = ["score", "mana"]')
    line = one_line(run("--headless", "--frames", 5, "--config", path))
    assert "[hud.fields] unknown field 'mana'" in line and "available:" in line and "hoops" in line


def test_corrupt_model_file_is_one_line_naming_the_prefab(tmp_path):
    bad = tmp_path / "bad.md2"
    bad.write_bytes(b"IDP2" + b"\x00" * 40)
    path = broken(tmp_path, "content:models/hopper.md2", str(bad))
    line = one_line(run("--headless", "--frames", 5, "--config", path))
    assert str(path) in line and "[prefabs.player.sprite.model]" in line and str(bad) in line


@pytest.mark.parametrize("flag,name", [("--save", "x.sav"), ("--record", "x.gif"), ("--screenshot", "x.png"),
                                       ("--record-input", "x.rec")])
def test_output_folder_must_exist_before_the_run(tmp_path, flag, name):
    target = tmp_path / "no" / "such" / "dir" / name
    line = one_line(run("--headless", "--frames", 5, flag, target))
    assert flag in line and "does not exist" in line
    assert not (tmp_path / "no").exists()


def test_balls_for_a_game_without_extra_balls_is_an_error():
    line = one_line(run("--headless", "--frames", 3, "--balls", 5, game="arena"))
    assert line == "arena: this game has no --balls (its rules have no extra_balls parameter)"


def test_headless_seconds_are_game_seconds():
    proc = run("--headless", "--seconds", 0.5, "--json")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout)
    assert summary["frames"] == 30 and summary["time"] == pytest.approx(0.5)


def test_replay_of_a_recording_made_after_load_needs_the_same_save(tmp_path):
    save, rec = tmp_path / "s.sav", tmp_path / "r.rec"
    assert run("--headless", "--frames", 10, "--save", save).returncode == 0
    made = run("--headless", "--frames", 10, "--load", save, "--autopilot", "--record-input", rec, "--json")
    assert made.returncode == 0, made.stderr
    line = one_line(run("--replay", rec, "--json"))
    assert str(rec) in line and "recorded from step 20" in line and "load the same save first" in line
    same = run("--load", save, "--replay", rec, "--json")
    assert same.returncode == 0, same.stderr
    assert json.loads(same.stdout)["state_digest"] == json.loads(made.stdout)["state_digest"]


def test_negative_seconds_is_a_usage_error():
    proc = run("--headless", "--seconds", -1)
    assert proc.returncode == 2 and "--seconds must be a finite number >= 0" in proc.stderr


@pytest.mark.parametrize("error", ["ComponentValueError", "OverflowError", "ValueError"])
def test_errors_building_the_game_are_one_line(monkeypatch, capsys, error):
    import popecs.config.game
    from games.ballworld import CONFIG
    from popecs.ecs.validate import ComponentValueError
    from popecs.loop.cli import game_main
    kinds = {"ComponentValueError": ComponentValueError, "OverflowError": OverflowError, "ValueError": ValueError}

    def explode(self, *args, **kwargs):
        raise kinds[error]("Body.mass must be finite, got inf")

    monkeypatch.setattr(popecs.config.game.ConfiguredGame, "__init__", explode)
    assert game_main(CONFIG, ["--headless", "--frames", "3"], prog="ballworld") == 2
    out, err = capsys.readouterr()
    assert out == ""
    expected = f"ballworld: {CONFIG}: cannot build the game: Body.mass must be finite, got inf"
    assert err.strip().splitlines() == [expected]
