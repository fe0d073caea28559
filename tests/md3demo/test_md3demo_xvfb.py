"""End to end: md3demo in a real glfw window under Xvfb, played with real keys (xdotool).

The game runs through its own command line (``games.md3demo`` main, with
``--record-input`` and ``--screenshot``). The key script is paced by the
game's steps (tests/key_script.py): Right is held until the game has seen it
WALK_STEPS steps (the player walks right, faces right, her legs play
LEGS_RUN), then Up (she rises, legs LEGS_JUMP), then F (a shot is fired and
the torso plays TORSO_ATTACK). The recorded inputs replayed headless reach
the window run's state digest, and the screenshot shows her where she stands.
Skips where ../shared/md3 (the model files) is absent.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from games.md3demo import CONFIG
from tests.key_script import StepKeyScript
from tests.xvfb_helpers import assert_replays, play_in_window, script_between

pytestmark = [pytest.mark.xvfb, pytest.mark.fresh_process]

SHARED_MD3 = Path(__file__).resolve().parents[2].parent / "shared" / "md3"
WALK_STEPS = 90       # steps the game sees Right down (0.75 s at 120 steps/s: 3.75 units at walk speed 5)
HOP_STEPS = 20        # steps Up is held
FIRE_STEPS = 10       # steps F is held
SIZE = (640, 360)


def test_play_md3demo_with_real_keys(xvfb_display, tmp_path, monkeypatch, capsys):
    if not (SHARED_MD3 / "q3shafe+trepidation").is_dir():
        pytest.skip(f"real MD3 players not available: {SHARED_MD3} is missing (../shared/md3 is not in this checkout)")
    import games.md3demo.__main__ as demo_main
    import popecs.loop.runner as runner
    from popecs.render.md3_animation import TORSO_STATE

    renderers: list = []
    real_make_renderer = runner.make_renderer
    monkeypatch.setattr(runner, "make_renderer", lambda *a, **k: renderers.append(real_make_renderer(*a, **k))
                        or renderers[-1])
    shot, recording = tmp_path / "window.png", tmp_path / "inputs.json"
    seen: dict = {"walk": 0, "run_legs": 0, "facing_right": 0, "max_rise": 0.0, "jump_legs": 0,
                  "attack": 0, "shots_before_fire": None}

    def make(source, game, close):
        world = game.world
        anims = game.md3.entries[0].rig.animations  # the player's (major is the first md3 prefab)
        player = game.player
        row = world.row_of(player)
        seen["start"] = world.columns.pos[row].copy()

        def script(keys):
            keys.down("Right")
            yield keys.seen("right", WALK_STEPS)
            keys.up("Right")
            yield keys.released("right")
            yield keys.steps(30)               # stop (the legs go idle) before the hop
            seen["ground_y"] = float(world.columns.pos[world.row_of(player), 1])
            keys.down("Up")
            yield keys.seen("hop", HOP_STEPS)
            keys.up("Up")
            yield keys.released("hop")
            yield keys.steps(90)               # land
            seen["shots_before_fire"] = world.resources.get("combat", {}).get("shots", 0)
            keys.down("f")
            yield keys.seen("fire", FIRE_STEPS)
            keys.up("f")
            yield keys.released("fire")
            yield keys.steps(10)

        def observe(w, actions):
            r = w.row_of(player)
            cols = w.columns
            legs = anims.names[int(cols.anim_state[r])]
            torso = anims.names[int(cols.column(TORSO_STATE)[r])]
            if "right" in actions:
                seen["walk"] += 1
                seen["run_legs"] += legs == "LEGS_RUN"
                seen["facing_right"] += bool(np.cos(cols.heading[r]) > 0.99)
            if "ground_y" in seen and seen["shots_before_fire"] is None:
                seen["max_rise"] = max(seen["max_rise"], float(cols.pos[r, 1]) - seen["ground_y"])
                seen["jump_legs"] += legs == "LEGS_JUMP"
            if seen["shots_before_fire"] is not None:
                seen["attack"] += torso == "TORSO_ATTACK"

        return StepKeyScript(source, script, on_done=close, observe=observe)

    summary, keys = play_in_window(
        monkeypatch, capsys,
        lambda: demo_main.main(["--size", f"{SIZE[0]}x{SIZE[1]}", "--json", "--screenshot", str(shot),
                                "--record-input", str(recording)]),
        script_between(make), frames=100_000)
    assert keys.done
    # walking right: she moved right, faced right and her legs ran (the first step or two start the run)
    assert summary["player"][0] - seen["start"][0] > 0.6 * 5.0 * WALK_STEPS / 120, "Right did not walk the player"
    assert seen["walk"] >= WALK_STEPS
    assert seen["facing_right"] >= seen["walk"] - 2, "the player did not face the way she walked"
    assert seen["run_legs"] >= seen["walk"] - 2, "the legs did not play LEGS_RUN while walking"
    # the hop: she rose, legs LEGS_JUMP
    assert seen["max_rise"] > 0.5, f"Up did not lift the player (rose {seen['max_rise']:.2f})"
    assert seen["jump_legs"] > 10
    # the gun: a shot, the torso's attack
    assert summary["shots"] > seen["shots_before_fire"], "F fired no shot"
    assert seen["attack"] > 5, "the torso did not play TORSO_ATTACK after the shot"

    assert_replays(CONFIG, recording, "md3demo", summary)

    image = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert image.shape == (SIZE[1], SIZE[0], 3)
    camera = renderers[0].camera
    feet_to_head = camera.world_to_screen(np.array([summary["player"][:2], [summary["player"][0], summary["player"][1]
                                                                          + 0.9]]))
    (x, y), half = feet_to_head[0], 0.9 * abs(feet_to_head[1, 1] - feet_to_head[0, 1])  # 90% of her half height
    box = image[int(y - half):int(y + half), int(x - half / 2):int(x + half / 2)]
    assert box.size, f"the player at pixel ({x:.0f}, {y:.0f}) is outside the window"
    scenery = [np.array(c) * 255 for c in (BACKGROUND, HILLS)]  # what stands behind her
    differs = np.all([np.abs(box - c).sum(axis=2) > 30 for c in scenery], axis=0)
    assert differs.mean() > 0.2, f"the player is not drawn where she stands ({differs.mean():.2f} of her box)"


BACKGROUND, HILLS = (0.16, 0.18, 0.26), (0.22, 0.24, 0.32)  # world.toml's [game] background, [backdrop] hill_color
