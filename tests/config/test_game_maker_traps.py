"""Issue #11's traps: rules that silently never fire, content paths bound to one folder, two spellings of one call."""
import logging
import os
import shutil
import subprocess
import sys
import textwrap
import types
from pathlib import Path

import pytest

from popecs.collisions import collision_plugin
from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config, resolve_content
from popecs.ecs import Player, World, tag

REPO = Path(__file__).resolve().parents[2]

WORLD = """
[game]
name = "trap"
rules = "{rules}"

[world]
width = 20.0
height = 20.0
origin = [-10.0, -10.0]

[collision]
layers = ["me", "coin"]

[prefabs.me]
tags = ["Player"]
layer = ["me"]
collides_with = [{me_sees}]
score = true

[prefabs.coin]
tags = ["Coin"]
fixed = true
solid = false
layer = ["coin"]
collides_with = [{coin_sees}]

[[spawn]]
prefab = "me"
position = [0.0, 0.0]

[[spawn]]
prefab = "coin"
position = [0.5, 0.0]
"""


def rules_module(monkeypatch, name, setup):
    module = types.ModuleType(name)
    module.setup = setup
    monkeypatch.setitem(sys.modules, name, module)
    return name


def write_world(tmp_path, rules, me_sees='"coin"', coin_sees='"me"'):
    path = tmp_path / "world.toml"
    path.write_text(WORLD.format(rules=rules, me_sees=me_sees, coin_sees=coin_sees))
    return path


Coin = tag("Coin")


def pick_up(world, contact):
    world.resources.setdefault("picked", []).append(contact.entity_b)


# -- a rule whose two kinds can never meet --------------------------------------------------------------
@pytest.mark.parametrize("me_sees, coin_sees, key, fix", [
    ('"coin"', "", "prefabs.coin.collides_with", "add 'me' to [prefabs.coin].collides_with"),
    ("", '"me"', "prefabs.me.collides_with", "add 'coin' to [prefabs.me].collides_with"),
    ("", "", "prefabs.me.collides_with",
     "add 'coin' to [prefabs.me].collides_with and add 'me' to [prefabs.coin].collides_with"),
])
def test_a_rule_whose_kinds_never_meet_is_a_start_up_error_naming_both(tmp_path, monkeypatch, me_sees, coin_sees,
                                                                        key, fix):
    name = rules_module(monkeypatch, "trap_rules_never", lambda game: game.collisions.on(Player, Coin, pick_up))
    path = write_world(tmp_path, name, me_sees, coin_sees)
    with pytest.raises(ConfigError) as err:
        ConfiguredGame(path)
    message = str(err.value)
    assert "\n" not in message and err.value.key == key
    assert "Player with Coin" in message and "pick_up" in message and "can never fire" in message
    assert "(me)" in message and "(coin)" in message and fix in message


def test_the_same_rule_fires_once_both_prefabs_list_each_other(tmp_path, monkeypatch):
    name = rules_module(monkeypatch, "trap_rules_meet", lambda game: game.collisions.on(Player, Coin, pick_up))
    game = ConfiguredGame(write_world(tmp_path, name))
    game.step()
    assert len(game.world.resources["picked"]) == 1


def test_the_error_reaches_the_command_line_as_one_line_and_exit_2(tmp_path):
    (tmp_path / "trapgame").mkdir()
    (tmp_path / "trapgame" / "__init__.py").write_text("")
    (tmp_path / "trapgame" / "rules.py").write_text(textwrap.dedent("""
        from popecs.ecs import Player, tag
        def setup(game):
            game.collisions.on(Player, tag("Coin"), lambda world, contact: None)
    """))
    path = write_world(tmp_path / "trapgame", "trapgame.rules", coin_sees="")
    env = dict(os.environ, PYTHONPATH=f"{REPO}{os.pathsep}{tmp_path}")
    script = ("import sys; from popecs.loop.cli import game_main; "
              "sys.exit(game_main(sys.argv[1], ['--headless', '--frames', '2'], prog='trap'))")
    proc = subprocess.run([sys.executable, "-c", script, str(path)], cwd=tmp_path, env=env, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr
    assert "can never fire" in lines[0] and "[prefabs.coin].collides_with" in lines[0]


def test_a_kind_no_prefab_has_is_a_warning_not_an_error(tmp_path, monkeypatch, caplog):
    Bullet = tag("Bullet")
    name = rules_module(monkeypatch, "trap_rules_spawned", lambda game: game.collisions.on(Bullet, Coin, pick_up))
    with caplog.at_level(logging.WARNING, logger="popecs.config"):
        game = ConfiguredGame(write_world(tmp_path, name))
    lines = [r.getMessage() for r in caplog.records]
    assert len(lines) == 1 and "Bullet with Coin" in lines[0] and "no prefab has Bullet" in lines[0]
    assert game.check_collision_rules() == lines  # checkable again after registering more


def test_components_the_rules_add_themselves_are_not_checked(tmp_path, monkeypatch, caplog):
    class Magnet:  # not a tag: the configuration can't know who gets one
        pass

    name = rules_module(monkeypatch, "trap_rules_custom", lambda game: game.collisions.on(Magnet, Coin, pick_up))
    with caplog.at_level(logging.WARNING, logger="popecs.config"):
        ConfiguredGame(write_world(tmp_path, name, coin_sees=""))
    assert caplog.records == []


def test_the_shipped_games_and_the_template_pass_the_check(tmp_path, monkeypatch, caplog):
    from games.arena import CONFIG as ARENA
    from games.ballworld import CONFIG as BALLWORLD
    from popecs.config.scaffold import create_game
    monkeypatch.syspath_prepend(str(tmp_path))
    with caplog.at_level(logging.WARNING, logger="popecs.config"):
        for config in (ARENA, BALLWORLD, create_game("trapcheck", tmp_path) / "world.toml"):
            game = ConfiguredGame(config)
            assert len(game.collisions.rules) >= 2
    assert caplog.records == []


# -- bundled content from any folder --------------------------------------------------------------------
def test_a_copied_ballworld_configuration_loads_and_runs_from_another_folder(tmp_path):
    copy = tmp_path / "elsewhere" / "deeper" / "world.toml"
    copy.parent.mkdir(parents=True)
    shutil.copy(REPO / "games" / "ballworld" / "world.toml", copy)
    cfg = load_config(copy)
    models = [p["sprite"]["model"] for p in cfg.prefabs.values() if p["sprite"] and p["sprite"]["model"]]
    assert models and all(Path(m).is_file() and Path(m).parent == REPO / "content" / "models" for m in models)
    game = ConfiguredGame(cfg)
    game.run_steps(30)
    assert game.world.step_count == 30 and game.player is not None


def test_a_content_reference_names_what_exists_when_the_file_is_missing(tmp_path):
    with pytest.raises(ConfigError) as err:
        resolve_content("content:models/hoper.md2", tmp_path, "w.toml", "prefabs.p.sprite.model")
    message = str(err.value)
    assert "'content:models/hoper.md2'" in message and "hopper.md2" in message and "hoop.md2" in message
    with pytest.raises(ConfigError, match=r"'nosuchpackage'.*not an importable package"):
        resolve_content("nosuchpackage:models/x.md2", tmp_path, "w.toml", "k")


def test_a_relative_path_that_misses_says_how_to_reference_bundled_content(tmp_path):
    (tmp_path / "here.md2").write_bytes(b"")
    with pytest.raises(ConfigError) as err:
        resolve_content("../../content/models/hopper.md2", tmp_path, "w.toml", "k")
    assert "content:models/NAME" in str(err.value)
    assert resolve_content("here.md2", tmp_path) == (tmp_path / "here.md2").resolve()


# -- one spelling ---------------------------------------------------------------------------------------
def test_rules_are_registered_with_collisions_on_and_the_second_spelling_is_gone():
    world = World(seed=1)
    collisions = collision_plugin(world)
    collisions.on(Player, Coin, pick_up)
    assert [(r.type_a, r.type_b, r.phase, r.handler) for r in collisions.rules] == [(Player, Coin, "enter", pick_up)]
    with pytest.raises(AttributeError, match=r"collisions\.on\(TypeA, TypeB, handler\)"):
        collisions.handlers.on(Player, Coin, pick_up)
    assert collisions.remove(pick_up) == 1 and collisions.rules == ()


def test_no_shipped_code_or_doc_uses_the_second_spelling():
    places = [*REPO.glob("games/**/*.py"), *REPO.glob("popecs/**/*.py"), REPO / "README.md", *REPO.glob("docs/*.md")]
    users = [str(p.relative_to(REPO)) for p in places if "collisions.handlers.on" in p.read_text()]
    assert users == []
