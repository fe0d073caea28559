"""Fuzzing: thousands of mutated and truncated files each load or raise MD2Error, with bounded work and memory.

The work a load may do is bounded by counting, not by the clock (a busy
machine must not fail the suite): lines of popecs.md2 code executed
(``sys.settrace``) and the peak of memory allocated (``tracemalloc``), both
at most a constant plus a multiple of the input's size. A header that claims
more than the file holds (2**31 frames, say) must be refused before anything
of the claimed size is allocated or looped over.
"""
from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import popecs.md2
from tests import load_work
from tests.load_work import Work, WorkBound
from md2_testdata import REAL_MODELS, small_model
from popecs.md2 import MD2Error, load, save
from popecs.md2 import format as fmt

PEAK_BYTES = 64 * 2**20          # the whole fuzz run
LINES_BASE, LINES_PER_BYTE = 300, 1.0      # at most this many popecs.md2 lines per load (~0.3 per byte measured)
MEMORY_BASE, MEMORY_PER_BYTE = 256 * 2**10, 32  # at most this many bytes allocated at the peak (~10 per byte measured)

INTERESTING = [0, 1, -1, 2, 3, 4, 67, 68, 69, 255, 256, 511, 512, 513, 2047, 2048, 2049, 4095, 4096, 4097,
               2**15, 2**16, 2**31 - 1, -2**31, 844121161]



@pytest.fixture(autouse=True, scope="module")
def _warm_kernels() -> None:
    """Load one model first: the GL command kernel's one-time compile (or cache load) is not a load's work."""
    load(save(small_model()))


BOUND = WorkBound(LINES_BASE, LINES_PER_BYTE, MEMORY_BASE, MEMORY_PER_BYTE)


def measured_load(data: bytes) -> tuple[str, Work]:
    """('ok' or 'error', the work done) for loading ``data``; any exception but MD2Error propagates."""
    return load_work.measured_load(load, MD2Error, popecs.md2, data)


def load_or_md2error(data: bytes) -> str:
    """'ok' or 'error', after checking the load's work stayed within the bound for the input's size."""
    return load_work.checked_load(load, MD2Error, popecs.md2, BOUND, data)


def bases() -> list[bytes]:
    out = [save(small_model()), save(small_model(6, 3, stand=2, run=1, skins=("a.pcx", "b\\c.pcx")))]
    weapon = REAL_MODELS / "q2_abm_w_bfg.md2"
    if weapon.is_file():
        out.append(weapon.read_bytes())
    return out


def mutate(data: bytes, rng: np.random.Generator) -> bytes:
    buf = bytearray(data)
    kind = rng.integers(5)
    if kind == 0:  # byte flips in the header
        for _ in range(rng.integers(1, 4)):
            buf[rng.integers(fmt.HEADER_BYTES)] = rng.integers(256)
    elif kind == 1:  # byte flips anywhere in the body
        for _ in range(rng.integers(1, 9)):
            buf[rng.integers(fmt.HEADER_BYTES, len(buf))] = rng.integers(256)
    elif kind == 2:  # truncation at a random point
        return bytes(buf[: rng.integers(len(buf))])
    elif kind == 3:  # an int32 header field overwritten
        field = rng.integers(2, 17)
        value = INTERESTING[rng.integers(len(INTERESTING))] if rng.random() < 0.5 else \
            int(rng.integers(-len(buf), 2 * len(buf)))
        buf[4 * field: 4 * field + 4] = np.int32(value).tobytes()
    else:  # random int32 words in the body (glcmd counts, indices, floats)
        for _ in range(rng.integers(1, 4)):
            at = rng.integers(fmt.HEADER_BYTES, len(buf) - 3)
            value = INTERESTING[rng.integers(len(INTERESTING))]
            buf[at: at + 4] = np.int32(value).tobytes()
    return bytes(buf)


def test_seeded_mutations_load_or_raise_md2error():
    rng = np.random.default_rng(20240601)
    outcomes = {"ok": 0, "error": 0}
    peak = 0
    tracemalloc.start()  # once for the run (measured_load then only resets its peak)
    try:
        for base in bases():
            for _ in range(1200):
                data = mutate(base, rng)
                try:
                    outcome, work = measured_load(data)
                    assert BOUND.allows(work, len(data)), f"{work} is beyond the bound for {len(data)} bytes"
                except Exception as exc:  # report the input that broke the contract
                    header = np.frombuffer(data[:68].ljust(68, b"\0"), "<i4").tolist()
                    pytest.fail(f"{type(exc).__name__}: {exc} (input of {len(data)} bytes, header {header})")
                outcomes[outcome] += 1
                peak = max(peak, work.peak_bytes)
    finally:
        tracemalloc.stop()
    assert peak < PEAK_BYTES, f"peak allocation {peak / 2**20:.1f} MiB"
    assert outcomes["ok"] > 100 and outcomes["error"] > 1000  # both paths were exercised


def test_every_truncation_of_a_small_file():
    data = save(small_model(6, 3, stand=2, run=1))
    for n in range(len(data)):
        assert load_or_md2error(data[:n]) == "error"


_BASE = save(small_model(6, 3, stand=2, run=1))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(st.integers(0, len(_BASE) - 4), st.integers(-2**31, 2**31 - 1)), min_size=1, max_size=4))
def test_hypothesis_int32_overwrites(edits):
    buf = bytearray(_BASE)
    for at, value in edits:
        buf[at: at + 4] = np.int32(value).tobytes()
    load_or_md2error(bytes(buf))


def _header(data: bytes) -> dict[str, int]:
    return dict(zip(fmt.HEADER_FIELDS, np.frombuffer(data[:fmt.HEADER_BYTES], "<i4").tolist(), strict=True))


def _with(data: bytes, **fields: int) -> bytes:
    buf = bytearray(data)
    for name, value in fields.items():
        at = 4 * fmt.HEADER_FIELDS.index(name)
        buf[at: at + 4] = np.int32(value).tobytes()
    return bytes(buf)


CLAIMS = {
    "2**31-1 frames": {"num_frames": 2**31 - 1},
    "the most frames allowed, unbacked": {"num_frames": fmt.MAX_FRAMES},
    "the most vertices allowed, unbacked": {"num_xyz": fmt.MAX_VERTICES,
                                            "framesize": fmt.framesize_for(fmt.MAX_VERTICES)},
    "both, unbacked": {"num_frames": fmt.MAX_FRAMES, "num_xyz": fmt.MAX_VERTICES,
                       "framesize": fmt.framesize_for(fmt.MAX_VERTICES)},
    "2**31-1 texcoords (no engine limit)": {"num_st": 2**31 - 1},
    "2**31-1 glcmd words (no engine limit)": {"num_glcmds": 2**31 - 1},
    "2**31-1 triangles": {"num_tris": 2**31 - 1},
    "2**31-1 skins": {"num_skins": 2**31 - 1},
    "ofs_end 2**31-1": {"ofs_end": 2**31 - 1},
}


@pytest.mark.parametrize("claim", CLAIMS.values(), ids=list(CLAIMS))
def test_a_header_claiming_more_than_the_file_holds_is_refused_before_any_work(claim):
    data = _with(save(small_model(6, 3, stand=2, run=1)), **claim)
    outcome, work = measured_load(data)
    assert outcome == "error", f"{_header(data)} was accepted"
    # refused from the header alone: a few hundred lines, and nothing allocated beyond a copy of the input
    assert work.lines <= LINES_BASE, f"{work.lines} lines of popecs.md2 ran before refusing {claim}"
    assert work.peak_bytes <= 64 * 2**10 + 2 * len(data), f"{work.peak_bytes} bytes allocated before refusing {claim}"


def test_the_work_bound_holds_for_every_real_model():
    """The bound is not so tight that a real model breaks it (the reference models, where ../shared has them)."""
    models = sorted(REAL_MODELS.glob("*.md2")) if REAL_MODELS.is_dir() else []
    datas = [save(small_model()), save(small_model(6, 3, stand=2, run=1)), *(p.read_bytes() for p in models)]
    for data in datas:
        assert load_or_md2error(data) == "ok"
