"""End to end: Ballworld in a real glfw window under Xvfb, played with real key presses from xdotool.

The game runs through its own command line (``games.ballworld`` main, with
``--record-input``) in a process of its own. The keys are paced by the
game's steps, not by sleeps (tests/key_script.py): Right is held until the
game has seen it for WALK_STEPS steps, Up for a whole hop, so what is
asserted holds at any frame rate: the player walked exactly as far as the
steps it saw Right allow, the hop rose, and replaying the recorded inputs
headless reproduces the window's final state bit for bit.
"""
import numpy as np
import pytest
from PIL import Image

from games.ballworld import CONFIG
from tests.key_script import StepKeyScript
from tests.xvfb_helpers import assert_replays, play_in_window

pytestmark = [pytest.mark.xvfb, pytest.mark.fresh_process]

WALK_STEPS = 240      # steps the game sees Right down (2 s of game time at 120 steps/s)
HOP_AT = 60           # after this many steps of Right, Up is pressed
HOP_STEPS = 30        # steps Up is held: longer than the hopper's whole thrust (0.2 s = 24 steps)
STAND_STEPS = 30      # steps with no key at the end
WALK_SPEED = 6.0      # the player's hopper walk_speed in world.toml
DT = 1.0 / 120.0


def script(keys):
    keys.down("Right")
    yield keys.seen("right", HOP_AT)
    keys.down("Up")
    yield keys.seen("hop", HOP_STEPS)
    keys.up("Up")
    yield keys.released("hop")
    yield keys.seen("right", WALK_STEPS)
    keys.up("Right")
    yield keys.released("right")
    yield keys.steps(STAND_STEPS)


def test_play_with_real_keys_paced_by_steps(xvfb_display, tmp_path, monkeypatch, capsys):
    import games.ballworld.__main__ as ballworld_main

    shot, recording = tmp_path / "window.png", tmp_path / "inputs.json"
    seen: dict = {"walking": 0, "max_y": -np.inf}

    def drive(game, surface):
        """The key script between the keyboard and the input recorder."""
        recorder = game.input.source
        player = game.player
        seen["start"] = tuple(game.world.body(player).position)

        def observe(world, actions):
            body = world.body(player)
            seen["max_y"] = max(seen["max_y"], body.position.y)
            if "right" in actions and "left" not in actions and not game.game_over:
                seen["walking"] += 1  # steps this sample makes the player walk right

        recorder.source = StepKeyScript(recorder.source, script, on_done=surface.close, observe=observe)
        return recorder.source

    summary, keys = play_in_window(
        monkeypatch, capsys, lambda: ballworld_main.main(["--size", "960x540", "--json", "--screenshot", str(shot),
                                                          "--record-input", str(recording)]),
        drive, frames=100_000)
    assert keys.done

    # what the game saw: Right for WALK_STEPS steps (a few more while the release travels), a whole hop
    assert WALK_STEPS <= keys.counts["right"] < WALK_STEPS + 120
    assert keys.counts["hop"] >= HOP_STEPS
    start = seen["start"]
    end = summary["player"]
    # the player walks WALK_SPEED * dt per step it sees Right (balls only bump it: it is not solid)
    walked = WALK_SPEED * DT * seen["walking"]
    assert seen["walking"] >= WALK_STEPS or summary["game_over"], seen
    assert end[0] - start[0] == pytest.approx(walked, abs=2 * WALK_SPEED * DT), \
        f"the player went from {start} to {end}; {seen['walking']} steps of Right walk {walked:.2f}"
    assert end[0] - start[0] > 3.0 or summary["game_over"], "the player did not walk right"
    assert seen["max_y"] > start[1] + 1.0, f"holding Up for a whole hop rose only to y = {seen['max_y']:.2f}"
    # every frame does at most max_frame (0.25 s = 30 steps) of game time
    assert summary["steps"] >= WALK_STEPS + STAND_STEPS
    assert summary["frames"] >= summary["steps"] / 30

    # the recorded inputs, replayed headless, end in the very state the window run ended in
    again = assert_replays(CONFIG, recording, "ballworld", summary).summary()
    assert again["player"] == end and again["score"] == summary["score"]

    # the picture: sky, scenery and the orange-shirted player
    image = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert image.shape == (540, 960, 3)
    sky = np.array([0.55, 0.78, 0.95]) * 255
    drawn = np.abs(image - sky).max(axis=2) > 30
    assert drawn.mean() > 0.005, "the window shows nothing but sky"
    shirt = (np.abs(image - np.array([240, 140, 20])).max(axis=2) < 60).sum()
    assert shirt > 5, "the player is not in the window"
