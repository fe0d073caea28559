"""Shared inputs for the md3 tests: small built models, and the real files of ../shared/md3 with its README's facts."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from popecs.md3 import MD3Model, MD3Surface, encode_normals

#: ../shared/md3 beside the repository (absent in a user's fresh clone).
SHARED = Path(__file__).resolve().parents[2].parent / "shared" / "md3"
TREPIDATION = "q3shafe+trepidation/game-media"
#: The complete players of ../shared/md3 (lower, upper, head, animation.cfg, skins).
PLAYERS = {
    "major": f"{TREPIDATION}/pak0-gpl2data/models/players/major",
    "zveeep": f"{TREPIDATION}/pak1-ccdata/models/players/zveeep",
    "beret": f"{TREPIDATION}/pak0-gpl2data/models/players/beret",
}
RAPH = "Turtle-Arena+turtle-arena-data/models/players/raph"
BFG = f"{TREPIDATION}/pak1-ccdata/models/weapons2/bfg/bfg.md3"


def require_shared() -> Path:
    """The ../shared/md3 folder, skipping the test when it is absent."""
    if not (SHARED / "README.md").is_file():
        pytest.skip(f"real MD3 test data not available: {SHARED} is missing (../shared/md3 is not in this checkout)")
    return SHARED


def real_path(relative: str) -> Path:
    """The path of a real test file or folder, skipping the test when the shared folder is absent."""
    path = require_shared() / relative
    assert path.exists(), f"{path} is listed in the tests but not in ../shared/md3"
    return path


def real_files() -> list[str]:
    """Every .md3 under ../shared/md3, relative to it (empty when the folder is absent)."""
    if not SHARED.is_dir():
        return []
    return sorted(p.relative_to(SHARED).as_posix() for p in SHARED.rglob("*.md3"))


def file_params() -> list[object]:
    """:func:`real_files` for ``pytest.mark.parametrize``: one skipped case, saying why, when there are none."""
    files = real_files()
    if files:
        return list(files)
    return [pytest.param("", marks=pytest.mark.skip(
        reason=f"real MD3 test data not available: {SHARED} is missing (../shared/md3 is not in this checkout)"))]


def readme_files() -> dict[str, dict[str, object]]:
    """The README's per-file figures: frames, surfaces, tags, tag names and each surface's row, by relative path."""
    text = (require_shared() / "README.md").read_text()
    out: dict[str, dict[str, object]] = {}
    for block in re.split(r"^#### ", text, flags=re.M)[1:]:
        path = re.match(r"`([^`]+)`", block)
        counts = re.search(r"frames \*\*(\d+)\*\*, surfaces \*\*(\d+)\*\*, tags \*\*(\d+)\*\* (\[[^\]]*\])", block)
        if not path or not counts:
            continue
        rows = re.findall(r"^\| `([^`]+)` \| (\d+) \| (\d+) \| (\d+) \| (.*?) \|", block, flags=re.M)
        out[path.group(1)] = {
            "frames": int(counts.group(1)), "surfaces": int(counts.group(2)), "tags": int(counts.group(3)),
            "tag_names": re.findall(r"'([^']*)'", counts.group(4)),
            "rows": [(name, int(f), int(v), int(t), re.findall(r"`([^`]*)` \((\d+)\)", shaders))
                     for name, f, v, t, shaders in rows],
        }
    return out


def small_model(frames: int = 3, tags: int = 2, verts: int = 6, name: str = "models/test/small.md3") -> MD3Model:
    """A built model: two surfaces (an octahedron-ish fan and an empty one), ``tags`` rotating tags."""
    rng = np.random.default_rng(7)
    base = rng.integers(-2000, 2000, size=(verts, 3)).astype(np.float32) / 64
    positions = np.stack([base + np.float32(f) for f in range(frames)]).astype(np.float32)
    tris = np.array([[0, i, i + 1] for i in range(1, verts - 1)], np.int32)
    normals = rng.normal(size=(frames, verts, 3))
    surface = MD3Surface(name="body", shaders=["models/test/body", "models/test/body_alt"], triangles=tris,
                         texcoords=rng.random((verts, 2)).astype(np.float32), positions=positions,
                         normal_codes=encode_normals(normals))
    empty = MD3Surface(name="empty", shaders=["models/test/none"], triangles=np.zeros((0, 3), np.int32),
                       texcoords=np.zeros((0, 2), np.float32), positions=np.zeros((frames, 0, 3), np.float32),
                       normal_codes=np.zeros((frames, 0), np.uint16))
    angles = np.linspace(0, 1, frames)[:, None] * np.arange(1, tags + 1)[None, :]
    axes = np.zeros((frames, tags, 3, 3), np.float32)
    axes[..., 0, 0] = np.cos(angles)
    axes[..., 0, 1] = np.sin(angles)
    axes[..., 1, 0] = -np.sin(angles)
    axes[..., 1, 1] = np.cos(angles)
    axes[..., 2, 2] = 1
    lo, hi = positions.min(axis=1), positions.max(axis=1)
    return MD3Model(
        frame_names=[f"frame{f}" for f in range(frames)], frame_bounds=np.stack([lo, hi], axis=1),
        frame_origins=np.zeros((frames, 3), np.float32),
        frame_radii=np.linalg.norm(np.maximum(-lo, hi), axis=1).astype(np.float32),
        tag_names=[f"tag_{k}" for k in range(tags)],
        tag_origins=np.arange(frames * tags * 3, dtype=np.float32).reshape(frames, tags, 3),
        tag_axes=axes, surfaces=[surface, empty], name=name)
