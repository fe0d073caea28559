"""The reader's bulk paths equal the per-item code they replaced, on every real file and on fuzzed inputs.

The GL command walk (one compiled pass instead of a numpy view per
command), the frame decode (one compiled pass for positions, normals and
normal indices), the frame-name split and the animation derivation (one
compiled pass and whole-array numpy instead of a regex per frame) are each
compared with the former code, kept in ``md2_reference``: same results,
same errors, same messages.
"""
from __future__ import annotations

import pickle
import random

import numpy as np
import pytest

from md2_reference import derive_per_frame, glcmds_per_command
from md2_testdata import REAL_MODELS, real_path, small_model
from popecs.md2 import NORMALS, GLCommand, MD2Error, derive_animations, load, save
from popecs.md2 import format as fmt
from popecs.md2.animations import split_frame_name, split_frame_names
from popecs.md2.model import GLCommandList
from popecs.md2.reader import _read_glcmds, read_header

#: every real file of ../shared/md2/models (the known five, skipped, where the folder is absent)
REAL = sorted(p.name for p in REAL_MODELS.glob("*.md2")) if REAL_MODELS.is_dir() else [
    "irrlicht_sydney.md2", "irrlicht_faerie.md2", "q2_ghost_ernie.md2", "q2_cero_tris.md2", "q2_abm_w_bfg.md2"]

INTERESTING = [0, 1, -1, 2, 3, -3, 4, 7, 255, 2047, 2048, 4096, 2**15, 2**31 - 1, -2**31, 844121161]


def _walk(data: bytes, h: dict[str, int], how) -> tuple[str, object]:
    """('ok', [(kind, texcoord bytes, index bytes), ...]) or ('error', message) for one walk."""
    try:
        commands = how(data, h)
    except MD2Error as exc:
        return "error", str(exc)
    return "ok", [(c.kind, c.texcoords.dtype.str, c.texcoords.shape, c.texcoords.tobytes(),
                   c.indices.dtype.str, c.indices.tobytes()) for c in commands]


@pytest.mark.parametrize("name", REAL)
def test_bulk_glcmd_walk_equals_the_per_command_walk_on_a_real_file(name):
    data = real_path(name).read_bytes()
    h = read_header(data)
    bulk, reference = _walk(data, h, _read_glcmds), _walk(data, h, glcmds_per_command)
    assert bulk[0] == "ok" and bulk == reference
    assert len(bulk[1]) == len(load(data).glcmds) > 0


def _float_word(x: float) -> int:
    return int(np.float32(x).view(np.int32))


def _stream(rng: np.random.Generator) -> tuple[list[int], int]:
    """A random GL command stream (words) and its num_xyz, then one of several corruptions."""
    num_xyz = int(rng.integers(1, 40))
    words: list[int] = []
    for _ in range(int(rng.integers(0, 10))):
        n = int(rng.integers(1, 8))
        words.append(n if rng.random() < 0.5 else -n)
        for _ in range(n):
            words += [_float_word(rng.random() * 1.02), _float_word(rng.random()), int(rng.integers(num_xyz))]
    words.append(0)
    kind = int(rng.integers(7))
    if kind == 1 and words:  # any word overwritten with an interesting value (counts, indices, floats)
        words[int(rng.integers(len(words)))] = INTERESTING[int(rng.integers(len(INTERESTING)))]
    elif kind == 2:  # the terminator lost
        words.pop()
    elif kind == 3 and len(words) > 1:  # an index out of range, either side
        at = [i for i in range(len(words)) if i % 3 == 0][-1]
        words[max(at - 1, 0)] = int(rng.choice([-1, num_xyz, num_xyz + 5]))
    elif kind == 4:  # words after the terminator (the section is longer than the stream)
        words += [int(x) for x in rng.integers(-5, 5, int(rng.integers(1, 6)))]
    elif kind == 5:  # random words altogether
        words = [int(x) for x in rng.integers(-8, 8, int(rng.integers(0, 30)))]
    return words, num_xyz


def test_bulk_glcmd_walk_equals_the_per_command_walk_on_fuzzed_streams():
    rng = np.random.default_rng(15)
    seen = {"ok": 0, "error": 0}
    for _ in range(1500):
        words, num_xyz = _stream(rng)
        pad = int(rng.integers(0, 3)) * 4  # the section at different offsets in the buffer
        data = bytes(pad) + np.array(words, "<i4").tobytes()
        n_words = max(0, len(words) - int(rng.integers(0, 3)) if rng.random() < 0.2 else len(words))
        h = {"num_glcmds": n_words, "ofs_glcmds": pad, "num_xyz": num_xyz}
        bulk, reference = _walk(data, h, _read_glcmds), _walk(data, h, glcmds_per_command)
        assert bulk == reference, f"words {words}, {h}"
        seen[bulk[0]] += 1
    assert seen["ok"] > 300 and seen["error"] > 300  # both paths exercised


def test_a_corrupt_glcmd_section_in_a_real_file_fails_the_same_way():
    """Overwritten words inside a real file's GL commands: the same MD2Error (or result) from load as before."""
    path = REAL_MODELS / "irrlicht_sydney.md2"
    if not path.is_file():
        pytest.skip(f"real MD2 test data not available: {path} is missing")
    base = path.read_bytes()
    h = read_header(base)
    rng = np.random.default_rng(2)
    seen = {"ok": 0, "error": 0}
    for _ in range(120):
        buf = bytearray(base)
        for _ in range(int(rng.integers(1, 4))):
            at = h["ofs_glcmds"] + 4 * int(rng.integers(h["num_glcmds"]))
            buf[at: at + 4] = np.int32(INTERESTING[int(rng.integers(len(INTERESTING)))]).tobytes()
        data = bytes(buf)
        reference = _walk(data, h, glcmds_per_command)
        try:
            model = load(data)
        except MD2Error as exc:
            assert reference == ("error", str(exc))
            seen["error"] += 1
        else:
            assert _walk(data, h, lambda d, hh, m=model: m.glcmds) == reference
            seen["ok"] += 1
    assert seen["ok"] > 20 and seen["error"] > 20, seen


def test_the_packed_list_is_the_commands():
    model = load(save(small_model(8, 4)))
    cmds = model.glcmds
    assert isinstance(cmds, GLCommandList) and len(cmds) == len(cmds.counts) > 1
    assert cmds[0] is cmds[0] and list(cmds) == cmds[:]  # made once, then the same objects
    assert [c.kind for c in cmds] == cmds.kinds()
    assert np.array_equal(cmds.triangles(), np.array([t for c in cmds for t in c.triangles()], np.int32))
    assert sorted(map(sorted, cmds.triangles().tolist())) == sorted(map(sorted, model.triangles.tolist()))
    packed = GLCommandList.pack([GLCommand(c.kind, c.texcoords.copy(), c.indices.copy()) for c in cmds])
    assert packed == cmds and packed is not cmds
    assert pickle.loads(pickle.dumps(cmds)) == cmds  # models travel to worker processes
    fresh = load(save(small_model(8, 4))).glcmds
    assert GLCommandList.pack(fresh) is fresh  # nothing taken from it yet: already packed
    assert load(save(small_model(8, 4))).glcmds != GLCommandList.pack(list(cmds)[:-1])
    with pytest.raises(MD2Error, match="counts add up to 4 vertices"):
        GLCommandList(np.array([4], np.int32), np.zeros((3, 2), np.float32), np.zeros(3, np.int32))
    with pytest.raises(MD2Error, match="kind is 'line'"):
        GLCommandList.pack([GLCommand("line", np.zeros((3, 2), np.float32), np.zeros(3, np.int32))])


def test_a_changed_command_is_saved():
    """A command taken from the packed list and changed is what save writes (not the packed arrays)."""
    model = load(save(small_model(8, 4)))
    first = model.glcmds[0]
    first.kind = "fan" if first.kind == "strip" else "strip"
    assert load(save(model)).glcmds[0].kind == first.kind


@pytest.mark.parametrize("name", REAL)
def test_frames_decode_exactly_as_the_numpy_formula(name):
    data = real_path(name).read_bytes()
    h = read_header(data)
    frames = np.frombuffer(data, dtype=fmt.frame_dtype(h["num_xyz"]), count=h["num_frames"], offset=h["ofs_frames"])
    expected = np.empty((h["num_frames"], h["num_xyz"], 3), np.float32)
    for axis in range(3):  # the former reader's float32 multiply, then add
        out = expected[:, :, axis]
        np.multiply(frames["verts"][:, :, axis], frames["scale"][:, axis, None], out=out, dtype=np.float32)
        out += frames["translate"][:, axis, None]
    model = load(data)
    assert model.positions.tobytes() == expected.tobytes()
    assert np.array_equal(model.normal_indices, frames["verts"][..., 3])
    assert model.normals is not None and np.array_equal(model.normals, NORMALS[frames["verts"][..., 3]])
    assert model.frame_names == [bytes(n).split(b"\0", 1)[0].decode("latin-1") for n in frames["name"]]
    assert model.frame_scale is not None and model.frame_scale.flags.writeable


def test_names_are_cut_at_their_first_nul_and_read_as_latin1():
    data = bytearray(save(small_model(skins=("models/a.pcx", "b.pcx"))))
    h = read_header(bytes(data))
    data[h["ofs_frames"] + 24: h["ofs_frames"] + 40] = b"st\xe9nd01\0junk\0\0\0x"
    data[h["ofs_skins"] + 64: h["ofs_skins"] + 72] = b"c\\d.pcx\0"
    data[h["ofs_skins"] + 72: h["ofs_skins"] + 80] = b"garbage!"
    model = load(bytes(data))
    assert model.frame_names[0] == "st\xe9nd01" and model.skins == ["models/a.pcx", "c/d.pcx"]
    assert model.animations is not None and model.animations["st\xe9nd"] == (0, 0)
    assert load(bytearray(data)).frame_names == load(memoryview(bytes(data))).frame_names == model.frame_names


def _names(rng: random.Random) -> list[str]:
    alphabet = "ab_-. 0123456789\t\x1c\x85\xa0\xe9Z\u0663\u2003x"
    base = ["stand", "run", "death", "pain", "", "x_", "a.b", "frames", "  ", "crattak"]
    names = []
    for _ in range(rng.randint(0, 40)):
        if rng.random() < 0.6:
            names.append(rng.choice(base) + str(rng.choice([1, 2, 7, 0, 101, 102, 201, 305, 999, 1000, ""])))
        else:
            names.append("".join(rng.choice(alphabet) for _ in range(rng.randint(0, 16))))
    if names and rng.random() < 0.1:
        names[0] += "9" * 25  # a number no int64 holds
    if names and rng.random() < 0.1:
        names[-1] += "\0"  # a NUL numpy's str arrays would drop
    return names


def test_bulk_name_split_equals_the_regex_split_on_fuzzed_names():
    rng = random.Random(15)
    for _ in range(800):
        names = _names(rng)
        prefixes, numbers = split_frame_names(names)
        expected = [split_frame_name(n) for n in names]
        assert prefixes == [p for p, _ in expected], names
        assert numbers.tolist() == [-1 if n is None else min(n, 2**63 - 1) for _, n in expected], names


def test_bulk_derive_equals_the_per_frame_derive_on_fuzzed_and_real_names():
    rng = random.Random(16)
    for _ in range(800):
        names = _names(rng)
        assert derive_animations(names) == derive_per_frame(names), names
    hundreds = [f"death{100 * g + k}" for g in (1, 2, 3) for k in (1, 2, 3)] + ["pain101", "pain102", "pain101"]
    assert derive_animations(hundreds) == derive_per_frame(hundreds)
    assert derive_animations(hundreds)["death2"] == (3, 5) and "pain1" not in derive_animations(hundreds)
    for path in sorted(REAL_MODELS.glob("*.md2")) if REAL_MODELS.is_dir() else []:
        names = load(path).frame_names
        assert derive_animations(names) == derive_per_frame(names), path.name
