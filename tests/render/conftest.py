"""Shared fixtures for the render and camera tests: one EGL context, render targets, Xvfb.

GL tests are marked ``gl`` and skip, saying why, when no EGL context can be
made; the window test is marked ``xvfb`` and starts its own Xvfb when DISPLAY
is unset (skipping when Xvfb is not installed).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import time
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


@pytest.fixture(scope="session")
def xvfb_display():
    """A DISPLAY to open windows on: the existing one, or an Xvfb started for the session."""
    if os.environ.get("DISPLAY"):
        yield os.environ["DISPLAY"]
        return
    exe = shutil.which("Xvfb")
    if exe is None:
        pytest.skip("Xvfb is not installed (Debian package xvfb) and DISPLAY is unset")
    number = next(n for n in range(90, 200) if not Path(f"/tmp/.X{n}-lock").exists()
                  and not Path(f"/tmp/.X11-unix/X{n}").exists())
    proc = subprocess.Popen([exe, f":{number}", "-screen", "0", "1280x720x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    socket = Path(f"/tmp/.X11-unix/X{number}")
    deadline = time.monotonic() + 10
    while not socket.exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    if not socket.exists():
        proc.kill()
        pytest.skip(f"Xvfb :{number} did not start")
    os.environ["DISPLAY"] = f":{number}"
    try:
        yield f":{number}"
    finally:
        del os.environ["DISPLAY"]
        proc.terminate()
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
