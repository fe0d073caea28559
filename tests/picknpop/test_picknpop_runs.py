"""PickNPop as a user runs it: the command line, the autopilot's mouse, determinism, replay, save/load, drawing."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import games.picknpop as picknpop
from games.picknpop import CONFIG
from games.picknpop import rules as pnp
from games.picknpop.autopilot import autopilot
from popecs.config.game import ConfiguredGame
from popecs.input import ScriptedInput

REPO = Path(__file__).resolve().parents[2]
SUMMARY_KEYS = {"frames", "score", "health", "game_over", "state_digest", "peanuts_popped", "jewels_boxed",
                "jewels_popped", "round_end", "left", "tool"}


def cli(*args: str, timeout: int = 600) -> tuple[int, str, str]:  # a hang guard, not a speed limit
    """Run `python -m games.picknpop ...` with no display; (exit code, stdout, stderr)."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    proc = subprocess.run([sys.executable, "-m", "games.picknpop", *args], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=timeout)
    return proc.returncode, proc.stdout, proc.stderr


def test_the_contract():
    assert picknpop.__doc__ and picknpop.SUMMARY and picknpop.CONTROLS and picknpop.CONFIG.is_file()
    from games.picknpop.__main__ import main
    assert callable(main)


def test_headless_autopilot_scores_the_same_digest_twice_and_replays(tmp_path):
    rec = tmp_path / "pnp.popin"
    args = ("--headless", "--autopilot", "--frames", "600", "--seed", "1", "--json")   # cleared by 7 s
    runs = [cli(*args), cli(*args, "--record-input", str(rec))]
    for code, _, err in runs:
        assert code == 0, err
    a, b = (json.loads(out) for _, out, _ in runs)
    assert set(a) >= SUMMARY_KEYS
    assert a["score"] > 0 and a["state_digest"] == b["state_digest"]
    assert a["score"] == 1000 and a["round_end"] == "cleared"          # the autopilot plays a perfect game
    code, out, err = cli("--replay", str(rec), "--json")                # the recorded mouse, replayed
    assert code == 0, err
    replayed = json.loads(out)
    assert replayed["state_digest"] == a["state_digest"] and replayed["score"] == a["score"]


def test_the_autopilot_plays_with_the_mouse_only():
    game = ConfiguredGame(CONFIG, seed=2)
    samples = []

    def watch(world, step):
        sample = autopilot(world, step)
        samples.append(sample)
        return sample

    game.input.source = ScriptedInput.autopilot(watch)
    game.run_steps(600)
    actions = set().union(*(s.actions for s in samples))
    assert actions == {"mouse_left"}                                   # no keys: buttons ...
    assert all({"mouse_x", "mouse_y", "mouse_in"} <= set(dict(s.axes)) for s in samples)   # ... and the cursor
    assert any(dict(s.axes).get("mouse_wheel", 0.0) for s in samples)  # tools by the wheel
    assert game.status()["peanuts_popped"] > 0 and game.status()["jewels_boxed"] > 0


def test_save_mid_drag_and_load_goes_on_the_same():
    game = ConfiguredGame(CONFIG, seed=1, input_source=ScriptedInput.autopilot(autopilot))
    for _ in range(2000):                                               # until the hand holds a jewel
        game.step()
        if pnp.round_state(game.world)["held"] >= 0:
            break
    assert pnp.round_state(game.world)["held"] >= 0
    data = game.save_bytes()
    game.run_steps(300)
    other = ConfiguredGame(CONFIG, seed=1, input_source=ScriptedInput.autopilot(autopilot))
    other.load_bytes(data)
    other.run_steps(300)
    assert other.summary()["state_digest"] == game.summary()["state_digest"]


@pytest.mark.gl
def test_the_picture_white_while_playing_black_after_the_end(tmp_path):
    from popecs.loop.runner import draw_frame, make_renderer
    from popecs.render import create_headless

    game = ConfiguredGame(CONFIG, seed=1, input_source=ScriptedInput.autopilot(autopilot))
    game.run_steps(240)
    surface = create_headless(320, 180)
    renderer = make_renderer(game, surface)
    try:
        draw_frame(game, renderer, 1.0, None, False)
        pixels = surface.read_pixels()
        assert (pixels[2, 2, :3] == 255).all()                          # the white table's corner
        yellow = (pixels[..., 0] > 230) & (pixels[..., 1] > 190) & (pixels[..., 2] < 140)
        pink = (pixels[..., 0] > 230) & (pixels[..., 1] > 160) & (pixels[..., 1] < 200) & (pixels[..., 2] > 200)
        assert yellow[:, :160].mean() > 0.3 and pink[:, 170:].mean() > 0.1   # the two boxes, left and right
        assert yellow[:, 200:].mean() < 0.02
        game.run_steps(3000)                                             # cleared, then the fade
        assert game.game_over
        draw_frame(game, renderer, 1.0, None, False)
        assert (surface.read_pixels()[2, 2, :3] == 0).all()               # black after the end
    finally:
        renderer.release()
        surface.release()
    assert np.isfinite(game.world.columns.pos).all()
