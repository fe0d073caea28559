"""Fuzzing: thousands of mutated and truncated files each load or raise MD3Error, with bounded work and memory.

As for MD2 (tests/md2/test_md2_fuzz.py), the work a load may do is bounded
by counting, not by the clock: lines of popecs.md3 code executed
(``sys.settrace``) and the peak of memory allocated (``tracemalloc``), both
at most a constant plus a multiple of the input's size. A header that claims
more than the file holds must be refused before anything of the claimed size
is allocated or looped over.
"""
from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import popecs.md3
from tests import load_work
from tests.load_work import Work, WorkBound
from md3_testdata import SHARED, real_files, small_model
from popecs.md3 import MD3Error, load, save
from popecs.md3 import format as fmt

PEAK_BYTES = 64 * 2**20
LINES_BASE, LINES_PER_BYTE = 400, 1.0
MEMORY_BASE, MEMORY_PER_BYTE = 256 * 2**10, 32

INTERESTING = [0, 1, -1, 2, 3, 4, 8, 12, 56, 68, 107, 108, 109, 112, 255, 256, 257, 1023, 1024, 1025, 4095, 4096,
               4097, 8191, 8192, 8193, 2**15, 2**16, 2**31 - 1, -2**31, fmt.IDENT]

#: word offsets of the header's int32 fields (ident, version, then flags .. ofs_eof after the 64-byte name)
HEADER_WORDS = [0, 1, *range(18, 27)]
#: word offsets (from a surface's start) of its int32 fields
SURFACE_WORDS = [0, *range(17, 27)]


SMALL_REAL = ["katana_leo.md3", "missile.md3", "r_flag.md3", "bfg.md3", "vwep_hand.md3"]
BOUND = WorkBound(LINES_BASE, LINES_PER_BYTE, MEMORY_BASE, MEMORY_PER_BYTE)


def measured_load(data: bytes) -> tuple[str, Work]:
    """('ok' or 'error', the work done) for loading ``data``; any exception but MD3Error propagates."""
    return load_work.measured_load(load, MD3Error, popecs.md3, data)


def load_or_md3error(data: bytes) -> str:
    """'ok' or 'error', after checking the load's work stayed within the bound for the input's size."""
    return load_work.checked_load(load, MD3Error, popecs.md3, BOUND, data)


def bases() -> list[bytes]:
    triangles_first = small_model(frames=2, tags=1, verts=5)
    for surface in triangles_first.surfaces:
        surface.layout = ("triangles", "shaders", "st", "xyznormal")
    out = [save(small_model()), save(small_model(frames=1, tags=0, verts=4)), save(triangles_first)]
    for relative in real_files():
        if relative.rsplit("/", 1)[-1] in SMALL_REAL:
            out.append((SHARED / relative).read_bytes())
    return out


def surface_starts(data: bytes) -> list[int]:
    """Where each surface of a valid file starts (following the chain)."""
    h = np.frombuffer(data[:fmt.HEADER_BYTES], fmt.HEADER_DTYPE)[0]
    starts, at = [], int(h["ofs_surfaces"])
    for _ in range(int(h["num_surfaces"])):
        starts.append(at)
        at += int(np.frombuffer(data, fmt.SURFACE_DTYPE, 1, at)[0]["ofs_end"])
    return starts


def mutate(data: bytes, starts: list[int], rng: np.random.Generator) -> bytes:
    buf = bytearray(data)
    kind = rng.integers(6)
    value = INTERESTING[rng.integers(len(INTERESTING))] if rng.random() < 0.6 else \
        int(rng.integers(-len(buf), 2 * len(buf)))
    if kind == 0:  # byte flips in the header
        for _ in range(rng.integers(1, 4)):
            buf[rng.integers(fmt.HEADER_BYTES)] = rng.integers(256)
    elif kind == 1:  # byte flips anywhere in the body
        for _ in range(rng.integers(1, 9)):
            buf[rng.integers(fmt.HEADER_BYTES, len(buf))] = rng.integers(256)
    elif kind == 2:  # truncation at a random point
        return bytes(buf[: rng.integers(len(buf))])
    elif kind == 3:  # an int32 header field overwritten
        at = 4 * HEADER_WORDS[rng.integers(len(HEADER_WORDS))]
        buf[at: at + 4] = np.int32(value).tobytes()
    elif kind == 4 and starts:  # an int32 field of a surface header overwritten
        at = starts[rng.integers(len(starts))] + 4 * SURFACE_WORDS[rng.integers(len(SURFACE_WORDS))]
        buf[at: at + 4] = np.int32(value).tobytes()
    else:  # random int32 words in the body (indices, floats, counts)
        for _ in range(rng.integers(1, 4)):
            at = rng.integers(fmt.HEADER_BYTES, len(buf) - 3)
            buf[at: at + 4] = np.int32(INTERESTING[rng.integers(len(INTERESTING))]).tobytes()
    return bytes(buf)


def test_seeded_mutations_load_or_raise_md3error():
    rng = np.random.default_rng(20261216)
    outcomes = {"ok": 0, "error": 0}
    peak = 0
    tracemalloc.start()
    try:
        for base in bases():
            starts = surface_starts(base)
            for _ in range(300):
                data = mutate(base, starts, rng)
                try:
                    outcome, work = measured_load(data)
                    assert BOUND.allows(work, len(data)), f"{work} is beyond the bound for {len(data)} bytes"
                except Exception as exc:  # report the input that broke the contract
                    header = np.frombuffer(data[:108].ljust(108, b"\0"), "<i4").tolist()
                    pytest.fail(f"{type(exc).__name__}: {exc} (input of {len(data)} bytes, header {header})")
                outcomes[outcome] += 1
                peak = max(peak, work.peak_bytes)
    finally:
        tracemalloc.stop()
    assert peak < PEAK_BYTES, f"peak allocation {peak / 2**20:.1f} MiB"
    total = sum(outcomes.values())
    assert outcomes["ok"] > total / 8 and outcomes["error"] > total / 3, outcomes  # both paths were exercised


def test_every_truncation_of_a_small_file():
    data = save(small_model(frames=2, tags=1, verts=4))
    for n in range(len(data)):
        assert load_or_md3error(data[:n]) == "error"


_BASE = save(small_model(frames=2, tags=1, verts=4))


@settings(max_examples=300)
@given(st.lists(st.tuples(st.integers(0, len(_BASE) - 4), st.integers(-2**31, 2**31 - 1)), min_size=1, max_size=4))
def test_hypothesis_int32_overwrites(edits):
    buf = bytearray(_BASE)
    for at, value in edits:
        buf[at: at + 4] = np.int32(value).tobytes()
    load_or_md3error(bytes(buf))


@settings(max_examples=200)
@given(st.integers(0, len(_BASE)), st.lists(st.tuples(st.integers(0, len(_BASE) - 1), st.integers(0, 255)),
                                            max_size=6))
def test_hypothesis_truncations_and_byte_flips(cut, flips):
    buf = bytearray(_BASE)
    for at, value in flips:
        buf[at] = value
    load_or_md3error(bytes(buf[:cut]))


def _with(data: bytes, **fields: int) -> bytes:
    buf = bytearray(data)
    for name, value in fields.items():
        at = fmt.HEADER_DTYPE.fields[name][1]
        buf[at: at + 4] = np.int32(value).tobytes()
    return bytes(buf)


def _with_surface(data: bytes, **fields: int) -> bytes:
    buf = bytearray(data)
    start = surface_starts(data)[0]
    for name, value in fields.items():
        at = start + fmt.SURFACE_DTYPE.fields[name][1]
        buf[at: at + 4] = np.int32(value).tobytes()
    return bytes(buf)


CLAIMS = {
    "2**31-1 frames": ({"num_frames": 2**31 - 1}, {}),
    "the most frames allowed, unbacked": ({"num_frames": fmt.MAX_FRAMES}, {}),
    "the most tags allowed, unbacked": ({"num_tags": fmt.MAX_TAGS}, {}),
    "2**31-1 surfaces (no engine limit enforced)": ({"num_surfaces": 2**31 - 1}, {}),
    "ofs_eof 2**31-1": ({"ofs_eof": 2**31 - 1}, {}),
    "the most vertices allowed, unbacked": ({}, {"num_verts": fmt.MAX_VERTS}),
    "the most triangles allowed, unbacked": ({}, {"num_triangles": fmt.MAX_TRIANGLES}),
    "the most shaders allowed, unbacked": ({}, {"num_shaders": fmt.MAX_SHADERS}),
    "2**31-1 surface frames": ({}, {"num_frames": 2**31 - 1}),
}


@pytest.mark.parametrize("claim", CLAIMS.values(), ids=list(CLAIMS))
def test_a_header_claiming_more_than_the_file_holds_is_refused_before_any_work(claim):
    header, surface = claim
    data = _with_surface(_with(_BASE, **header), **surface) if surface else _with(_BASE, **header)
    outcome, work = measured_load(data)
    assert outcome == "error", f"{claim} was accepted"
    assert work.lines <= LINES_BASE, f"{work.lines} lines of popecs.md3 ran before refusing {claim}"
    assert work.peak_bytes <= 64 * 2**10 + 2 * len(data), f"{work.peak_bytes} bytes allocated before refusing {claim}"


def test_the_work_bound_holds_for_every_real_model():
    """The bound is not so tight that a real model breaks it (where ../shared/md3 has them)."""
    datas = [save(small_model()), *((SHARED / r).read_bytes() for r in real_files())]
    for data in datas:
        assert load_or_md3error(data) == "ok"
