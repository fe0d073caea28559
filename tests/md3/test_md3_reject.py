"""Malformed files raise MD3Error naming what is wrong; oddities that real files have are read with a warning."""
from __future__ import annotations

import io
import logging

import numpy as np
import pytest

from md3_testdata import small_model
from popecs.md3 import MD3Error, load, save
from popecs.md3 import format as fmt

BASE = save(small_model())


def header_at(name: str) -> int:
    return fmt.HEADER_DTYPE.fields[name][1]


def with_header(data: bytes, **fields: int) -> bytes:
    buf = bytearray(data)
    for name, value in fields.items():
        buf[header_at(name): header_at(name) + 4] = np.int32(value).tobytes()
    return bytes(buf)


def first_surface(data: bytes) -> int:
    return int(np.frombuffer(data[:fmt.HEADER_BYTES], fmt.HEADER_DTYPE)[0]["ofs_surfaces"])


def with_surface(data: bytes, **fields: int) -> bytes:
    buf = bytearray(data)
    start = first_surface(data)
    for name, value in fields.items():
        at = start + fmt.SURFACE_DTYPE.fields[name][1]
        buf[at: at + 4] = np.int32(value).tobytes()
    return bytes(buf)


def surface_field(data: bytes, name: str) -> int:
    return int(np.frombuffer(data, fmt.SURFACE_DTYPE, 1, first_surface(data))[0][name])


REJECTED = {
    "short": (BASE[:50], "shorter than the 108-byte MD3 header"),
    "ident": (b"IDP2" + BASE[4:], "ident is b'IDP2', expected b'IDP3'"),
    "version": (with_header(BASE, version=16), "version is 16, expected 15"),
    "no frames": (with_header(BASE, num_frames=0), "num_frames is 0, expected 1..1024"),
    "too many frames": (with_header(BASE, num_frames=1025), "num_frames is 1025"),
    "too many tags": (with_header(BASE, num_tags=17), "num_tags is 17, expected 0..16"),
    "negative surfaces": (with_header(BASE, num_surfaces=-1), "num_surfaces is -1"),
    "truncated": (BASE[:-1], f"ofs_eof is {len(BASE)}, expected between 108 and the file size {len(BASE) - 1}"),
    "frames outside": (with_header(BASE, ofs_frames=len(BASE) - 10), "ofs_frames is"),
    "tags outside": (with_header(BASE, ofs_tags=-4), "ofs_tags is -4"),
    "surfaces outside": (with_header(BASE, ofs_surfaces=len(BASE)), "ofs_surfaces is"),
    "too many vertices": (with_surface(BASE, num_verts=4097), "num_verts is 4097, expected 0..4096"),
    "too many triangles": (with_surface(BASE, num_triangles=8193), "num_triangles is 8193, expected 0..8192"),
    "too many shaders": (with_surface(BASE, num_shaders=257), "num_shaders is 257, expected 0..256"),
    "surface frames short": (with_surface(BASE, num_frames=2), "num_frames is 2, expected the header's 3"),
    "surface end too small": (with_surface(BASE, ofs_end=100), "ofs_end is 100, expected at least 108"),
    "part outside its surface": (with_surface(BASE, ofs_st=10_000), "ofs_st is 10000"),
    "part in the surface header": (with_surface(BASE, ofs_triangles=8), "ofs_triangles is 8"),
}


@pytest.mark.parametrize("case", REJECTED.values(), ids=list(REJECTED))
def test_rejected_with_a_precise_message(case):
    data, message = case
    with pytest.raises(MD3Error, match=None) as info:
        load(data)
    assert message in str(info.value)


def test_bad_triangle_index():
    buf = bytearray(BASE)
    at = first_surface(BASE) + surface_field(BASE, "ofs_triangles") + 4
    buf[at: at + 4] = np.int32(99).tobytes()
    with pytest.raises(MD3Error, match=r"triangle 0 vertex index 99 out of range \(num_verts is 6\)"):
        load(bytes(buf))


def test_non_finite_texcoords_and_tags():
    buf = bytearray(BASE)
    at = first_surface(BASE) + surface_field(BASE, "ofs_st")
    buf[at: at + 4] = np.float32(np.nan).tobytes()
    with pytest.raises(MD3Error, match="texcoord 0 is"):
        load(bytes(buf))
    buf = bytearray(BASE)
    at = header_at("ofs_tags")
    ofs_tags = int(np.frombuffer(BASE, "<i4", 1, at)[0])
    buf[ofs_tags + 64: ofs_tags + 68] = np.float32(np.inf).tobytes()
    with pytest.raises(MD3Error, match="frame 0 tag 'tag_0': origin"):
        load(bytes(buf))


def test_sources_and_their_errors(tmp_path):
    path = tmp_path / "small.md3"
    path.write_bytes(BASE)
    model = load(path)
    assert load(str(path)) == model and load(io.BytesIO(BASE)) == model and load(memoryview(BASE)) == model
    assert load(bytearray(BASE)) == model
    with pytest.raises(MD3Error, match="cannot read MD3 file"):
        load(tmp_path / "missing.md3")
    with pytest.raises(MD3Error, match="binary mode"):
        load(io.StringIO("text"))
    with pytest.raises(MD3Error, match="not int"):
        load(42)  # type: ignore[arg-type]
    bad = tmp_path / "bad.md3"
    bad.write_bytes(BASE[:20])
    with pytest.raises(MD3Error, match=r"bad\.md3: file is 20 bytes"):
        load(bad)  # a path's error names the file


def test_md3error_is_a_valueerror():
    assert issubclass(MD3Error, ValueError)


def read_with_warnings(data: bytes, caplog: pytest.LogCaptureFixture) -> tuple[list[str], list[str]]:
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="popecs.md3"):
        model = load(data)
    return model.warnings, [r.getMessage() for r in caplog.records]


def test_tolerated_oddities_are_warned_about_and_read(caplog):
    cases = {
        "trailing bytes": (BASE + b"\n\n", "2 byte(s) after ofs_eof"),
        "surface ident": (with_surface(BASE, ident=0), "ident is b'\\x00\\x00\\x00\\x00', expected b'IDP3'"),
        "header flags": (with_header(BASE, flags=3, num_skins=1), "header flags 3 and num_skins 1"),
        "more surface frames": (None, "num_frames is 4, the header has 3; only the first 3 are read"),
    }
    for name, (data, fragment) in cases.items():
        if data is None:  # a surface with 4 frames in a 3-frame model: cut the header's count instead
            model4 = save(small_model(frames=4, tags=0))
            data = with_header(model4, num_frames=3)
            # frames and tags now describe fewer bytes than before: the gap is another (expected) warning
        notes, logged = read_with_warnings(data, caplog)
        assert any(fragment in n for n in notes), (name, notes)
        assert notes == logged, name  # the model's list and the log say the same
    model = load(BASE + b"\n\n")
    assert model == small_model()


def test_more_than_32_surfaces_is_only_a_warning(caplog):
    m = small_model(frames=1, tags=0)
    m.surfaces = [m.surfaces[0]] * 40
    notes, _ = read_with_warnings(save(m), caplog)
    assert notes == ["num_surfaces is 40, above MD3_MAX_SURFACES (32); read anyway"]
    assert len(load(save(m)).surfaces) == 40


def test_gaps_are_followed_by_offsets_not_assumed(caplog):
    """Like the pump: junk between the frames and the surfaces; the offsets say where things are."""
    m = small_model(frames=2, tags=0)
    data = save(m)
    ofs_surfaces = first_surface(data)
    junk = bytes(range(256)) * 2
    patched = with_header(data[:ofs_surfaces] + junk + data[ofs_surfaces:], ofs_surfaces=ofs_surfaces + len(junk),
                          ofs_tags=ofs_surfaces + len(junk), ofs_eof=len(data) + len(junk))
    notes, _ = read_with_warnings(patched, caplog)
    gap = f"{len(junk)} bytes at {ofs_surfaces}..{ofs_surfaces + len(junk)} that no offset describes (ignored)"
    assert notes[-1] == gap and len(notes) == 2  # and the built model's empty surface
    assert load(patched) == m


def test_tag_names_that_differ_between_frames_are_warned_about(caplog):
    model = small_model(frames=2, tags=2)
    data = bytearray(save(model))
    ofs_tags = int(np.frombuffer(bytes(data), "<i4", 1, header_at("ofs_tags"))[0])
    second_frame_first_tag = ofs_tags + 2 * fmt.TAG_DTYPE.itemsize
    data[second_frame_first_tag: second_frame_first_tag + 6] = b"tag_zz"
    notes, _ = read_with_warnings(bytes(data), caplog)
    assert "tag names differ between frames; frame 0's names ['tag_0', 'tag_1'] are used" in notes
    data[second_frame_first_tag: second_frame_first_tag + 8] = b"tag_0\0xy"  # junk after the NUL: same names
    notes, _ = read_with_warnings(bytes(data), caplog)
    assert not any("differ" in n for n in notes)
