"""The real models in ../shared/md2/models: known facts, quirks, skins and the info tool."""
from __future__ import annotations

import json

import numpy as np
import pytest

from md2_testdata import real_path
from popecs.cli import main as popecs_main
from popecs.md2 import MD2Error, find_skin, load, load_skin, save
from popecs.md2.reader import read_header

MODELS = ["irrlicht_sydney.md2", "irrlicht_faerie.md2", "q2_ghost_ernie.md2", "q2_cero_tris.md2",
          "q2_abm_w_bfg.md2"]


def test_sydney():
    m = load(real_path("irrlicht_sydney.md2"))
    assert m.skins == []
    assert m.num_frames == 198 and m.frame_names[0] == "stand1" and m.frame_names[-1] == "death20"
    assert m.positions.shape == (198, 342, 3) and m.texcoords.shape == (456, 2) and m.triangles.shape == (679, 3)
    assert m.animations["stand"] == (0, 39) and m.animations["run"] == (40, 45)
    assert m.animations["death"] == (178, 197)
    assert (m.skin_width, m.skin_height) == (308, 193)


def test_faerie():
    m = load(real_path("irrlicht_faerie.md2"))
    assert m.skins == [] and m.num_frames == 198
    assert m.frame_names[0] == "stand01" and m.frame_names[-1] == "death308"
    assert len(m.texcoords) > m.num_vertices
    assert m.animations["death"] == (178, 197)
    parts = (m.animations["death1"], m.animations["death2"], m.animations["death3"])
    assert parts == ((178, 183), (184, 189), (190, 197))
    assert m.animations["pain1"] == (54, 57)


def test_ghost_ernie_empty_slots_and_skinref():
    path = real_path("q2_ghost_ernie.md2")
    assert read_header(path.read_bytes())["num_skins"] == 4
    m = load(path)
    assert m.skins == ["players/ghost/ernie.pcx"]
    assert m.num_frames == 199 and m.frame_names[198] == "skinref"
    assert m.animations["skinref"] == (198, 198)


def test_cero_trailing_bytes():
    path = real_path("q2_cero_tris.md2")
    data = path.read_bytes()
    assert len(data) - read_header(data)["ofs_end"] == 131
    m = load(data)
    assert all(c.kind == "fan" for c in m.glcmds)  # a fan-only model
    assert m.num_frames == 198


def test_abm_weapon():
    m = load(real_path("q2_abm_w_bfg.md2"))
    assert m.triangles.shape == (1, 3) and m.num_vertices == 3 and m.num_frames == 173
    assert m.skins == ["players/male/weapon.pcx"]
    assert "death" not in m.animations and m.animations["stand"] == (0, 39)


@pytest.mark.parametrize("name", MODELS)
def test_real_model_arrays_are_sane(name):
    m = load(real_path(name))
    assert m.positions.dtype == np.float32 and np.isfinite(m.positions).all()
    assert np.allclose(np.linalg.norm(m.normals, axis=2), 1, atol=1e-3)
    assert m.triangles.max() < m.num_vertices and m.triangle_texcoords.max() < len(m.texcoords)
    assert m.texcoords.min() >= -0.01 and m.texcoords.max() <= 1.01
    lo, hi = m.bounding_box()
    assert np.all(lo < hi) and 0 < m.mean_radius() < np.linalg.norm(hi - lo)
    mesh = m.unwelded()
    assert mesh.indices.max() < mesh.positions.shape[1]


@pytest.mark.parametrize("name", MODELS)
def test_real_model_round_trips(name):
    m = load(real_path(name))
    back = load(save(m))
    for field in ("positions", "normal_indices", "texcoords", "triangles", "triangle_texcoords"):
        assert np.array_equal(getattr(m, field), getattr(back, field)), field
    assert back.frame_names == m.frame_names and back.skins == m.skins
    rebuilt = load(save(m, rebuild_glcmds=True))
    assert sum(len(c.indices) - 2 for c in rebuilt.glcmds) == len(m.triangles)


@pytest.mark.parametrize("name", ["irrlicht_sydney.md2", "irrlicht_faerie.md2"])
def test_clean_files_save_byte_identical(name):
    data = real_path(name).read_bytes()
    assert save(load(data)) == data


@pytest.mark.parametrize("model, skin, size", [
    ("irrlicht_sydney.md2", "irrlicht_sydney.bmp", (193, 308)),
    ("irrlicht_faerie.md2", "irrlicht_faerie2.bmp", (193, 220)),
    ("q2_ghost_ernie.md2", "q2_ghost_ernie.pcx", (256, 256)),
    ("q2_cero_tris.md2", "q2_cero_tris.pcx", (255, 256)),
    ("q2_abm_w_bfg.md2", "q2_abm_WEAPON.pcx", (200, 320)),
])
def test_find_and_load_skins(model, skin, size):
    path = real_path(model)
    found = find_skin(path, load(path))
    assert found is not None and found.name == skin
    rgba = load_skin(found)
    assert rgba.shape == (*size, 4) and rgba.dtype == np.uint8
    assert np.all(rgba[..., 3] == 255)
    assert len(np.unique(rgba.reshape(-1, 4), axis=0)) >= 5  # a picture, not a blank


def test_find_skin_by_stale_basename(tmp_path):
    src = real_path("q2_abm_w_bfg.md2")
    (tmp_path / "w_bfg.md2").write_bytes(src.read_bytes())
    (tmp_path / "WEAPON.PCX").write_bytes(real_path("q2_abm_WEAPON.pcx").read_bytes())
    (tmp_path / "other.pcx").write_bytes(b"x")
    (tmp_path / "more.png").write_bytes(b"x")
    model = load(tmp_path / "w_bfg.md2")
    assert find_skin(tmp_path / "w_bfg.md2", model) == tmp_path / "WEAPON.PCX"
    (tmp_path / "WEAPON.PCX").unlink()
    assert find_skin(tmp_path / "w_bfg.md2", model) is None  # neither other image matches
    (tmp_path / "more.png").unlink()
    assert find_skin(tmp_path / "w_bfg.md2", model) is None  # the only image there is still not its skin


def test_broken_skin_names_the_file(tmp_path):
    bad = tmp_path / "broken.pcx"
    bad.write_bytes(real_path("q2_cero_tris.pcx").read_bytes()[:200])
    with pytest.raises(MD2Error, match=r"broken\.pcx"):
        load_skin(bad)
    with pytest.raises(MD2Error, match=r"missing\.bmp"):
        load_skin(tmp_path / "missing.bmp")


def test_info_text(capsys):
    path = real_path("q2_cero_tris.md2")
    assert popecs_main(["md2", "info", str(path)]) == 0
    out = capsys.readouterr().out
    for text in ("num_frames", "198", "131 after ofs_end", "stand", "0-39", "bounding box"):
        assert text in out


def test_info_json(capsys):
    path = real_path("irrlicht_sydney.md2")
    assert popecs_main(["md2", "info", str(path), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["header"]["num_xyz"] == 342 and info["frames"] == 198
    assert info["animations"]["run"]["first"] == 40 and info["animations"]["run"]["fps"] == 10
    assert len(info["bounding_box"]["min"]) == 3


def test_info_on_a_bad_file(tmp_path, capsys):
    bad = tmp_path / "bad.md2"
    bad.write_bytes(b"IDP2" + b"\0" * 80)
    assert popecs_main(["md2", "info", str(bad)]) == 2
    captured = capsys.readouterr()
    assert "version" in captured.err and "Traceback" not in captured.err
