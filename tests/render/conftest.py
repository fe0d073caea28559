"""Shared fixtures for the render and camera tests: one EGL context, render targets, Xvfb.

GL tests are marked ``gl`` and skip, saying why, when no EGL context can be
made; the window tests are marked ``xvfb`` and use the suite's ``xvfb_display``
fixture (tests/conftest.py: a private Xvfb, skipping when it is not installed).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tests.gl_fixtures import BACKGROUND as BACKGROUND  # re-exported: the tests compare pixels with it
from tests.gl_fixtures import gl_context as gl_context  # the fixture, for this folder
from tests.gl_fixtures import make_target_fixture

REPO = Path(__file__).resolve().parents[2]
SHARED = REPO.parent / "shared"
SHARED_MODELS = SHARED / "md2" / "models"


def shared_model(name: str) -> Path:
    """Path of a reference model in ../shared/md2/models; skip the test when it is absent."""
    path = SHARED_MODELS / name
    if not path.exists():
        pytest.skip(f"reference model {path} is absent (../shared is not part of a fresh clone)")
    return path


make_target = make_target_fixture(320, 180)


def red_mask(pixels: np.ndarray) -> np.ndarray:
    """Pixels that are clearly red (r high, g and b low)."""
    p = pixels.astype(int)
    return (p[..., 0] > 100) & (p[..., 1] < p[..., 0] * 0.4) & (p[..., 2] < p[..., 0] * 0.4)


def lit_mask(pixels: np.ndarray) -> np.ndarray:
    """Pixels that differ from the black background."""
    return pixels[..., :3].astype(int).sum(axis=2) > 12

# xvfb_display: the suite-wide fixture in tests/conftest.py
