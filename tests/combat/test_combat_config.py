"""Shooting from a world.toml: the README's fragment plays, and a broken armed table names its key."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from games.ballworld import CONFIG as BALLWORLD
from popecs.combat.weapons import MISSILE, PLAIN, RUBBER
from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.config.reference import reference_markdown
from popecs.ecs.persist import state_digest
from popecs.input.sources import ScriptedInput

REPO = Path(__file__).resolve().parents[2]
FRAGMENT = (REPO / "docs" / "_readme_snippets" / "shooting.toml").read_text()
HEADER = """
[game]
name = "shooting-demo"
seed = 7

[world]
width = 14.4
height = 9.6
"""


def demo(tmp_path: Path, text: str = FRAGMENT) -> Path:
    path = tmp_path / "world.toml"
    path.write_text(HEADER + text)
    return path


def play(path: Path, events, steps: int) -> ConfiguredGame:
    game = ConfiguredGame(path, input_source=ScriptedInput.steps(events))
    game.run_steps(steps)
    return game


def test_the_fragment_arms_the_ship_and_the_ufos(tmp_path):
    game = ConfiguredGame(demo(tmp_path), input_source=ScriptedInput.steps([(0, "fire", 60), (0, "alt_fire", 60)]))
    cols = game.world.columns
    kinds = set()
    for _ in range(60):
        game.run_steps(1)
        kinds |= set(np.unique(cols.column("shot")).tolist())
        assert np.count_nonzero(cols.column("shot") == PLAIN) <= 8  # max_bullets
    assert {PLAIN, RUBBER} <= kinds
    totals = game.world.resources["combat"]
    assert totals["shots"] >= 9 + 2  # 0.5 s of both triggers: 9 plain at 0.06 s, 2 rubber at 0.25 s
    ship = game.player
    teams = cols.column("team")
    assert teams[game.world.row_of(ship)] > 0
    assert set(teams[cols.column("shot") == PLAIN].tolist()) == {-teams[game.world.row_of(ship)]}


def test_the_ufos_missiles_home_on_the_player(tmp_path):
    game = play(demo(tmp_path), [], 1)
    cols = game.world.columns
    health = game.player_health()
    seen_missile = False
    for _ in range(1800):  # 15 s: the UFOs fire every 2.5 s, their missiles chase the (idle) ship
        game.run_steps(1)
        seen_missile |= bool(np.any(cols.column("shot") == MISSILE))
        if health.value < 10.0:
            break
    assert seen_missile and health.value < 10.0


def test_the_same_inputs_give_the_same_game(tmp_path):
    events = [(0, "fire", 90), (30, "alt_fire", 90), (10, "left", 40), (0, "up", 120)]
    a = play(demo(tmp_path), events, 240)
    b = play(demo(tmp_path), events, 240)
    assert state_digest(a.world) == state_digest(b.world)
    assert a.world.resources["combat"] == b.world.resources["combat"]


def test_save_and_load_go_on_alike(tmp_path):
    events = [(0, "fire", 300), (0, "alt_fire", 300), (0, "right", 30)]
    path = demo(tmp_path)
    a = play(path, events, 120)
    saved = a.save_bytes()
    b = ConfiguredGame(path, input_source=ScriptedInput.steps(events))
    b.load_bytes(saved)
    assert state_digest(a.world) == state_digest(b.world)
    a.run_steps(120)
    b.run_steps(120)
    assert state_digest(a.world) == state_digest(b.world)


def test_a_game_without_armed_prefabs_gets_no_combat():
    game = ConfiguredGame(BALLWORLD)
    assert game.combat is None
    assert "team" not in game.world.columns.names and "shot" not in game.world.columns.names


def test_the_reference_lists_the_armed_keys():
    text = reference_markdown()
    assert "## `[prefabs.NAME.armed]`" in text
    for key in ("bullet", "kind", "fire", "auto", "wait", "muzzle_speed", "lifetime", "damage", "aim", "target",
                "range", "max_bullets", "homing", "kill_score"):
        assert f"| `{key}` |" in text
    assert "| `team` |" in text


ARMED_LINE = ('armed = { bullet = "missile", kind = "missile", auto = true, wait = 2.5, aim = "nearest", '
              'target = "Player", muzzle_speed = 3.0, lifetime = 6.0, homing = 20.0, max_bullets = 2 }')


@pytest.mark.parametrize("old,new,key,expected", [
    ('bullet = "shot"', 'bullet = "shots"', "prefabs.ship.armed[0].bullet", "unknown prefab 'shots' (did you mean"),
    ('bullet = "shot"', 'bullet = "ship"', "prefabs.ship.armed[0].bullet", "a prefab cannot fire itself"),
    ('kind = "plain"', 'kind = "laser"', "prefabs.ship.armed[0].kind", "must be one of 'plain', 'rubber', 'missile'"),
    ('fire = "alt_fire"', 'fire = "alt_fir"', "prefabs.ship.armed[1].fire", "unknown action 'alt_fir' (did you mean"),
    ("wait = 0.06", "wait = -0.06", "prefabs.ship.armed[0].wait", "must be a finite number >= 0, got -0.06"),
    ("lifetime = 3.0", "lifetime = 0.0", "prefabs.ship.armed[0].lifetime", "must be a number > 0"),
    ("muzzle_speed = 10.0", 'muzzle_speed = "fast"', "prefabs.ship.armed[0].muzzle_speed", "must be a finite number"),
    ("damage = 1.0", "damage = -1.0", "prefabs.ship.armed[0].damage", "must be a finite number >= 0"),
    ("max_bullets = 8", "max_bullets = -1", "prefabs.ship.armed[0].max_bullets", "must be at least 0"),
    ("max_bullets = 8", "max_bulets = 8", "prefabs.ship.armed[0].max_bulets", "unknown key; expected one of"),
    ('target = "Player"', 'target = "Players"', "prefabs.ufo.armed.target", "no prefab has tag 'Players'"),
    ('aim = "nearest", target = "Player", ', 'aim = "sideways", target = "Player", ', "prefabs.ufo.armed.aim",
     "must be one of 'heading', 'cursor', 'nearest'"),
    ('target = "Player", ', "", "prefabs.ufo.armed.target", "must name the tag to aim or home at"),
    (ARMED_LINE, 'armed = "gun"', "prefabs.ufo.armed", "must be a table (armed = { bullet = \"shot\" }) or an array"),
    (ARMED_LINE, 'armed = { kind = "plain" }', "prefabs.ufo.armed.bullet", "is required"),
    ('team = "ufos"', "team = 3", "prefabs.ufo.team", "must be a string, got 3"),
])
def test_a_broken_armed_table_names_its_key(tmp_path, old, new, key, expected):
    assert old in FRAGMENT, old
    with pytest.raises(ConfigError) as info:
        load_config(demo(tmp_path, FRAGMENT.replace(old, new, 1)))
    assert info.value.key == key
    assert expected in str(info.value)


def test_too_many_weapons(tmp_path):
    extra = "\n".join('[[prefabs.ufo2.armed]]\nbullet = "shot"\nauto = true\n' for _ in range(5))
    with pytest.raises(ConfigError) as info:
        load_config(demo(tmp_path, FRAGMENT + "\n[prefabs.ufo2]\n" + extra))
    assert info.value.key == "prefabs.ufo2.armed" and "at most 4" in str(info.value)


def test_prefabs_spawn_many_makes_what_one_spawn_each_makes(tmp_path):
    positions = np.array([[1.0, 2.0], [3.0, 4.0], [5.5, 6.5]])
    velocities = np.array([[0.5, 0.0], [0.0, -1.0], [2.0, 2.0]])
    bulk = ConfiguredGame(demo(tmp_path))
    one = ConfiguredGame(demo(tmp_path))
    heading = {"heading": np.array([0.0, 1.0, 2.0])}
    ids = bulk.prefabs.spawn_many("ufo", positions, velocities, later=False, columns=heading)
    singles = [one.prefabs.spawn("ufo", tuple(p), tuple(v), heading=h)
               for p, v, h in zip(positions, velocities, (0.0, 1.0, 2.0), strict=True)]
    cb, co = bulk.world.columns, one.world.columns
    rb, ro = bulk.world.rows_of(ids), one.world.rows_of(singles)
    for name in cb.names:
        np.testing.assert_array_equal(cb.column(name)[rb], co.column(name)[ro], err_msg=name)
    assert cb.column("team")[rb].tolist() == [2, 2, 2] and cb.column("armed")[rb].tolist() == [2, 2, 2]


def test_the_readme_snippets_toml_block_plays(tmp_path):
    text = (REPO / "docs" / "_readme_snippets" / "shooting.md").read_text()
    (body,) = re.findall(r"```toml\n(.*?)```", text, re.S)
    spawn = '[[spawn]]\nprefab = "ship"\nposition = [3.0, 4.0]\n\n[[spawn]]\nprefab = "ufo"\nposition = [11.0, 7.0]\n'
    game = play(demo(tmp_path, body + spawn), [(0, "fire", 30)], 120)
    assert game.world.resources["combat"]["shots"] >= 5  # 0.25 s of fire at 0.06 s (and maybe a UFO missile)


def test_a_bullet_prefab_cannot_carry_a_gun(tmp_path):
    text = FRAGMENT.replace("[prefabs.shot]\n", '[prefabs.shot]\narmed = { bullet = "rubber" }\n', 1)
    with pytest.raises(ConfigError) as info:
        load_config(demo(tmp_path, text))
    assert info.value.key == "prefabs.ship.armed[0].bullet" and "is armed itself" in str(info.value)


def test_status_and_hud_fields_have_the_combat_totals(tmp_path):
    text = FRAGMENT.replace("[input]\n", '[hud]\nfields = ["score", "health", "kills", "shots"]\n\n[input]\n', 1)
    game = ConfiguredGame(demo(tmp_path, text), input_source=ScriptedInput.steps([(0, "fire", 12)]))
    assert game.status()["shots"] == 0 and game.status()["kills"] == 0
    game.run_steps(12)
    assert game.status()["shots"] >= 2 and game.status()["shots"] == game.world.resources["combat"]["shots"]
