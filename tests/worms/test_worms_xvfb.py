"""End to end: Worms in a real glfw window under Xvfb, played with real keys and the real mouse (xdotool).

The game runs through its own command line (``games.worms`` main, with
``--record-input``). The script is paced by the game's steps, not by sleeps
(tests/key_script.py): Right is held until the game has seen it for
WALK_STEPS steps, then Space fires, then the pointer is moved over the
window and the left button held (``fire`` is bound to it). The player
walked right, both kinds of firing fired shots, and the recorded inputs
replayed headless reproduce the window run's state digest.
"""
import numpy as np
import pytest
from PIL import Image

from games.worms import CONFIG
from tests.key_script import StepKeyScript, xdotool
from tests.xvfb_helpers import assert_replays, play_in_window

pytestmark = [pytest.mark.xvfb, pytest.mark.fresh_process]

WALK_STEPS = 90       # steps the game sees Right down (0.75 s at 120 steps/s)
FIRE_STEPS = 30       # steps Space is held
CLICK_STEPS = 30      # steps the left mouse button is held


def test_play_worms_with_real_keys_and_mouse(xvfb_display, tmp_path, monkeypatch, capsys):
    import games.worms.__main__ as worms_main

    shot, recording = tmp_path / "window.png", tmp_path / "inputs.json"
    seen: dict = {"walking": 0}

    def drive(game, surface):
        recorder = game.input.source
        seen["start"] = tuple(game.world.body(game.player).position)

        def script(keys):
            keys.down("Right")
            yield keys.seen("right", WALK_STEPS)
            keys.up("Right")
            yield keys.released("right")
            keys.down("space")
            yield keys.seen("fire", FIRE_STEPS)
            keys.up("space")
            yield keys.released("fire")
            seen["shots_by_key"] = game.world.resources.get("combat", {}).get("shots", 0)
            window = xdotool("search", "--name", game.config.game["title"]).split()[0]
            keys._xdotool("mousemove", "--window", window, "100", "100")
            yield keys.steps(5)
            keys._xdotool("mousedown", "1")
            yield keys.seen("mouse_left", CLICK_STEPS)
            keys._xdotool("mouseup", "1")
            yield keys.released("mouse_left")
            yield keys.steps(10)

        def observe(world, actions):
            if "right" in actions:
                seen["walking"] += 1

        recorder.source = StepKeyScript(recorder.source, script, on_done=surface.close, observe=observe)
        return recorder.source

    summary, keys = play_in_window(
        monkeypatch, capsys, lambda: worms_main.main(["--size", "800x480", "--json", "--screenshot", str(shot),
                                                      "--record-input", str(recording)]),
        drive, frames=100_000)
    assert keys.done
    assert keys.counts["right"] >= WALK_STEPS and keys.counts["fire"] >= FIRE_STEPS + CLICK_STEPS
    assert summary["player"][0] - seen["start"][0] > 0.5 * 7.5 * WALK_STEPS / 120, "Right did not move the player"
    assert seen["shots_by_key"] >= 2, "Space fired no shots"
    assert summary["shots"] > seen["shots_by_key"], "the left mouse button fired no shots"

    assert_replays(CONFIG, recording, "worms", summary)

    image = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert image.shape == (480, 800, 3)
    green = (image[..., 1] > 150) & (image[..., 0] < 150) & (image[..., 2] < 150)
    yellow = (image[..., 0] > 200) & (image[..., 1] > 160) & (image[..., 2] < 100)
    assert green.sum() > 20, "no worm segments in the window"
    assert yellow.sum() > 20, "no faces in the window"

