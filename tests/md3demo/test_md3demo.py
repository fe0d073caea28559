"""md3demo: the MD3 player walks, jumps and shoots its targets; without the model files it says how to point at them."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from games.md3demo import CONFIG, CONTROLS, SUMMARY
from popecs.config.game import ConfiguredGame
from popecs.config.md3_sprites import ENV
from popecs.ecs.components import Health
from popecs.input.sources import ScriptedInput
from popecs.render.md3_animation import TORSO_STATE

SHARED_MD3 = Path(__file__).resolve().parents[2].parent / "shared" / "md3"


@pytest.fixture
def have_models():
    if not (SHARED_MD3 / "q3shafe+trepidation").is_dir():
        pytest.skip(f"real MD3 players not available: {SHARED_MD3} is missing (../shared/md3 is not in this checkout)")


def test_the_game_contract():
    assert CONFIG.name == "world.toml" and CONFIG.is_file()
    assert "MD3" in SUMMARY and "fires" in CONTROLS


def test_without_the_models_the_game_stops_with_a_clear_message(tmp_path, monkeypatch, capsys):
    from games.md3demo.__main__ import main

    monkeypatch.setenv(ENV, str(tmp_path / "no-md3-here"))
    assert main(["--headless", "--frames", "2"]) == 2
    err = capsys.readouterr().err
    assert "MD3 player folder not found" in err and ENV in err and str(tmp_path / "no-md3-here") in err


def test_shooting_a_target_leaves_a_corpse_playing_the_death(have_models):
    game = ConfiguredGame(CONFIG, input_source=ScriptedInput.steps([]))
    world = game.world
    targets = game.prefab_rows("target")
    assert len(targets) == 4
    victim = int(world.columns.entity[targets[0]])
    tint = world.columns.color[targets[0]].copy()
    world.component(victim, Health).damage(10.0, world.time)  # as the armed system's last hit would
    game.run_steps(2)
    assert not world.exists(victim)
    corpses = game.prefab_rows("corpse")
    assert len(corpses) == 1
    assert (world.columns.color[corpses[0]] == tint).all(), "the corpse keeps the robot's tint"
    entry = game.md3.entries[int(world.columns.sprite_layer[corpses[0]])]
    anims = entry.rig.animations
    assert anims.names[int(world.columns.anim_state[corpses[0]])] == "BOTH_DEATH1"
    assert anims.names[int(world.columns.column(TORSO_STATE)[corpses[0]])] == "BOTH_DEATH1"
    assert game.summary()["targets"] == 1


def test_the_player_holds_its_weapon_and_the_targets_are_robots(have_models):
    game = ConfiguredGame(CONFIG, input_source=ScriptedInput.steps([]))
    names = {Path(e.folder).name: e for e in game.md3.entries}
    assert set(names) == {"major", "zveeep"}
    assert names["major"].rig.player.weapon is not None and names["zveeep"].rig.player.weapon is None


def test_the_autopilot_scores_and_its_run_is_reproducible(have_models):
    from games.md3demo.autopilot import autopilot

    digests = []
    for _ in range(2):
        game = ConfiguredGame(CONFIG, seed=1, input_source=ScriptedInput.autopilot(autopilot))
        game.run_steps(900)
        summary = game.summary()
        assert summary["score"] >= 2 and summary["targets"] == summary["score"] and not summary["game_over"]
        digests.append(summary["state_digest"])
    assert digests[0] == digests[1]
    player_row = game.world.row_of(game.player)
    assert np.isfinite(game.world.columns.pos[player_row]).all()


def test_headless_run_prints_the_summary(have_models, capsys):
    from games.md3demo.__main__ import main

    assert main(["--headless", "--autopilot", "--frames", "30", "--json", "--quiet"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["frames"] == 30 and "targets" in out and out["game"] == "md3demo"


def test_a_saved_game_resumes_with_its_animation_clocks(have_models):
    from popecs.ecs.persist import state_digest

    script = [(0, "right", 90), (30, "fire", 10), (60, "hop", 5)]
    straight = ConfiguredGame(CONFIG, input_source=ScriptedInput.steps(script))
    straight.run_steps(160)
    first = ConfiguredGame(CONFIG, input_source=ScriptedInput.steps(script))
    first.run_steps(80)
    data = first.save_bytes()
    resumed = ConfiguredGame(CONFIG, input_source=ScriptedInput.steps(script))
    resumed.load_bytes(data)
    assert TORSO_STATE in resumed.world.columns.names
    resumed.run_steps(80)
    assert state_digest(resumed.world) == state_digest(straight.world)


def test_the_guns_header_oddity_is_logged_once_per_file_and_kept_on_every_load(have_models, tmp_path, caplog):
    import logging
    import shutil

    from popecs.md3 import load

    bfg = SHARED_MD3 / "q3shafe+trepidation/game-media/pak1-ccdata/models/weapons2/bfg/bfg.md3"
    copy = tmp_path / "bfg.md3"  # a path no earlier test of this process has read
    shutil.copyfile(bfg, copy)
    oddity = "header flags 1 and num_skins 2"
    with caplog.at_level(logging.DEBUG, logger="popecs.md3"):
        models = [load(copy) for _ in range(3)]
    assert all(any(oddity in w for w in m.warnings) for m in models), "the model keeps its warning on every load"
    mine = [r for r in caplog.records if oddity in r.getMessage()]
    assert [r.levelno for r in mine] == [logging.WARNING, logging.DEBUG, logging.DEBUG]
    assert str(copy) in mine[0].getMessage(), "the warning names its file"


def test_the_robots_are_tinted_from_the_spawners_palette(have_models):
    from popecs.config.loader import load_config

    palette = np.array(load_config(CONFIG).spawners["targets"]["colors"], dtype=np.float32)
    game = ConfiguredGame(CONFIG, seed=1, input_source=ScriptedInput.steps([]))
    tints = game.world.columns.color[game.prefab_rows("target"), :3]
    assert all((np.abs(palette - t).max(axis=1) < 1e-6).any() for t in tints), tints
    assert len({tuple(t) for t in tints.tolist()}) > 1, "seed 1's four robots do not all look alike"
    player = game.world.row_of(game.player)
    assert (game.world.columns.color[player] == 1.0).all(), "the player is drawn as her skin is"
