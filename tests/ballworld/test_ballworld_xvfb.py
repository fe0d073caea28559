"""End to end: Ballworld in a real glfw window under Xvfb, played with real key presses from xdotool."""
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

REPO = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.xvfb


def test_play_a_few_seconds_with_real_keys(xvfb_display, tmp_path):
    shot = tmp_path / "window.png"
    game = subprocess.Popen(
        [sys.executable, "-m", "games.ballworld", "--seconds", "7", "--size", "960x540", "--json",
         "--screenshot", str(shot)],
        cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        found = subprocess.run(["xdotool", "search", "--sync", "--name", "Ballworld", "windowfocus", "--sync"],
                               capture_output=True, text=True, timeout=30)
        assert found.returncode == 0, f"no Ballworld window: {found.stderr} {game.poll()}"
        time.sleep(0.5)
        keys = subprocess.run(["xdotool", "keydown", "Right", "sleep", "1.5", "key", "--delay", "120", "Up",
                               "sleep", "0.6", "key", "Up", "sleep", "1.2", "keyup", "Right"],
                              capture_output=True, text=True, timeout=30)
        assert keys.returncode == 0, keys.stderr
        out, err = game.communicate(timeout=60)
    finally:
        if game.poll() is None:
            game.kill()
    assert game.returncode == 0, err
    summary = json.loads(out)
    start_x = 2.0
    # real time, real balls: the player may get bumped (even to game over), but it walked right
    assert summary["player"][0] > start_x + 3.0, f"the player did not walk right: {summary['player']}"
    assert summary["frames"] > 30
    image = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert image.shape == (540, 960, 3)
    sky = np.array([0.55, 0.78, 0.95]) * 255
    drawn = np.abs(image - sky).max(axis=2) > 30
    assert drawn.mean() > 0.005, "the window shows nothing but sky"
    shirt = (np.abs(image - np.array([240, 140, 20])).max(axis=2) < 60).sum()
    assert shirt > 5, "the player is not in the window"
