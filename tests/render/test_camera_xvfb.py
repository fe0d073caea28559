"""End to end: zooming Ballworld in with real key presses in a real window keeps the player and the ground in view."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tests.key_script import focus_window

REPO = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.xvfb


def no_balls_config(tmp_path: Path) -> Path:
    """Ballworld with no balls: the player stands in its stand pose however long the machine takes."""
    text = (REPO / "games" / "ballworld" / "world.toml").read_text()
    for old, new in (("max_alive = 8", "max_alive = 0"), ("first_balls = 3", "first_balls = 0")):
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / "world.toml"
    path.write_text(text)
    return path


def test_pressing_plus_many_times_zooms_in_on_the_player_standing_on_the_ground(xvfb_display, tmp_path):
    # No wall-clock bound: the game runs until Escape, which X delivers after the 20 zoom presses (in order),
    # and the last frame is saved. No balls, so the pose does not depend on how long start-up took.
    shot = tmp_path / "zoomed.png"
    game = subprocess.Popen(
        [sys.executable, "-m", "games.ballworld", "--config", str(no_balls_config(tmp_path)), "--size", "800x450",
         "--screenshot", str(shot)],
        cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        focus_window("Ballworld")
        keys = subprocess.run(["xdotool", "key", "--delay", "60"] + ["equal"] * 20 + ["sleep", "1", "key", "Escape"],
                              capture_output=True, text=True, timeout=600)
        assert keys.returncode == 0, keys.stderr
        _out, err = game.communicate(timeout=600)  # a hang guard, not a speed limit
    finally:
        if game.poll() is None:
            game.kill()
    assert game.returncode == 0, err
    image = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    ground = np.array([0.25, 0.55, 0.2]) * 255
    sky = np.array([0.55, 0.78, 0.95]) * 255
    shirt = np.abs(image - np.array([240, 140, 20])).max(axis=2) < 60
    jeans = np.abs(image - np.array([40, 70, 150])).max(axis=2) < 50
    # 1.1 ** 20 = 6.7x closer: the player is big on screen, not off in the sky above it
    assert (shirt | jeans).mean() > 0.01, "the zoomed-in view does not show the player"
    bottom = image[-3:]
    assert (np.abs(bottom - ground).max(axis=2) < 12).mean() > 0.5, "the zoomed-in view lost the ground"
    assert (np.abs(image - sky).max(axis=2) < 12).mean() < 0.9, "the zoomed-in view shows only sky"
