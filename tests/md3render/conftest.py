"""Fixtures for the MD3 drawing tests: a headless GL context, targets, and the real players in ../shared/md3.

Tests that need the real files call :func:`shared_md3`, which skips (saying why) when ../shared/md3 is
absent (a user's fresh clone); the box player (popecs.render.md3_shapes) needs nothing.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tests.gl_fixtures import BACKGROUND as BACKGROUND  # re-exported: the tests compare pixels with it
from tests.gl_fixtures import gl_context as gl_context  # the fixture, for this folder
from tests.gl_fixtures import make_target_fixture

REPO = Path(__file__).resolve().parents[2]
SHARED_MD3 = REPO.parent / "shared" / "md3"
TREPIDATION = "q3shafe+trepidation/game-media"
MAJOR = f"{TREPIDATION}/pak0-gpl2data/models/players/major"
ZVEEEP = f"{TREPIDATION}/pak1-ccdata/models/players/zveeep"
BFG = f"{TREPIDATION}/pak1-ccdata/models/weapons2/bfg/bfg.md3"


def shared_md3(relative: str) -> Path:
    """A path inside ../shared/md3; skip the test when it is absent."""
    path = SHARED_MD3 / relative
    if not path.exists():
        pytest.skip(f"real MD3 test data not available: {path} is missing (../shared/md3 is not in this checkout)")
    return path


make_target = make_target_fixture(256, 256)


def lit_mask(pixels: np.ndarray) -> np.ndarray:
    """Pixels that differ from the black background."""
    return pixels[..., :3].astype(int).sum(axis=2) > 12


def solid(rgb: tuple[int, int, int]) -> np.ndarray:
    """A 2x2 RGBA skin of one colour."""
    return np.full((2, 2, 4), (*rgb, 255), dtype=np.uint8)
