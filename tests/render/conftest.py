"""Shared fixtures for the render and camera tests: one EGL context, render targets, Xvfb.

GL tests are marked ``gl`` and skip, saying why, when no EGL context can be
made; the window tests are marked ``xvfb`` and use the suite's ``xvfb_display``
fixture (tests/conftest.py: a private Xvfb, skipping when it is not installed).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
SHARED = REPO.parent / "shared"
SHARED_MODELS = SHARED / "md2" / "models"
BACKGROUND = (0.0, 0.0, 0.0, 1.0)


def shared_model(name: str) -> Path:
    """Path of a reference model in ../shared/md2/models; skip the test when it is absent."""
    path = SHARED_MODELS / name
    if not path.exists():
        pytest.skip(f"reference model {path} is absent (../shared is not part of a fresh clone)")
    return path


@pytest.fixture(scope="session")
def gl_context():
    """One headless moderngl context for the whole session (skips when EGL is unavailable)."""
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

    def make(width: int = 320, height: int = 180) -> RenderTarget:
        target = RenderTarget(gl_context, width, height)
        target.clear(BACKGROUND)
        made.append(target)
        return target

    yield make
    for t in made:
        t.release()


def red_mask(pixels: np.ndarray) -> np.ndarray:
    """Pixels that are clearly red (r high, g and b low)."""
    p = pixels.astype(int)
    return (p[..., 0] > 100) & (p[..., 1] < p[..., 0] * 0.4) & (p[..., 2] < p[..., 0] * 0.4)


def lit_mask(pixels: np.ndarray) -> np.ndarray:
    """Pixels that differ from the black background."""
    return pixels[..., :3].astype(int).sum(axis=2) > 12

# xvfb_display: the suite-wide fixture in tests/conftest.py
