"""`popecs new NAME` makes a game that runs at once and plays by its rules."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from popecs.config.game import ConfiguredGame
from popecs.config.scaffold import create_game
from popecs.ecs import Counters, Health, Score

REPO = Path(__file__).resolve().parents[2]


def test_new_game_runs_from_the_command_line(tmp_path):
    env = dict(os.environ, PYTHONPATH=f"{REPO}{os.pathsep}{tmp_path}")
    made = subprocess.run([sys.executable, "-m", "popecs", "new", "coinrun"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=600)
    assert made.returncode == 0, made.stderr
    assert "python -m coinrun" in made.stdout
    run = subprocess.run([sys.executable, "-m", "coinrun", "--headless", "--frames", "60", "--json"], cwd=tmp_path,
                         env=env, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["game"] == "coinrun"
    again = subprocess.run([sys.executable, "-m", "popecs", "new", "coinrun"], cwd=tmp_path, env=env,
                           capture_output=True, text=True, timeout=600)
    assert again.returncode == 2 and "already exists" in again.stderr


def test_new_game_rules_work(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(tmp_path))
    folder = create_game("coinland", tmp_path)
    game = ConfiguredGame(folder / "world.toml")
    w, p = game.world, game.player
    coin = next(e for e, _ in w.query(__import__("coinland.rules", fromlist=["Coin"]).Coin))
    w.body(p).position = tuple(w.body(coin).position)
    game.step()
    assert w.component(p, Score).value == 1 and w.component(p, Counters)["coins"] == 1 and not w.exists(coin)
    hazard = next(e for e, _ in w.query(__import__("coinland.rules", fromlist=["Hazard"]).Hazard))
    w.body(hazard).position = tuple(w.body(p).position)
    game.step()
    assert w.component(p, Health).value == 2


@pytest.mark.parametrize("name", ["My Game", "class", "Caps", "9lives"])
def test_bad_names_are_refused(tmp_path, name):
    with pytest.raises(ValueError, match="lower-case Python identifier"):
        create_game(name, tmp_path)


@pytest.mark.parametrize("name", ["json", "random", "numpy", "popecs"])
def test_names_that_would_shadow_a_module_are_refused(tmp_path, name):
    with pytest.raises(ValueError, match="already a Python module"):
        create_game(name, tmp_path)


def test_the_template_offers_a_bundled_md2_model_that_loads_from_the_new_folder(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(tmp_path))
    folder = create_game("modelland", tmp_path)
    world = folder / "world.toml"
    lines = world.read_text().splitlines()
    md2 = next(i for i, line in enumerate(lines) if line.startswith('# sprite = { kind = "md2"'))
    assert lines[md2 - 1].startswith('sprite = { kind = "polygon"')
    lines[md2 - 1], lines[md2] = lines[md2][2:], "# " + lines[md2 - 1]
    world.write_text("\n".join(lines) + "\n")
    game = ConfiguredGame(world)
    assert [Path(m).name for m in game.prefabs.model_index] == ["hopper.md2"]
    game.run_steps(10)
    assert game.world.step_count == 10
