"""save() and load() are inverses; the writer refuses what MD3 cannot hold; normals encode and decode."""
from __future__ import annotations

import copy
import io
import math

import numpy as np
import pytest

from md3_testdata import small_model
from popecs.md3 import MD3Error, decode_normals, encode_normals, load, save
from popecs.md3.normals import normal_table


def test_round_trip_is_exact_and_canonical(tmp_path):
    model = small_model()
    data = save(model)
    assert load(data) == model
    assert save(load(data)) == data
    path = tmp_path / "m.md3"
    assert save(model, path) == data and path.read_bytes() == data
    buf = io.BytesIO()
    save(model, buf)
    assert buf.getvalue() == data


def test_equality_sees_every_field():
    model = small_model()
    other = copy.deepcopy(model)
    assert other == model
    other.surfaces[0].positions[1, 2, 0] += np.float32(1 / 64)
    assert other != model
    other = copy.deepcopy(model)
    other.tag_names[1] = "tag_x"
    assert other != model
    other = copy.deepcopy(model)
    other.warnings.append("not compared")
    other.surfaces[0].layout = ("xyznormal", "st", "triangles", "shaders")
    assert other == model


def test_part_order_is_kept():
    model = small_model()
    model.surfaces[0].layout = ("triangles", "shaders", "st", "xyznormal")
    data = save(model)
    assert load(data).surfaces[0].layout == ("triangles", "shaders", "st", "xyznormal")
    assert load(data) == model and save(load(data)) == data


def test_positions_off_the_grid_are_rounded_to_it():
    model = small_model()
    model.surfaces[0].positions = model.surfaces[0].positions + np.float32(0.004)
    back = load(save(model)).surfaces[0].positions
    assert np.abs(back - model.surfaces[0].positions).max() <= 1 / 128 + 1e-6


REFUSED = {
    "no frames": (lambda m: setattr(m, "frame_names", []), "cannot save 0 frames"),
    "17 tags": (lambda m: setattr(m, "tag_names", [f"t{i}" for i in range(17)]), "cannot save 17 tags"),
    "long frame name": (lambda m: m.frame_names.__setitem__(0, "x" * 16), "frame name 'xxxxxxxxxxxxxxxx' is 16 bytes"),
    "long shader": (lambda m: m.surfaces[0].shaders.__setitem__(0, "s" * 64), "shader name"),
    "non-latin name": (lambda m: setattr(m, "name", "\u2603"), "not latin-1"),
    "far position": (lambda m: m.surfaces[0].positions.__setitem__((0, 0, 0), 600.0), "within -512..511.98"),
    "bad index": (lambda m: m.surfaces[0].triangles.__setitem__((0, 0), 6), "triangles index vertices outside 0..5"),
    "wrong bounds shape": (lambda m: setattr(m, "frame_bounds", np.zeros((2, 2, 3), np.float32)),
                           "frame_bounds has shape (2, 2, 3), expected (3, 2, 3)"),
    "wrong normals shape": (lambda m: setattr(m.surfaces[0], "normal_codes", np.zeros((3, 5), np.uint16)),
                            "normal_codes has shape (3, 5), expected (3, 6)"),
}


@pytest.mark.parametrize("case", REFUSED.values(), ids=list(REFUSED))
def test_the_writer_refuses_what_md3_cannot_hold(case):
    change, message = case
    model = small_model()
    change(model)
    with pytest.raises(MD3Error) as info:
        save(model)
    assert message in str(info.value)


def test_normal_table_is_quake_iiis():
    table = normal_table()
    assert table.shape == (65536, 3) and np.allclose(np.linalg.norm(table, axis=1), 1, atol=1e-6)
    step = 2 * math.pi / 256
    for lat, lng in ((0, 0), (0, 64), (64, 64), (128, 32), (200, 100)):
        expected = (math.cos(lat * step) * math.sin(lng * step), math.sin(lat * step) * math.sin(lng * step),
                    math.cos(lng * step))
        assert np.allclose(decode_normals(np.uint16(lat << 8 | lng)), expected, atol=1e-6)
    assert np.allclose(decode_normals(np.array([0, 64, 64 << 8 | 64, 128])),
                       [[0, 0, 1], [1, 0, 0], [0, 1, 0], [0, 0, -1]], atol=1e-6)


def test_encode_then_decode_is_within_half_a_step():
    rng = np.random.default_rng(3)
    n = rng.normal(size=(5000, 3))
    unit = n / np.linalg.norm(n, axis=1, keepdims=True)
    back = decode_normals(encode_normals(n * 3.5))
    angle = np.degrees(np.arccos(np.clip(np.sum(back * unit, axis=1), -1, 1)))
    assert angle.max() < 1.0  # half a step in each of the two angles: < 0.71 * sqrt(2) degrees
    codes = rng.integers(0, 65536, 2000).astype(np.uint16)
    assert np.allclose(decode_normals(encode_normals(decode_normals(codes))), decode_normals(codes), atol=1e-5)
    assert encode_normals(np.zeros((1, 3)))[0] == 0  # a zero vector encodes as +z


def test_interpolate_ends_at_the_frames():
    s = small_model().surfaces[0]
    for blend, frame in ((0.0, 0), (1.0, 2)):
        pos, nrm = s.interpolate(0, 2, blend)
        assert np.allclose(pos, s.positions[frame]) and np.allclose(nrm, s.normals[frame], atol=1e-6)
    pos, nrm = s.interpolate(0, 2, 0.5)
    assert np.allclose(pos, (s.positions[0] + s.positions[2]) / 2)
    assert np.allclose(np.linalg.norm(nrm, axis=1), 1, atol=1e-5)


def test_normals_follow_a_replaced_normal_codes_array():
    s = small_model().surfaces[0]
    before = s.normals.copy()
    s.normal_codes = np.zeros_like(s.normal_codes)
    assert np.allclose(s.normals, [0, 0, 1]) and not np.allclose(before, s.normals)
