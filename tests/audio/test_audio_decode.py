"""Every sound file type a [sounds] entry may name decodes to mono float samples at 44.1 kHz (miniaudio)."""
from pathlib import Path

import numpy as np
import pytest

from popecs.audio import RATE, SUPPORTED, SoundFileError, decode

DATA = Path(__file__).parent / "data"


def dominant_hz(samples: np.ndarray) -> float:
    spectrum = np.abs(np.fft.rfft(samples * np.hanning(len(samples))))
    return float(np.argmax(spectrum) * RATE / len(samples))


@pytest.mark.parametrize("suffix", SUPPORTED)
def test_each_type_decodes_to_the_same_tone(suffix):
    samples = decode(DATA / f"tone{suffix}")
    assert samples.dtype == np.float32 and samples.ndim == 1
    # a quarter second at 44.1 kHz (the 22.05 kHz file resampled); mp3 adds its encoder's padding
    assert 0.24 * RATE <= len(samples) <= (0.32 if suffix == ".mp3" else 0.26) * RATE
    assert abs(dominant_hz(samples) - 440.0) < 5.0
    peak = np.abs(samples).max()
    assert 0.45 < peak < 0.56, peak  # -6 dB: half of full scale, both channels alike so the mono mix keeps it


def test_decoded_samples_are_kept_and_read_only():
    a = decode(DATA / "tone.wav")
    assert decode(DATA / "tone.wav") is a
    with pytest.raises(ValueError):
        a[0] = 1.0


def test_an_unsupported_type_or_a_broken_file_is_a_sound_file_error(tmp_path):
    text = tmp_path / "notes.txt"
    text.write_text("la la la")
    with pytest.raises(SoundFileError, match=r"unsupported sound type '.txt'.*\.wav, \.ogg, \.flac, \.mp3"):
        decode(text)
    broken = tmp_path / "broken.ogg"
    broken.write_bytes(b"OggS but not really" * 10)
    with pytest.raises(SoundFileError, match="cannot decode it as ogg audio"):
        decode(broken)
    with pytest.raises(SoundFileError, match="cannot read it"):
        decode(tmp_path / "missing.wav")
