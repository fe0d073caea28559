"""The README's examples run as written: a new game from its TOML + rules + __main__, and the library snippet."""
import json
import os
import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
README = (REPO / "README.md").read_text()
BLOCKS = re.findall(r"```(\w+)\n(.*?)```", README, re.S)


def block(lang, marker):
    found = [body for kind, body in BLOCKS if kind == lang and marker in body]
    assert found, f"README has no {lang} block containing {marker!r}"
    return found[0]


def test_the_two_start_commands_come_first():
    first, second = [body.strip() for kind, body in BLOCKS[:2]]
    assert first.endswith("pip install -e . && ballworld")
    assert second.endswith('pip install -e ".[test]" && python -m pytest')
    assert README.index(first) < README.index("## ")


def test_make_your_own_game_example_runs(tmp_path):
    game = tmp_path / "games" / "mygame"
    game.mkdir(parents=True)
    (game / "world.toml").write_text(block("toml", "[prefabs.me]"))
    rules, main = block("python", "games/mygame/rules.py").split("# games/mygame/__main__.py")
    (game / "rules.py").write_text(rules)
    (game / "__main__.py").write_text(main)
    (game / "__init__.py").write_text("")
    script = ("import sys, runpy, games; games.__path__.append(sys.argv[1]); "
              "sys.argv = ['mygame', '--headless', '--frames', '120', '--json']; "
              "runpy.run_module('games.mygame', run_name='__main__')")
    env = dict(os.environ, PYTHONPATH=str(REPO))
    proc = subprocess.run([sys.executable, "-c", script, str(tmp_path / "games")], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout)
    assert summary["game"] == "mygame" and summary["frames"] == 120 and summary["health"] == 3.0


def test_library_snippet_runs():
    code = block("python", "from popecs.ecs import World")
    namespace: dict = {}
    exec(compile(code, "README.md", "exec"), namespace)
    world, ball = namespace["world"], namespace["ball"]
    assert world.step_count == 120
    assert world.body(ball).velocity.x == 3
