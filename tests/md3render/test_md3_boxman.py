"""The box player saved as a real player folder: loaded, configured, animated and rendered with no shared files."""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from popecs.cli import main as popecs_main
from popecs.config.game import ConfiguredGame
from popecs.input.sources import ScriptedInput
from popecs.md3 import load
from popecs.render.md3_plugin import load_rig
from popecs.render.md3_shapes import box_player, write_box_player


@pytest.fixture
def boxman(tmp_path):
    return write_box_player(tmp_path / "models" / "players" / "boxman")


def test_the_saved_player_loads_back_as_built(boxman):
    entry = load_rig(boxman, "default", boxman / "gun.md3")
    built = box_player()
    for part, model in built.parts().items():
        assert entry.rig.parts()[part] == model
    assert entry.rig.animations.names[:2] == ["BOTH_DEATH1", "BOTH_DEAD1"]
    assert entry.rig.animations["LEGS_RUN"].first == 1 and entry.rig.animations["LEGS_IDLE"].first == 7
    assert all(path == boxman / "box.png" for table in entry.skins.values() for path in table.values())
    assert load(boxman / "gun.md3").surfaces[0].name == "w_gun"


def test_a_configured_boxman_runs_when_it_walks(boxman, tmp_path):
    path = tmp_path / "world.toml"
    path.write_text("""
[game]
name = "boxman"

[world]
width = 20.0
height = 6.0

[prefabs.hero]
tags = ["Player"]
radius = 0.9
max_speed = 10.0
edge = "clamp"
listener = { type = "hopper", walk_speed = 4.0 }
sprite = { kind = "md3", player = "models/players/boxman", weapon = "models/players/boxman/gun.md3" }

[[spawn]]
prefab = "hero"
position = [3.0, 0.9]
""")
    game = ConfiguredGame(path, input_source=ScriptedInput.steps([(0, "right", 40)]))
    game.run_steps(20)
    row = game.world.row_of(game.player)
    anims = game.md3.entries[0].rig.animations
    assert anims.names[int(game.world.columns.anim_state[row])] == "LEGS_RUN"
    game.run_steps(60)
    assert anims.names[int(game.world.columns.anim_state[row])] == "LEGS_IDLE"


@pytest.mark.gl
def test_render_the_saved_player(boxman, tmp_path):
    out = tmp_path / "boxman.png"
    assert popecs_main(["md3", "render", str(boxman), "--weapon", str(boxman / "gun.md3"), "--size", "80x100",
                        "-o", str(out)]) == 0
    px = np.asarray(Image.open(out).convert("RGB")).astype(int)
    orange = (px[..., 0] > 150) & (px[..., 2] < 100)  # the skin picture's two colours, lit
    blue = (px[..., 2] > 120) & (px[..., 0] < 100)
    assert orange.sum() > 30 and blue.sum() > 30, "textured with box.png, not the missing-texture checker"
