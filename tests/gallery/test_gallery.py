"""`popecs play`: the gallery lists every game that keeps the contract and starts one, passing its flags through.

New games are found with no edit: a package dropped into games/ (here a
scaffolded game in a temporary folder added to ``games.__path__``), or a
distribution naming its package in the ``popecs.games`` entry points (a
temporary ``.dist-info`` on sys.path). A game that breaks the contract is
reported, never a crash.
"""
from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

import games.arena
import games.ballworld
from popecs import gallery
from popecs.cli import main as popecs
from popecs.config.scaffold import create_game

REPO = Path(__file__).resolve().parents[2]


def flat(text: str) -> str:
    """``text`` with its wrapping undone (runs of whitespace as one space)."""
    return re.sub(r"\s+", " ", text)


def scaffolded(into: Path, name: str) -> Path:
    """A new game made by `popecs new` (which keeps the contract)."""
    return create_game(name, into)


# -- the games that ship ------------------------------------------------------------------------------------------
def test_every_game_in_games_keeps_the_contract():
    found = {g.name: g for g in gallery.discover()}
    assert {"ballworld", "arena"} <= set(found)
    for name, game in found.items():
        assert game.problems == (), f"{name} does not keep the game contract: {game.problems}"
        assert game.config is not None and game.config.is_file()
        assert game.summary and "\n" not in game.summary and game.controls and "\n" not in game.controls
        assert callable(game.main())
    assert found["ballworld"].summary == games.ballworld.SUMMARY
    assert found["arena"].controls == games.arena.CONTROLS


def test_list_shows_every_game_with_its_line_and_controls(capsys):
    assert popecs(["play", "--list"]) == 0
    out = flat(capsys.readouterr().out)
    for game in gallery.discover():
        assert f" {game.name} {game.summary}" in out
        assert f"controls: {game.controls}" in out
    assert "popecs play NAME" in out


def test_play_with_no_game_named_lists_them_too(capsys):
    assert popecs(["play"]) == 0
    listed = capsys.readouterr().out
    assert popecs(["play", "--list"]) == 0
    assert capsys.readouterr().out == listed and "ballworld" in listed


def test_play_runs_the_game_headless_with_the_rest_of_the_command_line(capsys):
    from games.ballworld.__main__ import main as ballworld

    flags = ["--headless", "--autopilot", "--frames", "60", "--seed", "3", "--json"]
    assert popecs(["play", "ballworld", *flags]) == 0
    played = json.loads(capsys.readouterr().out)
    assert played["game"] == "ballworld" and played["frames"] == 60
    assert ballworld(flags) == 0
    direct = json.loads(capsys.readouterr().out)
    assert played["state_digest"] == direct["state_digest"]  # the same game, seed and autopilot: the flags got there


def test_popecs_play_arena_from_a_shell():
    run = subprocess.run([sys.executable, "-m", "popecs", "play", "arena", "--headless", "--frames", "20", "--json",
                          "--quiet"], cwd=REPO, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    summary = json.loads(run.stdout)
    assert summary["game"] == "arena" and summary["frames"] == 20


def test_the_games_own_help_and_usage_errors_pass_through(capsys):
    with pytest.raises(SystemExit) as done:
        popecs(["play", "arena", "--help"])
    assert done.value.code == 0 and "--autopilot" in capsys.readouterr().out
    with pytest.raises(SystemExit) as done:
        popecs(["play", "arena", "--frames", "-1"])
    assert done.value.code == 2 and "--frames must be >= 0" in capsys.readouterr().err


def test_an_unknown_game_exits_2_with_a_suggestion(capsys):
    assert popecs(["play", "ballwrld", "--headless"]) == 2
    err = capsys.readouterr().err
    assert "no game named 'ballwrld'" in err and "did you mean 'ballworld'?" in err
    assert popecs(["play", "zzzz"]) == 2
    err = capsys.readouterr().err
    assert "no game named 'zzzz'" in err and "did you mean" not in err and "arena" in err  # the list instead


def test_suggestions_take_misspellings_and_beginnings():
    names = ["airhockey", "arena", "ballworld", "spacewar", "spacewar_sun"]
    assert gallery.suggest("spacewr", names)[0] == "spacewar"
    assert gallery.suggest("space", names) == ["spacewar", "spacewar_sun"]
    assert gallery.suggest("Arena", names) == ["arena"]
    assert gallery.suggest("qqq", names) == []


# -- new games join with no edit ----------------------------------------------------------------------------------
def test_a_game_dropped_into_games_joins_the_gallery_and_plays(extra_games, capsys):
    scaffolded(extra_games, "tinygame")
    found = {g.name: g for g in gallery.discover()}
    assert found["tinygame"].playable and found["tinygame"].module == "games.tinygame"
    assert found["tinygame"].config == (extra_games / "tinygame" / "world.toml").resolve()
    assert popecs(["play", "--list"]) == 0
    assert " tinygame Tinygame: collect the coins" in flat(capsys.readouterr().out)
    assert popecs(["play", "tinygame", "--headless", "--frames", "5", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["game"] == "tinygame" and summary["frames"] == 5


def test_an_installed_distribution_adds_its_game_through_the_entry_point(tmp_path, monkeypatch, capsys):
    scaffolded(tmp_path, "thirdgame")
    dist = tmp_path / "thirdgame-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: thirdgame\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text(f"[{gallery.ENTRY_POINT_GROUP}]\nthirdgame = thirdgame\n"
                                           "ballworld = thirdgame\nbadvalue = thirdgame:main\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        found = gallery.discover()
        third = gallery.find("thirdgame", found)
        assert third.playable and third.module == "thirdgame" and "thirdgame" in third.origin
        by_module = {(g.name, g.module): g for g in found}
        taken = by_module[("ballworld", "thirdgame")]  # the name is games.ballworld's: reported, not played
        assert "already games.ballworld's" in taken.problems[0]
        assert gallery.find("ballworld", found).module == "games.ballworld"
        assert "must name the game's package" in by_module[("badvalue", "thirdgame:main")].problems[0]
        assert popecs(["play", "--list"]) == 0
        listed = flat(capsys.readouterr().out)
        assert " thirdgame Thirdgame: collect the coins" in listed
        assert "from: entry point thirdgame = 'thirdgame' of thirdgame" in listed
        assert popecs(["play", "thirdgame", "--headless", "--frames", "3", "--json"]) == 0
        assert json.loads(capsys.readouterr().out)["game"] == "thirdgame"
    finally:
        for name in [m for m in sys.modules if m == "thirdgame" or m.startswith("thirdgame.")]:
            del sys.modules[name]


# -- games that break the contract --------------------------------------------------------------------------------
def test_a_game_missing_the_contract_fields_is_reported_not_a_crash(extra_games, capsys):
    scaffolded(extra_games, "goodgame")
    bare = extra_games / "baregame"
    bare.mkdir()
    (bare / "__init__.py").write_text("CONFIG = 'nowhere/world.toml'\nSUMMARY = 'two\\nlines'\n")
    broken = extra_games / "brokengame"
    broken.mkdir()
    (broken / "__init__.py").write_text('"""Broken."""\nraise RuntimeError("half-written")\n')
    nomain = scaffolded(extra_games, "nomaingame")
    (nomain / "__main__.py").write_text('"""No main here."""\n')

    found = {g.name: g for g in gallery.discover()}
    assert found["goodgame"].playable
    problems = " | ".join(found["baregame"].problems)
    assert "no docstring" in problems and "which is not a file" in problems
    assert "SUMMARY must be one line" in problems and "no CONTROLS" in problems
    assert "no __main__.py" in problems
    assert found["brokengame"].problems == ("games.brokengame cannot be imported: RuntimeError: half-written",)
    assert found["nomaingame"].problems == ("no main(argv: list[str] | None = None) -> int in "
                                            "games.nomaingame.__main__",)

    assert popecs(["play", "--list"]) == 0  # the others are still listed
    out = flat(capsys.readouterr().out)
    assert " goodgame Goodgame: collect the coins" in out and " ballworld " in out
    assert " baregame NOT PLAYABLE" in out and "no CONTROLS" in out
    assert "brokengame NOT PLAYABLE" in out and "RuntimeError: half-written" in out
    for name, why in (("baregame", "no CONTROLS"), ("brokengame", "half-written"), ("nomaingame", "no main(")):
        assert popecs(["play", name, "--headless"]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"popecs play: {name} (games.{name}) can't be started:") and why in err


def test_no_games_at_all_says_how_a_game_joins():
    assert "no games found" in gallery.format_list([])
    assert gallery.discover(package="no_such_games_package", group=None) == []
