"""End to end: Spacewar in a real glfw window under Xvfb, played with real keys and a real mouse (xdotool).

The game runs through its own command line (``games.spacewar`` main, with
``--record-input``). The script is paced by the game's steps, not by sleeps
(tests/key_script.py): Left is held until the game has seen it for
TURN_STEPS steps (the ship turns), Up for THRUST_STEPS (it moves), Space
for FIRE_STEPS (it shoots); then the pointer goes to a world point and the
left button is held there for CLICK_STEPS (the ship turns to face the
cursor and fires). Replaying the recorded inputs headless reproduces the
window's final state bit for bit.
"""
import math
import subprocess

import numpy as np
import pytest

from games.spacewar import CONFIG
from tests.key_script import StepKeyScript, xdotool
from tests.xvfb_helpers import assert_replays, play_in_window

pytestmark = [pytest.mark.xvfb, pytest.mark.fresh_process]

TURN_STEPS, THRUST_STEPS, FIRE_STEPS, CLICK_STEPS = 60, 40, 30, 30
TARGET = (-5.0, 3.0)      # the world point the pointer goes to



def test_play_with_real_keys_and_a_mouse_click(xvfb_display, tmp_path, monkeypatch, capsys):
    import games.spacewar.__main__ as spacewar_main
    from popecs.input import GlfwMouse, InputState

    recording = tmp_path / "inputs.json"
    seen: dict = {"headings": {}, "aims": []}

    def drive(game, surface):
        recorder = game.input.source
        player = game.player
        mouse = next(s for s in recorder.source.sources if isinstance(s, GlfwMouse))
        window = xdotool("search", "--sync", "--name", game.config.game["title"]).split()[0]
        seen["start"] = tuple(game.world.body(player).position)

        def script(keys):
            seen["stage"] = "turn"
            keys.down("Left")
            yield keys.seen("left", TURN_STEPS)
            keys.up("Left")
            yield keys.released("left")
            seen["stage"] = "thrust"
            keys.down("Up")
            yield keys.seen("up", THRUST_STEPS)
            keys.up("Up")
            yield keys.released("up")
            seen["stage"] = "fire"
            keys.down("space")
            yield keys.seen("fire", FIRE_STEPS)
            keys.up("space")
            yield keys.released("fire")
            seen["shots_before_click"] = int(game.world.resources["combat"]["shots"])
            seen["stage"] = "click"
            px, py = mouse.camera.world_to_screen(TARGET)
            xdotool("mousemove", "--window", window, str(int(px)), str(int(py)))
            yield lambda: InputState.of(game.world).mouse is not None
            xdotool("mousedown", "1")
            yield keys.seen("mouse_left", CLICK_STEPS)
            xdotool("mouseup", "1")
            yield keys.released("mouse_left")
            seen["stage"] = "end"
            yield keys.steps(10)

        def observe(world, actions):
            row = world.row_of(player)
            heading = float(world.columns.heading[row])
            seen["headings"].setdefault(seen.get("stage", "start"), []).append(heading)
            state = InputState.of(world)
            if "mouse_left" in actions and state.mouse is not None:
                d = np.asarray(state.mouse) - world.columns.pos[row]
                seen["aims"].append((heading, math.atan2(d[1], d[0])))

        recorder.source = StepKeyScript(recorder.source, script, on_done=surface.close, observe=observe)
        return recorder.source

    summary, keys = play_in_window(
        monkeypatch, capsys,
        lambda: spacewar_main.main(["--size", "640x360", "--json", "--mute", "--record-input", str(recording)]),
        drive, frames=100_000,
        after=lambda: subprocess.run(["xdotool", "mouseup", "1"], capture_output=True, timeout=120))
    assert keys.done

    turned = seen["headings"]["turn"]
    assert abs(turned[-1] - turned[0]) > 0.5, "holding Left did not turn the ship"
    assert np.hypot(*(np.array(summary["player"]) - seen["start"])) > 0.3 or summary["game_over"], \
        "thrusting did not move the ship"
    assert seen["shots_before_click"] >= FIRE_STEPS // 8 - 1   # Space fired (one shot each 0.06 s)
    assert summary["shots"] > seen["shots_before_click"], "the click did not fire"
    # while the button was held the ship faced the cursor (after its first step: the aim follows the sample)
    late = seen["aims"][2:]
    assert late and all(abs((h - want + math.pi) % (2 * math.pi) - math.pi) < 0.15 for h, want in late), late[:5]

    assert_replays(CONFIG, recording, "spacewar", summary)
