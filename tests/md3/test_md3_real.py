"""The real files of ../shared/md3: each loads (with the warnings its oddities call for), agrees with the
README's figures, has sane geometry, and round-trips (byte for byte where the file is canonical)."""
from __future__ import annotations

import numpy as np
import pytest

from md3_testdata import SHARED, file_params, readme_files, real_files, real_path, require_shared
from popecs.md3 import load, save
from popecs.md3.reader import read_header

FILES = real_files()
NEEDS_FILES = pytest.mark.skipif(not FILES, reason=f"real MD3 test data not available: {SHARED} is missing")

#: The oddity each file's warnings must mention (README "Oddities found"); every other file loads silently.
EXPECTED_WARNINGS = {
    "GrangerHub+aaa-assets/models/weapons/portalgun/portalgun.md3": ["tag axes are not orthonormal"],
    "InterstellarOasis+res-tremulous_src.dpkdir/models/tremulous/weapons/level3upg/missile.md3":
        ["1 byte(s) after ofs_eof (1812)"],
    "UnvanquishedAssets+map-vega_src.dpkdir/models/mapobjects/vega/pump/pump.md3":
        ["8400 bytes at 1508..9908 that no offset describes"],
    "q3shafe+trepidation/game-media/pak0-gpl2data/models/flags/r_flag.md3": ["('Sphere') at 428: 0 vertices"],
    "q3shafe+trepidation/game-media/pak0-gpl2data/models/misc/telep.md3": ["('Tube') at 1748: 0 vertices"],
    "q3shafe+trepidation/game-media/pak0-gpl2data/models/players/beret/lower.md3": ["axis lengths 3.07..3.07"],
    "q3shafe+trepidation/game-media/pak0-gpl2data/models/players/beret/upper.md3": ["axis lengths 1.1..1.32"],
    "q3shafe+trepidation/game-media/pak1-ccdata/models/weapons2/bfg/bfg.md3": ["flags 1 and num_skins 2"],
}

#: Files that do not save to the same bytes, and why (everything they hold still round-trips exactly).
NOT_CANONICAL = {
    "GrangerHub+aaa-assets/models/weapons/portalgun/portalgun.md3": "bytes after the NUL of names",
    "Turtle-Arena+turtle-arena-data/models/players/raph/head.md3": "bytes after the NUL of frame names",
    "Turtle-Arena+turtle-arena-data/models/players/raph/lower.md3": "bytes after the NUL of frame names",
    "UnvanquishedAssets+map-vega_src.dpkdir/models/mapobjects/vega/pump/pump.md3": "8400 bytes no offset describes",
    "InterstellarOasis+res-tremulous_src.dpkdir/models/tremulous/weapons/level3upg/missile.md3": "a byte after ofs_eof",
}


@NEEDS_FILES
def test_the_readme_lists_every_file():
    assert sorted(readme_files()) == FILES
    assert len(FILES) == 20


@pytest.mark.parametrize("relative", file_params())
def test_loads_with_only_the_expected_warnings(relative):
    model = load(real_path(relative))
    expected = EXPECTED_WARNINGS.get(relative, [])
    assert len(model.warnings) == len(expected), model.warnings
    for fragment, warning in zip(expected, model.warnings, strict=True):
        assert fragment in warning


@pytest.mark.parametrize("relative", file_params())
def test_agrees_with_the_readme(relative):
    facts = readme_files()[relative]
    model = load(real_path(relative))
    counts = (model.num_frames, len(model.surfaces), model.num_tags)
    assert counts == (facts["frames"], facts["surfaces"], facts["tags"])
    assert model.tag_names == facts["tag_names"]
    got = [(s.name, s.num_frames, s.num_vertices, s.num_triangles, [(n, str(i)) for n, i in
                                                                   zip(s.shaders, s.shader_indices, strict=True)])
           for s in model.surfaces]
    assert got == facts["rows"]


@pytest.mark.parametrize("relative", file_params())
def test_geometry_is_sane(relative):
    model = load(real_path(relative))
    assert len(model.frame_names) == model.num_frames
    assert model.frame_bounds.shape == (model.num_frames, 2, 3)
    assert model.frame_origins.shape == (model.num_frames, 3) and model.frame_radii.shape == (model.num_frames,)
    assert model.tag_origins.shape == (model.num_frames, model.num_tags, 3)
    assert model.tag_axes.shape == (model.num_frames, model.num_tags, 3, 3)
    for s in model.surfaces:
        assert s.positions.dtype == np.float32 and s.positions.shape == (model.num_frames, s.num_vertices, 3)
        assert np.array_equal(s.positions * 64, np.rint(s.positions * 64))  # on the file's 1/64 grid
        assert s.triangles.shape == (s.num_triangles, 3) and s.texcoords.shape == (s.num_vertices, 2)
        if s.num_triangles:
            assert s.triangles.min() >= 0 and s.triangles.max() < s.num_vertices
        if s.num_vertices:
            assert np.allclose(np.linalg.norm(s.normals, axis=2), 1, atol=1e-6)
            assert np.abs(s.positions).max() < 512
    if "pump" in relative or not any(s.num_vertices for s in model.surfaces):
        return  # the pump's boxes cover only its first object; a surface-less model has nothing to cover
    # every vertex lies inside (or within a unit of) its frame's stored box
    for s in model.surfaces:
        if s.num_vertices:
            assert (s.positions >= model.frame_bounds[:, None, 0] - 1).all()
            assert (s.positions <= model.frame_bounds[:, None, 1] + 1).all()


@NEEDS_FILES
def test_normals_point_against_the_clockwise_face_normals():
    """Over every frame-0 vertex, the decoded normal opposes cross(v1-v0, v2-v0) (the README's -0.987 median)."""
    cosines = []
    for relative in FILES:
        for s in load(SHARED / relative).surfaces:
            if not s.num_triangles:
                continue
            p = s.positions[0].astype(np.float64)
            t = s.triangles
            face = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
            summed = np.zeros_like(p)
            for c in range(3):
                np.add.at(summed, t[:, c], face)
            length = np.linalg.norm(summed, axis=1)
            ok = length > 0
            cosines.append(np.sum(summed[ok] / length[ok, None] * s.normals[0][ok], axis=1))
    allcos = np.concatenate(cosines)
    assert len(allcos) == 8879
    assert np.median(allcos) == pytest.approx(-0.987, abs=0.005)
    assert np.mean(allcos < -0.5) == pytest.approx(0.855, abs=0.01)


@pytest.mark.parametrize("relative", file_params())
def test_round_trips(relative):
    data = real_path(relative).read_bytes()
    model = load(data)
    out = save(model)
    assert load(out) == model
    assert save(load(out)) == out  # what popecs writes is canonical
    if relative in NOT_CANONICAL:
        assert out != data
    else:
        assert out == data
    if "missile" in relative:
        assert out == data[: read_header(data)["ofs_eof"]]


@NEEDS_FILES
def test_tags_are_rotations_after_normalising_each_axis():
    for relative in FILES:
        model = load(SHARED / relative)
        if not model.num_tags:
            continue
        a = model.tag_axes.astype(np.float64)
        a = a / np.linalg.norm(a, axis=3, keepdims=True)
        assert np.abs(np.einsum("ftij,ftkj->ftik", a, a) - np.eye(3)).max() < 3e-6, relative
        assert np.allclose(np.linalg.det(a), 1, atol=1e-5), relative


def test_oddities_are_read_as_the_readme_says():
    root = require_shared()
    flash = load(root / "Turtle-Arena+turtle-arena-data/models/weapons2/rocketl/rocketl_flash.md3")
    assert flash.name == "/models/weapons2/grapple/grapple_flash.md3" and flash.surfaces == []
    assert np.allclose(flash.frame_bounds[0], [[1e37] * 3, [-1e37] * 3], rtol=1e-6)  # mins > maxs: an empty box
    assert flash.frame_radii[0] == pytest.approx(1.732e37, rel=1e-3)
    hand = load(root / "GrangerHub+aaa-assets/models/weapons/level1/vwep_hand.md3")
    assert hand.tag_names == ["tag_weapon"] and hand.surfaces == [] and hand.frame_names == ["From 3DS"]
    bfg = load(root / "q3shafe+trepidation/game-media/pak1-ccdata/models/weapons2/bfg/bfg.md3")
    assert (bfg.flags, bfg.num_skins) == (1, 2)
    pump = load(root / "UnvanquishedAssets+map-vega_src.dpkdir/models/mapobjects/vega/pump/pump.md3")
    assert pump.frame_names == [str(i) for i in range(25)]
    stick_out = max(float(np.max(s.positions - pump.frame_bounds[:, None, 1])) for s in pump.surfaces)
    assert stick_out == pytest.approx(62.2, abs=0.1)  # the boxes cover only the first object
    head = load(root / "q3shafe+trepidation/game-media/pak0-gpl2data/models/players/major/head.md3")
    assert head.surfaces[0].shaders == ["D:\\projects\\oamajor\\head"]
