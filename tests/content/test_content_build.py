"""Ballworld's content is made by the project: reproducible byte for byte, valid, and wound the Quake way."""
import importlib.util
from pathlib import Path

import numpy as np
import pytest

import popecs.md2 as md2

CONTENT = Path(__file__).resolve().parents[2] / "content"


def build_module():
    spec = importlib.util.spec_from_file_location("build_content", CONTENT / "build_content.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_script_rebuilds_the_committed_files_exactly(tmp_path):
    build = build_module()
    build.main(tmp_path)
    for name in build.FILES:
        assert (tmp_path / name).read_bytes() == (CONTENT / "models" / name).read_bytes(), name


@pytest.mark.parametrize("name", ["hopper.md2", "hoop.md2"])
def test_models_are_closed_and_wound_clockwise_from_outside(name):
    model = md2.load(CONTENT / "models" / name)
    tris = model.triangles.astype(np.int64)
    # every directed edge once: neighbouring triangles agree on their orientation
    edges = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    keys = edges[:, 0] * 100_000 + edges[:, 1]
    assert len(np.unique(keys)) == len(keys)
    # Quake II winding (outward normal = cross(c - a, b - a)): positive enclosed volume in every frame
    for frame in (0, model.num_frames - 1):
        p = model.positions[frame].astype(np.float64)
        a, b, c = p[tris[:, 0]], p[tris[:, 1]], p[tris[:, 2]]
        volume = np.einsum("ij,ij->i", a, np.cross(c, b)).sum() / 6
        assert volume > 0.01, f"{name} frame {frame}: signed volume {volume}"


def test_player_has_the_animations_ballworld_plays():
    model = md2.load(CONTENT / "models" / "hopper.md2")
    assert {"stand", "run", "jump", "pain", "death"} <= set(model.animations)
    skin = md2.load_skin(md2.find_skin(CONTENT / "models" / "hopper.md2", model))
    assert skin.shape == (model.skin_height, model.skin_width, 4)


def test_help_and_bad_arguments_build_nothing(tmp_path):
    import subprocess
    import sys

    repo = CONTENT.parent
    for argv, code in ((["--help"], 0), (["--bogus"], 2)):
        proc = subprocess.run([sys.executable, "-m", "content.build_content", *argv, "--out", str(tmp_path / "m")],
                              cwd=repo, capture_output=True, text=True, timeout=600)
        assert proc.returncode == code, proc.stderr
        assert not (tmp_path / "m").exists()
    proc = subprocess.run([sys.executable, "-m", "content.build_content", "--quiet", "--out", str(tmp_path / "m")],
                          cwd=repo, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    assert sorted(p.name for p in (tmp_path / "m").iterdir()) == sorted(
        ["hopper.md2", "hopper.pcx", "hoop.md2", "hoop.pcx", *build_module().SHEETS])
