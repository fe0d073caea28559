"""The effects popecs makes itself: rebuilt byte for byte, as the content build writes them, and sane."""
import importlib.util
from pathlib import Path

import numpy as np
import pytest

from popecs.audio import EFFECTS, RATE, decode
from popecs.audio import synth

CONTENT = Path(__file__).resolve().parents[2] / "content"


def build_module():
    spec = importlib.util.spec_from_file_location("build_content", CONTENT / "build_content.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_content_build_rewrites_the_committed_sounds_exactly(tmp_path):
    paths = build_module().build_sounds(tmp_path / "sounds")
    assert sorted(p.name for p in paths) == sorted(f"{name}.wav" for name in EFFECTS)
    assert sorted(p.name for p in (CONTENT / "sounds").iterdir()) == sorted(p.name for p in paths)
    for path in paths:
        assert path.read_bytes() == (CONTENT / "sounds" / path.name).read_bytes(), path.name


def test_the_whole_content_build_puts_the_sounds_beside_the_models(tmp_path):
    build_module().main(tmp_path / "models", progress=False)
    assert {p.name for p in (tmp_path / "sounds").iterdir()} == {f"{name}.wav" for name in EFFECTS}


def test_the_sine_is_close_and_made_of_basic_arithmetic_only():
    x = np.linspace(-2.0, 2.0, 40_001)
    assert np.abs(synth.sine(x) - np.sin(2 * np.pi * x)).max() < 0.0015
    assert np.array_equal(synth.noise(1000, 5), synth.noise(1000, 5))
    assert not np.array_equal(synth.noise(1000, 5), synth.noise(1000, 6))
    n = synth.noise(100_000, 1)
    assert -1.0 <= n.min() < -0.99 and 0.99 < n.max() < 1.0 and abs(n.mean()) < 0.01


@pytest.mark.parametrize("name", sorted(EFFECTS))
def test_each_effect_is_a_short_loud_enough_unclipped_sound(name):
    samples = EFFECTS[name]()
    assert 0.05 * RATE < len(samples) < 1.2 * RATE
    assert np.abs(samples).max() <= 1.0 + 1e-9
    assert np.abs(samples).max() > 0.3
    assert abs(samples[-1]) < 0.05  # it fades out: no click at the end
    # the file is those samples, rounded to 16 bits
    assert np.array_equal(decode(CONTENT / "sounds" / f"{name}.wav"),
                          synth.to_pcm16(samples).astype(np.float32) / np.float32(32768))
