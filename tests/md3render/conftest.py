"""Fixtures for the MD3 drawing tests: a headless GL context, targets, and the real players in ../shared/md3.

Tests that need the real files call :func:`shared_md3`, which skips (saying why) when ../shared/md3 is
absent (a user's fresh clone); the box player (popecs.render.md3_shapes) needs nothing.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
SHARED_MD3 = REPO.parent / "shared" / "md3"
TREPIDATION = "q3shafe+trepidation/game-media"
MAJOR = f"{TREPIDATION}/pak0-gpl2data/models/players/major"
ZVEEEP = f"{TREPIDATION}/pak1-ccdata/models/players/zveeep"
BFG = f"{TREPIDATION}/pak1-ccdata/models/weapons2/bfg/bfg.md3"
BACKGROUND = (0.0, 0.0, 0.0, 1.0)


def shared_md3(relative: str) -> Path:
    """A path inside ../shared/md3; skip the test when it is absent."""
    path = SHARED_MD3 / relative
    if not path.exists():
        pytest.skip(f"real MD3 test data not available: {path} is missing (../shared/md3 is not in this checkout)")
    return path


@pytest.fixture(scope="session")
def gl_context():
    """One headless moderngl context for the session (skips when EGL is unavailable)."""
    from popecs.render import RenderContextError, create_headless

    try:
        target = create_headless(8, 8)
    except RenderContextError as exc:
        pytest.skip(f"no headless OpenGL: {exc}")
    yield target.ctx
    target.release()


@pytest.fixture
def make_target(gl_context):
    """Factory: a cleared offscreen RenderTarget of (width, height) on the shared context."""
    from popecs.render import RenderTarget

    made = []

    def make(width: int = 256, height: int = 256) -> RenderTarget:
        target = RenderTarget(gl_context, width, height)
        target.clear(BACKGROUND)
        made.append(target)
        return target

    yield make
    for t in made:
        t.release()


def lit_mask(pixels: np.ndarray) -> np.ndarray:
    """Pixels that differ from the black background."""
    return pixels[..., :3].astype(int).sum(axis=2) > 12


def solid(rgb: tuple[int, int, int]) -> np.ndarray:
    """A 2x2 RGBA skin of one colour."""
    return np.full((2, 2, 4), (*rgb, 255), dtype=np.uint8)
