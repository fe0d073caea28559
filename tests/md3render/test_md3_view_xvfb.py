"""`popecs md3 view` in a real glfw window under Xvfb: it plays the box player's run and screenshots it."""
from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from popecs.render.md3_shapes import write_box_player
from popecs.render.md3_viewer import BACKGROUND
from tests.md3render.conftest import REPO

pytestmark = pytest.mark.xvfb


def test_md3_viewer_plays_and_screenshots(xvfb_display, tmp_path):
    folder = write_box_player(tmp_path / "boxman")
    shot = tmp_path / "viewer.png"
    proc = subprocess.run([sys.executable, "-m", "popecs", "md3", "view", str(folder), "--weapon",
                           str(folder / "gun.md3"), "--anim", "LEGS_RUN", "--size", "160x120", "--max-frames", "5",
                           "--screenshot", str(shot)], env=dict(os.environ, DISPLAY=xvfb_display),
                          capture_output=True, text=True, timeout=120, cwd=str(REPO))
    assert proc.returncode == 0, proc.stderr
    px = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    player = np.abs(px - np.array(BACKGROUND[:3]) * 255).sum(axis=2) > 30  # the HUD text shows too: most is him
    assert player.sum() > 300
    assert player[:, 40:120].sum() > 0.6 * player.sum(), "the player stands in the middle of the window"
