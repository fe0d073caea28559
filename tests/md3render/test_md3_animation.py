"""The MD3 players' legs and torso clocks follow the game: run, jump, attack when firing, death at zero health."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from popecs.config.game import ConfiguredGame
from popecs.ecs.components import Health
from popecs.ecs.persist import state_digest
from popecs.input.sources import ScriptedInput
from popecs.render.md3_animation import TORSO_STATE, TORSO_TIME
from tests.md3render.conftest import BFG, MAJOR, ZVEEEP, shared_md3

WORLD = """
[game]
name = "md3-anim"
seed = 3
step = 0.008333333333333333

[world]
width = 30.0
height = 8.0

[forces.gravity]
type = "gravity"
intensity = 25.0
direction = [0.0, -1.0]

[prefabs.hero]
tags = ["Player"]
radius = 0.9
bounciness = 0.0
edge = "clamp"
forces = ["gravity"]
max_speed = 40.0
health = {{ value = 3, maximum = 3 }}
listener = {{ type = "hopper", walk_speed = 5.0, hop_acceleration = 70.0, hop_time = 0.25, hop_min_time = 0.15, \
hop_wait = 0.5, ceiling = 6.5, max_chain = 1 }}
sprite = {{ kind = "md3", player = "{major}", weapon = "{bfg}" }}
armed = {{ bullet = "shot", fire = "fire", wait = 0.35, muzzle_speed = 14.0, lifetime = 0.5 }}

[prefabs.shot]
radius = 0.15
max_speed = 30.0

[prefabs.robot]
radius = 0.9
sprite = {{ kind = "md3", player = "{zveeep}" }}

[[spawn]]
prefab = "hero"
position = [3.0, 0.9]

[[spawn]]
prefab = "robot"
position = [20.0, 0.9]
count = 3
spacing = [2.0, 0.0]
"""


@pytest.fixture
def world_toml(tmp_path) -> Path:
    path = tmp_path / "world.toml"
    path.write_text(WORLD.format(major=shared_md3(MAJOR), bfg=shared_md3(BFG), zveeep=shared_md3(ZVEEEP)))
    return path


def states(game):
    """(legs name, torso name) of the hero."""
    row = game.world.row_of(game.player)
    cols = game.world.columns
    anims = game.md3.entries[int(cols.sprite_layer[row])].rig.animations
    return anims.names[int(cols.anim_state[row])], anims.names[int(cols.column(TORSO_STATE)[row])]


def test_players_start_standing_and_are_indexed_per_player(world_toml):
    game = ConfiguredGame(world_toml)
    assert len(game.md3.entries) == 2  # major (with its BFG) and zveeep, each loaded once
    cols = game.world.columns
    assert sorted(np.unique(cols.sprite_layer[cols.sprite_kind == 8]).tolist()) == [0, 1]
    assert states(game) == ("LEGS_IDLE", "TORSO_STAND")
    game.run_steps(5)
    assert states(game) == ("LEGS_IDLE", "TORSO_STAND")


def test_walking_runs_and_faces_the_way_it_walks(world_toml):
    game = ConfiguredGame(world_toml, input_source=ScriptedInput.steps([(0, "right", 60), (60, "left", 60)]))
    game.run_steps(30)
    row = game.world.row_of(game.player)
    assert states(game)[0] == "LEGS_RUN" and game.world.columns.heading[row] == 0.0
    legs_clock = game.world.columns.anim_time[row]
    assert 0 < legs_clock < 30 * game.clock.step + 1e-9
    game.run_steps(60)
    assert states(game)[0] == "LEGS_RUN" and game.world.columns.heading[game.world.row_of(game.player)] == math.pi
    game.run_steps(60)
    assert states(game)[0] == "LEGS_IDLE"


def test_a_hop_plays_the_jump_and_landing_goes_back_to_idle(world_toml):
    game = ConfiguredGame(world_toml, input_source=ScriptedInput.steps([(0, "hop", 10)]))
    game.run_steps(20)
    assert states(game)[0] == "LEGS_JUMP"
    game.run_steps(240)
    assert states(game)[0] == "LEGS_IDLE"


def test_firing_plays_the_attack_then_the_torso_stands_again(world_toml):
    game = ConfiguredGame(world_toml, input_source=ScriptedInput.steps([(0, "fire", 1)]))
    game.run_steps(2)
    assert states(game) == ("LEGS_IDLE", "TORSO_ATTACK")
    row = game.world.row_of(game.player)
    assert game.world.columns.column(TORSO_TIME)[row] < 2 * game.clock.step
    game.run_steps(60)  # TORSO_ATTACK is 6 frames at 15 fps: 0.4 s
    assert states(game) == ("LEGS_IDLE", "TORSO_STAND")


def test_zero_health_plays_the_death_on_both_and_holds_it(world_toml):
    game = ConfiguredGame(world_toml)
    game.world.component(game.player, Health).value = 0.0
    game.run_steps(3)
    assert states(game) == ("BOTH_DEATH1", "BOTH_DEATH1")
    game.run_steps(400)
    row = game.world.row_of(game.player)
    entry = game.md3.entries[0]
    cols = game.world.columns
    fa, fb, _ = entry.rig.animations.frames(cols.anim_state[[row]], cols.anim_time[[row]])
    death = entry.rig.animations["BOTH_DEATH1"]
    assert fa[0] == fb[0] == death.last  # held: both frames the last one, whatever the blend


def test_real_players_play_quake_iiis_partial_loops(world_toml):
    """A loaded player's frames come from popecs.md3's AnimationTable (Quake III's looping rules), in range."""
    game = ConfiguredGame(world_toml)
    anims = game.md3.entries[0].rig.animations
    assert anims.table is not None and anims.table.names == anims.names
    run = anims.index("LEGS_RUN")
    a = anims["LEGS_RUN"]
    fa, fb, _ = anims.frames(np.full(40, run), np.linspace(0.0, 5.0, 40))
    assert fa.min() >= a.first and fa.max() <= a.last and fb.min() >= a.first and fb.max() <= a.last


def test_the_clocks_are_simulation_state(world_toml):
    digests = []
    for _ in range(2):
        game = ConfiguredGame(world_toml, input_source=ScriptedInput.steps([(0, "right", 50), (20, "fire", 5)]))
        game.run_steps(80)
        digests.append(state_digest(game.world))
    assert digests[0] == digests[1]
    assert TORSO_STATE in game.world.columns.names
