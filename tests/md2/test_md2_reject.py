"""Every kind of corruption the loader must reject, each with an MD2Error naming the field."""
from __future__ import annotations

import numpy as np
import pytest

from md2_testdata import small_model
from popecs.md2 import MD2Error, load, save
from popecs.md2 import format as fmt
from popecs.md2.reader import read_header


@pytest.fixture(scope="module")
def good() -> bytes:
    return save(small_model())


def patched(data: bytes, **fields: int) -> bytes:
    header = np.frombuffer(data, fmt.HEADER_DTYPE, count=1).copy()
    for name, value in fields.items():
        header[name] = value
    return header.tobytes() + data[fmt.HEADER_BYTES:]


def poke(data: bytes, offset: int, raw: bytes) -> bytes:
    return data[:offset] + raw + data[offset + len(raw):]


def rejects(data: bytes, *words: str) -> str:
    with pytest.raises(MD2Error) as info:
        load(data)
    for word in words:
        assert word in str(info.value), str(info.value)
    return str(info.value)


def test_the_good_file_loads(good):
    assert load(good).num_frames == 5


@pytest.mark.parametrize("data", [b"", b"IDP2", b"\0" * 67])
def test_shorter_than_header(data):
    rejects(data, "header", f"{len(data)} bytes")


def test_bad_magic(good):
    rejects(b"IDP3" + good[4:], "magic", "IDP3")


def test_bad_version(good):
    rejects(patched(good, version=7), "version is 7", "expected 8")


@pytest.mark.parametrize("field", ["num_skins", "num_xyz", "num_st", "num_tris", "num_glcmds", "num_frames"])
def test_negative_count(good, field):
    rejects(patched(good, **{field: -1}), field, "-1")


@pytest.mark.parametrize("field", ["skin_width", "skin_height"])
def test_negative_skin_size(good, field):
    rejects(patched(good, **{field: -5}), field, "-5")


def test_zero_skin_size_with_texcoords(good):
    rejects(patched(good, skin_width=0), "skin_width", "0x32")


@pytest.mark.parametrize("field, limit", [("num_skins", 32), ("num_xyz", 2048), ("num_tris", 4096),
                                          ("num_frames", 512)])
def test_count_above_engine_limit(good, field, limit):
    rejects(patched(good, **{field: limit + 1}), field, str(limit + 1), str(limit))


def test_huge_counts_do_not_allocate(good):
    rejects(patched(good, num_st=2**31 - 1), "ofs_st")
    rejects(patched(good, num_glcmds=2**31 - 1), "ofs_glcmds")


def test_framesize_disagrees_with_num_xyz(good):
    h = read_header(good)
    rejects(patched(good, framesize=h["framesize"] + 4), "framesize", str(h["framesize"] + 4))
    rejects(patched(good, num_xyz=h["num_xyz"] - 1), "framesize", "num_xyz")


@pytest.mark.parametrize("section", ["skins", "st", "tris", "frames", "glcmds"])
def test_section_outside_the_file(good, section):
    field = f"ofs_{section}"
    rejects(patched(good, **{field: len(good) - 2}), field, str(len(good) - 2))
    rejects(patched(good, **{field: -8}), field, "-8")
    rejects(patched(good, **{field: 10}), field, "10")  # inside the header


def test_ofs_end_past_the_file(good):
    rejects(patched(good, ofs_end=len(good) + 1), "ofs_end", str(len(good) + 1), "file size")
    rejects(patched(good, ofs_end=20), "ofs_end", "20")


def test_truncated_file(good):
    rejects(good[:-1], "ofs_end")


def test_triangle_vertex_index_out_of_range(good):
    h = read_header(good)
    rejects(poke(good, h["ofs_tris"] + 12 * 3 + 2, np.uint16(h["num_xyz"]).tobytes()),
            "triangle 3", "vertex index", str(h["num_xyz"]))


def test_triangle_st_index_out_of_range(good):
    h = read_header(good)
    rejects(poke(good, h["ofs_tris"] + 12 * 2 + 6, np.uint16(60000).tobytes()), "triangle 2", "st index", "60000")


def test_normal_index_out_of_table(good):
    h = read_header(good)
    rejects(poke(good, h["ofs_frames"] + h["framesize"] * 1 + 40 + 4 * 5 + 3, b"\xa2"),
            "frame 1 vertex 5", "normal index 162")


def test_non_finite_frame_scale(good):
    h = read_header(good)
    rejects(poke(good, h["ofs_frames"] + h["framesize"] * 2, np.float32(np.nan).tobytes()), "frame 2", "scale")


def test_glcmd_run_past_its_section(good):
    h = read_header(good)
    rejects(poke(good, h["ofs_glcmds"], np.int32(-10_000).tobytes()), "glcmds", "10000 vertices", "word 0")


def test_glcmd_without_terminator(good):
    h = read_header(good)
    rejects(patched(good, num_glcmds=h["num_glcmds"] - 1), "glcmds", "terminating 0")


def test_glcmd_vertex_index_out_of_range(good):
    h = read_header(good)
    rejects(poke(good, h["ofs_glcmds"] + 4 * 3, np.int32(h["num_xyz"]).tobytes()), "glcmds", "index", "vertex 0")


def test_not_a_file_object():
    with pytest.raises(MD2Error, match="source"):
        load(12345)


def test_missing_path(tmp_path):
    with pytest.raises(MD2Error, match="cannot read"):
        load(tmp_path / "nope.md2")


def test_text_mode_file_object(tmp_path):
    path = tmp_path / "t.md2"
    path.write_bytes(b"IDP2")
    with open(path, encoding="latin-1") as f, pytest.raises(MD2Error, match="binary"):
        load(f)


def test_frame_scale_overflowing_positions(good):
    h = read_header(good)
    rejects(poke(good, h["ofs_frames"] + h["framesize"] + 4, np.float32(3e38).tobytes()), "frame 1", "overflow")


@pytest.mark.parametrize("field", ["num_xyz", "num_tris", "num_frames"])
def test_model_with_nothing_to_draw(good, field):
    rejects(patched(good, **{field: 0}), field, "is 0")
