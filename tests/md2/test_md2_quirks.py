"""What real files do and the loader must accept (README's list), on files built here."""
from __future__ import annotations

import numpy as np

from md2_testdata import small_model
from popecs.md2 import MD2Model, load, save
from popecs.md2 import format as fmt
from popecs.md2.model import GLCommand
from popecs.md2.reader import read_header


def patched(data: bytes, **fields: int) -> bytes:
    header = np.frombuffer(data, fmt.HEADER_DTYPE, count=1).copy()
    for name, value in fields.items():
        header[name] = value
    return header.tobytes() + data[fmt.HEADER_BYTES:]


def test_zero_skins_with_ofs_skins_equal_to_ofs_st():
    data = save(small_model(skins=()))
    h = read_header(data)
    assert h["num_skins"] == 0 and h["ofs_skins"] == h["ofs_st"]
    assert load(data).skins == []


def test_empty_slots_backslashes_and_junk_after_the_name():
    model = small_model(skins=("players\\male\\weapon.pcx", "", " ", "a.pcx"))
    data = bytearray(save(model))
    ofs = read_header(bytes(data))["ofs_skins"]
    data[ofs + 24: ofs + 40] = b"All Files (*.*)|"  # a tool's junk after the NUL
    assert load(bytes(data)).skins == ["players/male/weapon.pcx", "a.pcx"]


def test_trailing_bytes_after_ofs_end():
    data = save(small_model())
    assert load(data + b"\x00" * 131).num_frames == 5
    assert load(data + b"x").num_frames == 5


def test_texcoords_slightly_beyond_the_skin():
    base = small_model()
    tc = base.texcoords.copy()
    tc[0] = (1.0, 257 / 32)  # t = 257 px on a 32-high skin
    model = MD2Model(base.skin_width, base.skin_height, [], base.frame_names, base.positions,
                     base.normal_indices, tc, base.triangles, base.triangle_texcoords,
                     glcmds=[GLCommand("fan", np.array([[1.008, 1.004]] * 3, np.float32), np.array([0, 1, 2]))])
    back = load(save(model))
    assert back.texcoords[0, 1] * 32 == 257
    assert back.glcmds[0].texcoords.max() > 1.0


def test_degenerate_triangles_and_spare_texcoords():
    base = small_model()
    tris = np.vstack([base.triangles, [[0, 0, 1], [2, 2, 2]]])
    tri_st = np.vstack([base.triangle_texcoords, [[0, 0, 1], [2, 2, 2]]])
    tc = np.vstack([base.texcoords, np.zeros((500, 2), np.float32)])  # num_st far larger than needed
    model = MD2Model(base.skin_width, base.skin_height, [], base.frame_names, base.positions,
                     base.normal_indices, tc, tris, tri_st)
    back = load(save(model))
    assert np.array_equal(back.triangles, tris) and len(back.texcoords) == len(tc)
    assert sum(len(c.indices) - 2 for c in back.glcmds) == len(tris)
    assert back.unwelded().indices.shape == tris.shape


def test_no_glcmds_at_all():
    data = save(small_model())
    h = read_header(data)
    assert load(patched(data, num_glcmds=0)).glcmds == []
    assert h["num_glcmds"] > 0


def test_many_frames_of_a_weapon():
    model = small_model(stand=173, run=1)
    assert load(save(model)).num_frames == 174


def test_words_after_the_glcmd_terminator_are_ignored():
    data = save(small_model())
    h = read_header(data)
    body = data[:h["ofs_end"]] + b"\x07\x00\x00\x00"
    grown = patched(body, num_glcmds=h["num_glcmds"] + 1, ofs_end=h["ofs_end"] + 4)
    assert len(load(grown).glcmds) == len(load(data).glcmds)
