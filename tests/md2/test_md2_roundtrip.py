"""Models the project builds itself: save, load and compare every array exactly."""
from __future__ import annotations

import io
from collections import Counter

import numpy as np
import pytest

from md2_testdata import small_model
from popecs.md2 import NORMALS, MD2Error, MD2Model, build_model, load, save
from popecs.md2.shapes import torus


def assert_same_model(a: MD2Model, b: MD2Model) -> None:
    assert (a.skin_width, a.skin_height) == (b.skin_width, b.skin_height)
    assert a.skins == b.skins
    assert a.frame_names == b.frame_names
    assert a.animations == b.animations
    for name in ("positions", "normal_indices", "normals", "texcoords", "triangles", "triangle_texcoords"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape, name
        assert np.array_equal(x, y), name
    assert len(a.glcmds) == len(b.glcmds)
    for ca, cb in zip(a.glcmds, b.glcmds, strict=True):
        assert ca.kind == cb.kind
        assert np.array_equal(ca.indices, cb.indices)
        assert np.array_equal(ca.texcoords, cb.texcoords)


def test_built_model_round_trips_exactly():
    model = small_model()
    back = load(save(model))
    assert_same_model(model, back)
    assert back.positions.dtype == np.float32 and back.positions.shape == (5, 32, 3)
    assert back.normal_indices.dtype == np.uint8
    assert back.texcoords.dtype == np.float32
    assert back.animations == {"stand": (0, 2), "run": (3, 4)}
    assert back.frame_names[:2] == ["stand01", "stand02"]


def test_saving_twice_gives_the_same_bytes():
    data = save(small_model())
    assert save(load(data)) == data


def test_sources_and_targets(tmp_path):
    model = small_model()
    path = tmp_path / "m.md2"
    data = save(model, path)
    assert path.read_bytes() == data
    buf = io.BytesIO()
    save(model, buf)
    assert buf.getvalue() == data
    for source in (path, str(path), io.BytesIO(data), data, bytearray(data), memoryview(data)):
        assert_same_model(model, load(source))


def test_texcoords_are_pixels_over_skin_size():
    model = small_model()
    mesh = torus(8, 4, skin_width=64, skin_height=32)
    assert np.array_equal(model.texcoords, (mesh.texcoords_px / np.array([64, 32])).astype(np.float32))


def _canonical(tri):
    k = tri.index(min(tri))
    return tri[k:] + tri[:k]


def test_glcmds_are_real_strips_drawing_every_triangle_with_its_winding():
    model = small_model(16, 8)
    drawn = Counter()
    for cmd in model.glcmds:
        assert cmd.kind in ("strip", "fan")
        assert len(cmd.indices) >= 3 and cmd.texcoords.shape == (len(cmd.indices), 2)
        for tri in cmd.triangles():
            drawn[_canonical(tri)] += 1
    expected = Counter(_canonical(tuple(int(v) for v in t)) for t in model.triangles)
    assert drawn == expected
    assert len(model.glcmds) < len(model.triangles) / 4  # strips, not one command per triangle


def test_glcmd_texcoords_match_triangle_corners():
    model = small_model(16, 8)
    corners = {(int(v), tuple(model.texcoords[s]))
               for t, ts in zip(model.triangles, model.triangle_texcoords, strict=True)
               for v, s in zip(t, ts, strict=True)}
    for cmd in model.glcmds:
        for v, uv in zip(cmd.indices, cmd.texcoords, strict=True):
            assert (int(v), tuple(uv)) in corners


def test_unquantised_positions_come_back_within_one_step():
    rng = np.random.default_rng(7)
    base = small_model()
    positions = rng.normal(size=base.positions.shape).astype(np.float32) * 10
    model = MD2Model(base.skin_width, base.skin_height, [], base.frame_names, positions,
                     base.normal_indices, base.texcoords, base.triangles, base.triangle_texcoords)
    back = load(save(model))
    step = (positions.max(axis=1) - positions.min(axis=1)) / 255
    assert np.all(np.abs(back.positions - positions) <= step[:, None, :] * 0.5 + 1e-5)
    assert back.glcmds  # built from the triangles when the model had none


def test_built_normals_point_outward():
    model = small_model(32, 16)
    p = model.positions[0]
    u = np.arctan2(p[:, 1], p[:, 0])
    centre = np.stack([np.cos(u), np.sin(u), np.zeros_like(u)], axis=1)
    outward = (p - centre) / np.linalg.norm(p - centre, axis=1, keepdims=True)
    assert np.all((outward * model.normals[0]).sum(axis=1) > 0.9)
    assert np.array_equal(model.normals, NORMALS[model.normal_indices])


def test_interpolate():
    model = small_model()
    p0, n0 = model.interpolate(0, 1, 0.0)
    p1, n1 = model.interpolate(0, 1, 1.0)
    assert np.allclose(p0, model.positions[0]) and np.allclose(p1, model.positions[1])
    assert np.allclose(n0, model.normals[0], atol=1e-6) and np.allclose(n1, model.normals[1], atol=1e-6)
    pm, nm = model.interpolate(0, 1, 0.25)
    assert np.allclose(pm, 0.75 * model.positions[0] + 0.25 * model.positions[1], atol=1e-5)
    assert np.allclose(np.linalg.norm(nm, axis=1), 1.0, atol=1e-5)
    assert pm.dtype == np.float32 and pm.shape == (model.num_vertices, 3)
    for a, b in ((0, 5), (-1, 0), (99, 0)):
        with pytest.raises(MD2Error, match="frame"):
            model.interpolate(a, b, 0.5)


def test_unwelded_mesh():
    model = small_model()
    mesh = model.unwelded()
    pairs = {(int(v), int(s)) for t, ts in zip(model.triangles, model.triangle_texcoords, strict=True)
             for v, s in zip(t, ts, strict=True)}
    n = len(pairs)
    assert mesh.positions.shape == (model.num_frames, n, 3) and mesh.positions.dtype == np.float32
    assert mesh.normals.shape == (model.num_frames, n, 3) and mesh.normals.dtype == np.float32
    assert mesh.texcoords.shape == (n, 2) and mesh.texcoords.dtype == np.float32
    assert mesh.indices.shape == model.triangles.shape and mesh.indices.dtype == np.uint32
    for f in range(model.num_frames):
        assert np.array_equal(mesh.positions[f][mesh.indices], model.positions[f][model.triangles])
        assert np.array_equal(mesh.normals[f][mesh.indices], model.normals[f][model.triangles])
    assert np.array_equal(mesh.texcoords[mesh.indices], model.texcoords[model.triangle_texcoords])
    assert model.unwelded() is mesh  # cached
    model.clear_cache()
    assert model.unwelded() is not mesh


def test_bounding_box_and_mean_radius():
    mesh = torus(64, 32)
    model = build_model([("still", mesh.positions(1.0, 0.25))], mesh.triangles, mesh.texcoords_px,
                        mesh.triangle_texcoords)
    lo, hi = model.bounding_box()
    assert np.allclose(lo, [-1.25, -1.25, -0.25], atol=0.01) and np.allclose(hi, [1.25, 1.25, 0.25], atol=0.01)
    assert model.mean_radius() == pytest.approx(1.25, abs=0.01)


def test_builder_rejects_bad_input():
    mesh = torus(8, 4)
    good = mesh.positions()
    with pytest.raises(MD2Error, match="shape"):
        build_model([("a", good), ("b", good[:-1])], mesh.triangles)
    with pytest.raises(MD2Error, match="vertex index"):
        build_model([("a", good)], mesh.triangles + 100)
    with pytest.raises(MD2Error, match="frames is empty"):
        build_model([], mesh.triangles)


def test_writer_rejects_what_md2_cannot_hold():
    model = small_model()
    model.frame_names[0] = "a_frame_name_too_long"
    with pytest.raises(MD2Error, match="frame name"):
        save(model)
    model = small_model(skins=("x" * 64,))
    with pytest.raises(MD2Error, match="skin name"):
        save(model)
    base = small_model()
    base.skin_width = 0
    with pytest.raises(MD2Error, match="skin size"):
        save(base)
    mesh = torus(8, 4)
    empty = MD2Model(64, 32, [], ["a"], np.zeros((1, 3, 3), np.float32), np.zeros((1, 3), np.uint8),
                     np.zeros((0, 2), np.float32), np.zeros((0, 3), int), np.zeros((0, 3), int))
    with pytest.raises(MD2Error, match="no triangles"):
        save(empty)
    many = build_model({"f": [mesh.positions()] * 513}, mesh.triangles)
    with pytest.raises(MD2Error, match="513 frames"):
        save(many)
