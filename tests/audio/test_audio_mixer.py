"""The mixer's laws: gain and master volume scale, pitch changes length and frequency by its rate, mute is silence."""
import math

import numpy as np
import pytest

from popecs.audio import RATE, Mixer, MixSettings, voice
from popecs.audio.player import rate_factor


def tone(hz: float, seconds: float) -> np.ndarray:
    t = np.arange(round(seconds * RATE)) / RATE
    return (0.5 * np.sin(2 * np.pi * hz * t)).astype(np.float32)


def dominant_hz(samples: np.ndarray) -> float:
    spectrum = np.abs(np.fft.rfft(samples * np.hanning(len(samples))))
    return float(np.argmax(spectrum) * RATE / len(samples))


@pytest.mark.parametrize("rate", [0.5, 0.8, 1.0, 1.25, 2.0])
def test_a_voice_at_rate_r_lasts_1_over_r_and_sounds_r_times_higher(rate):
    src = tone(440.0, 0.5)
    out = voice(src, 1.0, rate)
    assert len(out) == math.floor((len(src) - 1) / rate) + 1
    assert abs(dominant_hz(out) - 440.0 * rate) < 3.0
    assert out.dtype == np.float32


def test_gain_multiplies_the_samples():
    src = tone(300.0, 0.1)
    assert np.array_equal(voice(src, 0.25), src * np.float32(0.25))
    assert np.allclose(voice(src, 0.5, 2.0), 0.5 * voice(src, 1.0, 2.0), atol=1e-7)
    with pytest.raises(ValueError, match="rate"):
        voice(src, 1.0, 0.0)


def test_the_pitch_numbers_are_reproducible_spread_and_not_the_worlds():
    a = [rate_factor(3, 1, step, "hop") for step in range(2000)]
    assert a == [rate_factor(3, 1, step, "hop") for step in range(2000)]
    assert all(-1.0 <= u < 1.0 for u in a)
    assert abs(np.mean(a)) < 0.05 and np.std(a) > 0.5
    assert a != [rate_factor(4, 1, step, "hop") for step in range(2000)]
    assert a != [rate_factor(3, 1, step, "bump") for step in range(2000)]


def test_voices_sum_block_by_block_at_the_master_volume():
    settings = MixSettings(volume=0.5)
    mixer = Mixer(settings)
    a, b = np.full(100, 0.2, np.float32), np.full(30, 0.4, np.float32)
    mixer.start(a)
    first = mixer.render(50)
    mixer.start(b)
    second = mixer.render(60)
    assert np.allclose(first, 0.1) and np.allclose(second[:30], 0.3) and np.allclose(second[30:50], 0.1)
    assert np.all(second[50:] == 0.0) and mixer.sounding == 0 and mixer.position == 110


def test_mute_is_silence_and_the_voices_run_on():
    settings = MixSettings()
    mixer = Mixer(settings)
    mixer.start(np.full(100, 0.5, np.float32))
    settings.muted = True
    assert np.all(mixer.render(60) == 0.0)
    settings.muted = False
    assert np.allclose(mixer.render(60)[:40], 0.5)  # where the voice had got to, not from its start


def test_the_mix_clips_and_the_oldest_voice_stops_when_too_many_sound():
    mixer = Mixer(voices=2)
    for level in (0.7, 0.6, 0.5):
        mixer.start(np.full(10, level, np.float32))
    assert mixer.sounding == 2
    assert np.allclose(mixer.render(10), 1.0)  # 0.6 + 0.5 clipped; the 0.7 voice was stopped
    with pytest.raises(ValueError):
        Mixer(voices=0)


def test_a_sound_made_in_python_is_checked_like_the_configurations():
    from popecs.audio import Sound

    tone_ = np.zeros(10, np.float32)
    assert Sound(tone_, gain=0.0, variation=0.5).gain == 0.0
    for bad, words in (({"gain": -1.0}, "gain must be a finite number >= 0"), ({"pitch": 0.0}, "pitch must be"),
                       ({"variation": 1.0}, "variation must be a number in"), ({"cooldown": -0.1}, "cooldown")):
        with pytest.raises(ValueError, match=words):
            Sound(tone_, **bad)
    with pytest.raises(ValueError, match="1-D"):
        Sound(np.zeros((4, 2), np.float32))
