"""Shared inputs for the md2 tests: small built models and the real models' folder."""
from __future__ import annotations

from pathlib import Path

import pytest

from popecs.md2 import MD2Model, build_model
from popecs.md2.shapes import torus

#: ../shared/md2/models beside the repository (absent in a user's fresh clone).
REAL_MODELS = Path(__file__).resolve().parents[2].parent / "shared" / "md2" / "models"


def real_path(name: str) -> Path:
    """The path of a real test file, skipping the test when the shared folder is absent."""
    path = REAL_MODELS / name
    if not path.is_file():
        pytest.skip(f"real MD2 test data not available: {path} is missing (../shared/md2 is not in this checkout)")
    return path


def small_model(segments: int = 8, sides: int = 4, stand: int = 3, run: int = 2,
                skins: tuple[str, ...] = ("models/ball/skin.pcx",)) -> MD2Model:
    """A built torus with ``stand`` + ``run`` frames: known mesh, known frames."""
    mesh = torus(segments, sides, skin_width=64, skin_height=32)
    frames = {"stand": mesh.frames(stand), "run": mesh.frames(run, major=1.5)}
    return build_model(frames, mesh.triangles, mesh.texcoords_px, mesh.triangle_texcoords,
                       skin_width=mesh.skin_width, skin_height=mesh.skin_height, skins=skins)
