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


def making_a_game_section():
    return README.split("## Making a game of your own\n", 1)[1].split("\n## ", 1)[0]


def test_making_a_game_points_to_the_guide_and_uses_one_spelling():
    section = making_a_game_section()
    assert "(docs/guide.md)" in section and "(docs/keys.md)" in section
    assert (REPO / "docs" / "guide.md").is_file() and (REPO / "docs" / "keys.md").is_file()
    assert "game.collisions.on(" in section and "collisions.handlers" not in README
    assert "from popecs.input import InputState" in section


def test_the_readme_md2_sprite_line_works_from_any_folder(tmp_path):
    from popecs.config.loader import load_config
    sprite = re.search(r'`(sprite = \{ kind = "md2".*?\})`', making_a_game_section().replace("\n", " "), re.S)
    assert sprite, "the README names no md2 sprite line"
    line = re.sub(r"\s+", " ", sprite.group(1))
    toml = block("toml", "[prefabs.me]").replace('rules = "games.mygame.rules"\n', "")
    toml = re.sub(r"^sprite = \{ kind = \"polygon\".*$", line, toml, count=1, flags=re.M)
    path = tmp_path / "anywhere" / "world.toml"
    path.parent.mkdir()
    path.write_text(toml)
    cfg = load_config(path)
    model = Path(cfg.prefabs["me"]["sprite"]["model"])
    assert model.is_file() and model.name == "hopper.md2"
