"""Fuzzing: thousands of mutated and truncated files each load or raise MD2Error, quickly and in bounded memory."""
from __future__ import annotations

import time
import tracemalloc

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from md2_testdata import REAL_MODELS, small_model
from popecs.md2 import MD2Error, load, save
from popecs.md2 import format as fmt

PER_FILE_SECONDS = 0.5
PEAK_BYTES = 64 * 2**20

INTERESTING = [0, 1, -1, 2, 3, 4, 67, 68, 69, 255, 256, 511, 512, 513, 2047, 2048, 2049, 4095, 4096, 4097,
               2**15, 2**16, 2**31 - 1, -2**31, 844121161]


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


def load_or_md2error(data: bytes) -> str:
    """'ok' or 'error'; any other exception fails the test with the input's size."""
    start = time.perf_counter()
    try:
        load(data)
        outcome = "ok"
    except MD2Error as exc:
        assert str(exc)
        outcome = "error"
    elapsed = time.perf_counter() - start
    assert elapsed < PER_FILE_SECONDS, f"a {len(data)}-byte input took {elapsed:.2f}s"
    return outcome


def test_seeded_mutations_load_or_raise_md2error():
    rng = np.random.default_rng(20240601)
    outcomes = {"ok": 0, "error": 0}
    tracemalloc.start()
    try:
        for base in bases():
            for _ in range(1200):
                data = mutate(base, rng)
                try:
                    outcomes[load_or_md2error(data)] += 1
                except Exception as exc:  # report the input that broke the contract
                    header = np.frombuffer(data[:68].ljust(68, b"\0"), "<i4").tolist()
                    pytest.fail(f"{type(exc).__name__}: {exc} (input of {len(data)} bytes, header {header})")
        peak = tracemalloc.get_traced_memory()[1]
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
