"""The steering forces from a world.toml: built as written, refused precisely when wrong, and the demo fragment."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.ecs.components import Player
from popecs.physics import Drag, Evade, ObjectGravity, Seek, Spring, Vortex

REPO = Path(__file__).resolve().parents[2]
SNIPPET = REPO / "docs" / "_readme_snippets" / "forces.toml"
HEADER = """
[game]
name = "forces-demo"

[world]
width = 40.0
height = 30.0
origin = [-20.0, -15.0]

[prefabs.player]
tags = ["Player"]
radius = 0.5
fixed = true

[[spawn]]
prefab = "player"
position = [8.0, -8.0]
"""


def write(tmp_path, text: str) -> Path:
    path = tmp_path / "world.toml"
    path.write_text(text)
    return path


def game_of(tmp_path, text: str) -> ConfiguredGame:
    return ConfiguredGame(write(tmp_path, text))


def test_each_new_force_is_built_from_its_table(tmp_path):
    cfg = load_config(write(tmp_path, HEADER + """
[forces.a]
type = "vortex"
strength = 2.0
spiral_angle = 1.0
center = [1.0, 2.0]
spin = 3.0
[forces.b]
type = "seek"
target = "nearest"
tag = "Rock"
intensity = 20.0
speed = 4.0
max_distance = 9.0
[forces.c]
type = "evade"
tag = "Bullet"
radius = 3.0
intensity = 64.0
dart = 2.0
[forces.d]
type = "spring"
target = "chain"
stiffness = 5.0
rest_length = 0.5
damping = 1.0
rod = true
[forces.e]
type = "object_gravity"
target = "entity"
name = "player"
intensity = 2.0
min_distance = 0.2
[forces.f]
type = "drag"
coefficient = 1.0
wind = [2.0, -1.0]
[prefabs.rock]
tags = ["Rock"]
[prefabs.shot]
tags = ["Bullet"]
"""))
    game = ConfiguredGame(cfg)
    forces = game.world.forces
    assert forces["a"] == Vortex(strength=2.0, spiral_angle=1.0, center=(1.0, 2.0), spin=3.0)
    assert forces["b"] == Seek(target="nearest", tag="Rock", intensity=20.0, speed=4.0, max_distance=9.0)
    assert forces["c"] == Evade(tag="Bullet", radius=3.0, intensity=64.0, dart=2.0)
    assert forces["d"] == Spring(target="chain", stiffness=5.0, rest_length=0.5, damping=1.0, rod=True)
    assert forces["e"] == ObjectGravity(target="entity", name="player", intensity=2.0, min_distance=0.2)
    assert forces["f"] == Drag(coefficient=1.0, wind=(2.0, -1.0))
    assert "target_entity" in game.world.columns.names and "standard_max_speed" in game.world.columns.names


def test_drag_blows_bodies_along_at_its_wind(tmp_path):
    game = game_of(tmp_path, HEADER.replace("fixed = true", "fixed = false\nforces = [\"breeze\"]") + """
[forces.breeze]
type = "drag"
coefficient = 2.0
wind = [1.5, -0.5]
""")
    for _ in range(600):
        game.step()
    vel = game.world.columns.vel[game.world.row_of(game.world.first(Player))]
    np.testing.assert_allclose(vel, (1.5, -0.5), atol=1e-6)


@pytest.mark.parametrize(("table", "key", "message"), [
    ('type = "vortex"\nstrength = -1.0', "forces.f.strength", "Vortex.strength must be >= 0, got -1.0"),
    ('type = "vortex"\ncenter = [1.0]', "forces.f.center", "Vortex.center must be a pair (x, y) of numbers"),
    ('type = "seek"\ntarget = "moon"', "forces.f.target",
     "Seek.target must be one of player, nearest, entity, point, chain, got 'moon'"),
    ('type = "seek"\ntarget = "nearest"', "forces.f.tag", 'Seek.tag must name the tag to look for'),
    ('type = "seek"\nintensity = -5.0', "forces.f.intensity", "Seek.intensity must be >= 0, got -5.0"),
    ('type = "seek"\nmax_distance = 0.0', "forces.f.max_distance", "Seek.max_distance must be > 0"),
    ('type = "evade"\ntag = "two words"', "forces.f.tag", "Evade.tag must be a tag name"),
    ('type = "evade"\ndart = 0.0', "forces.f.dart", "Evade.dart must be > 0, got 0.0"),
    ('type = "evade"\nignore_cos = 2.0', "forces.f.ignore_cos", "Evade.ignore_cos must be a cosine in [-1, 1]"),
    ('type = "evade"\nradius = -3.0', "forces.f.radius", "Evade.radius must be >= 0, got -3.0"),
    ('type = "spring"\nstiffness = -1.0', "forces.f.stiffness", "Spring.stiffness must be >= 0, got -1.0"),
    ('type = "spring"\ntarget = "entity"', "forces.f.name", "Spring.name must name the entity"),
    ('type = "spring"\nrod = 1', "forces.f.rod", "Spring.rod must be true or false, got 1"),
    ('type = "object_gravity"\nmin_distance = 0.0', "forces.f.min_distance",
     "ObjectGravity.min_distance must be > 0, got 0.0"),
    ('type = "object_gravity"\npoint = "here"', "forces.f.point", "ObjectGravity.point must be a pair"),
    ('type = "drag"\nwind = "east"', "forces.f.wind", "Drag.wind must be a pair (x, y) of numbers, got 'east'"),
    ('type = "seek"\nspeeed = 1.0', "forces.f.speeed", "unknown key for Seek"),
])
def test_bad_values_are_refused_naming_file_key_and_expectation(tmp_path, table, key, message):
    path = write(tmp_path, HEADER + "\n[forces.f]\n" + table + "\n")
    with pytest.raises(ConfigError) as err:
        load_config(path)
    text = str(err.value)
    assert str(path) in text and f"[{key}]" in text and message in text, text


def test_spawn_spacing_and_chain(tmp_path):
    game = game_of(tmp_path, HEADER + """
[prefabs.head]
[prefabs.seg]
[[spawn]]
prefab = "head"
position = [0.0, 0.0]
[[spawn]]
prefab = "seg"
position = [1.0, 0.0]
spacing = [0.5, 0.25]
count = 4
chain = true
""")
    w = game.world
    heads = game.prefab_rows("head")
    segs = game.prefab_rows("seg")
    np.testing.assert_array_equal(w.columns.pos[segs], [[1.0, 0.0], [1.5, 0.25], [2.0, 0.5], [2.5, 0.75]])
    target = w.columns.column("target_entity")
    chain_ids = np.concatenate([w.columns.entity[heads], w.columns.entity[segs]])
    assert list(target[segs]) == list(chain_ids[:-1])  # each segment targets the one before, the first the head
    assert target[heads[0]] == -1


def run_demo(tmp_path, steps: int) -> tuple[ConfiguredGame, dict[str, np.ndarray]]:
    game = game_of(tmp_path, HEADER + SNIPPET.read_text())
    start = {name: game.world.columns.pos[game.prefab_rows(name)].copy() for name in game.prefabs.names}
    for _ in range(steps):
        game.step()
    return game, start


def test_the_demo_fragment_loads_and_every_force_does_its_part(tmp_path):
    game, start = run_demo(tmp_path, 1200)  # 10 s
    w = game.world
    pos = {name: w.columns.pos[game.prefab_rows(name)] for name in game.prefabs.names}
    player = np.array([8.0, -8.0])
    # enemies seek the player: all much closer than they began
    assert (np.hypot(*(pos["enemy"] - player).T) < np.hypot(*(start["enemy"] - player).T) - 5).all()
    # the worm: its head went after the player, each segment one rest length (0.6) behind the one before
    worm = np.concatenate([pos["worm_head"], pos["worm_segment"]])
    gaps = np.hypot(*np.diff(worm, axis=0).T)
    assert np.all(np.abs(gaps - 0.6) < 0.25), gaps
    assert math.dist(pos["worm_head"][0], player) < math.dist(start["worm_head"][0], player) - 5
    # the leaves swirl counter-clockwise around (10, 5)
    rows = game.prefab_rows("leaf")
    r = w.columns.pos[rows] - (10.0, 5.0)
    spin = r[:, 0] * w.columns.vel[rows, 1] - r[:, 1] * w.columns.vel[rows, 0]
    assert (spin > 0).all() and (np.hypot(*r.T) < 6).all()
    # the planet stays near the drifting sun (object gravity follows it)
    sun = pos["sun"][0]
    assert sun[0] > start["sun"][0][0] + 1.0
    assert math.dist(pos["planet"][0], sun) < 8.0


def test_critters_in_the_demo_flee_the_bullets(tmp_path):
    game = game_of(tmp_path, HEADER + SNIPPET.read_text())
    w = game.world
    fled = 0
    for _ in range(600):
        game.step()
        rows = game.prefab_rows("critter")
        fled = max(fled, int(np.count_nonzero(w.columns.max_speed[rows] > 2.0)))  # darting at twice the speed
    assert fled >= 1
    rows = game.prefab_rows("critter")
    assert (w.columns.max_speed[rows] == 2.0).sum() + (w.columns.max_speed[rows] == 4.0).sum() == len(rows)


def test_a_saved_demo_continues_exactly_and_two_runs_agree(tmp_path):
    from popecs.ecs.persist import state_digest

    text = HEADER + SNIPPET.read_text()
    game = game_of(tmp_path, text)
    for _ in range(150):
        game.step()
    saved = game.save_bytes()
    for _ in range(150):
        game.step()
    after = state_digest(game.world)
    again = game_of(tmp_path, text)
    again.load_bytes(saved)
    for _ in range(150):
        again.step()
    assert state_digest(again.world) == after  # darting speeds, chain targets and forces came back exactly
    fresh = game_of(tmp_path, text)
    for _ in range(300):
        fresh.step()
    assert state_digest(fresh.world) == after  # and a run from the start gives the same
