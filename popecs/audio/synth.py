"""Sound effects the project makes itself: chiptune-style blips, sweeps, chords and noise bursts.

Every effect is built from sums, products and quotients of float64 numbers
(no library sine, exponential or random generator, whose last bits may
differ between machines and versions), then rounded to 16-bit samples, so
:func:`write_effects` writes the same bytes on every machine:
``content/build_content.py`` uses it to make ``content/sounds/*.wav``.
"""
from __future__ import annotations

import wave
from collections.abc import Callable
from pathlib import Path

import numpy as np

#: samples per second of the effects (and of popecs' mixer)
RATE = 44100


def _times(seconds: float, rate: int = RATE) -> np.ndarray:
    return np.arange(round(seconds * rate), dtype=np.float64) / rate


def sine(phase: np.ndarray) -> np.ndarray:
    """sin(2 pi phase) to within 0.1 %, from a parabola (basic arithmetic only: the same bits everywhere)."""
    x = phase - np.floor(phase)                 # [0, 1)
    t = 2.0 * x - np.floor(2.0 * x)             # position within the half cycle
    y = 4.0 * t * (1.0 - t)                     # a parabola through the half sine's ends and peak
    y = 0.225 * (y * y - y) + y                 # the classic correction: max error about 0.001
    out: np.ndarray = np.where(x < 0.5, y, -y)
    return out


def square(phase: np.ndarray, duty: float = 0.5) -> np.ndarray:
    """A square wave of ``phase`` cycles (+1 for the first ``duty`` of each cycle, else -1)."""
    x = phase - np.floor(phase)
    out: np.ndarray = np.where(x < duty, 1.0, -1.0)
    return out


def noise(count: int, seed: int) -> np.ndarray:
    """``count`` samples of white noise in [-1, 1): splitmix64 of the sample index (integer arithmetic)."""
    with np.errstate(over="ignore"):
        z = (np.arange(count, dtype=np.uint64) + np.uint64(seed) * np.uint64(0x9E3779B97F4A7C15))
        z = z * np.uint64(0x9E3779B97F4A7C15)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        z = z ^ (z >> np.uint64(31))
    return (z >> np.uint64(11)).astype(np.float64) * (2.0 / 2.0 ** 53) - 1.0


def envelope(t: np.ndarray, seconds: float, attack: float = 0.005, power: int = 2) -> np.ndarray:
    """A linear attack of ``attack`` s, then a decay to zero at ``seconds``: (1 - u) ** power (by multiplying)."""
    rise = np.minimum(1.0, t / attack) if attack > 0 else np.ones_like(t)
    u = np.clip((t - attack) / max(seconds - attack, 1e-9), 0.0, 1.0)
    fall = np.ones_like(t)
    for _ in range(power):
        fall = fall * (1.0 - u)
    return np.asarray(rise * fall, dtype=np.float64)


def sweep(f0: float, f1: float, seconds: float) -> tuple[np.ndarray, np.ndarray]:
    """(times, phase in cycles) of a tone gliding linearly from ``f0`` to ``f1`` Hz over ``seconds``."""
    t = _times(seconds)
    return t, f0 * t + (f1 - f0) * t * t / (2.0 * seconds)


def smooth(x: np.ndarray, width: int) -> np.ndarray:
    """A moving average over ``width`` samples (a gentle low-pass; a sequential sum, the same everywhere)."""
    c = np.concatenate([[0.0], np.cumsum(x)])
    out = np.empty_like(x)
    lo = np.maximum(np.arange(len(x)) - width + 1, 0)
    out[:] = (c[np.arange(len(x)) + 1] - c[lo]) / (np.arange(len(x)) + 1 - lo)
    return out


def notes(freqs: list[float], seconds: list[float], tone: Callable[[np.ndarray], np.ndarray],
          power: int = 2) -> np.ndarray:
    """One note after another, each with its own envelope."""
    parts = []
    for f, s in zip(freqs, seconds, strict=True):
        t = _times(s)
        parts.append(tone(f * t) * envelope(t, s, power=power))
    return np.concatenate(parts)


def _soft_square(phase: np.ndarray) -> np.ndarray:
    return 0.6 * sine(phase) + 0.4 * square(phase)


def hop() -> np.ndarray:
    """A short upward blip."""
    t, ph = sweep(320.0, 760.0, 0.11)
    return np.asarray(0.8 * _soft_square(ph) * envelope(t, 0.11, power=1), dtype=np.float64)


def jump() -> np.ndarray:
    """A longer, higher upward glide (leaving the ground)."""
    t, ph = sweep(240.0, 980.0, 0.18)
    return np.asarray(0.8 * _soft_square(ph) * envelope(t, 0.18), dtype=np.float64)


def score() -> np.ndarray:
    """A coin: two quick rising notes (B5, E6)."""
    return 0.7 * notes([987.77, 1318.51], [0.06, 0.2], _soft_square)


def bump() -> np.ndarray:
    """A soft low thud: a falling low tone with a little filtered noise."""
    t, ph = sweep(150.0, 55.0, 0.14)
    thud = sine(ph) + 0.5 * smooth(noise(len(t), 7), 12)
    return np.asarray(0.75 * thud * envelope(t, 0.14, attack=0.002), dtype=np.float64)


def hit() -> np.ndarray:
    """A bonk: a falling square tone over noise (Pop's "BONK" for player damage)."""
    t, ph = sweep(420.0, 110.0, 0.22)
    tone = 0.7 * square(ph, 0.3) + 0.3 * smooth(noise(len(t), 11), 4)
    return np.asarray(0.75 * tone * envelope(t, 0.22, attack=0.002), dtype=np.float64)


def pickup() -> np.ndarray:
    """A sparkle: a quick rising arpeggio (C6, E6, G6, C7)."""
    return 0.6 * notes([1046.5, 1318.51, 1567.98, 2093.0], [0.04, 0.04, 0.04, 0.12], sine)


def fire() -> np.ndarray:
    """A laser: a fast falling square sweep."""
    t, ph = sweep(1500.0, 260.0, 0.16)
    return np.asarray(0.5 * square(ph, 0.25) * envelope(t, 0.16, attack=0.001), dtype=np.float64)


def explode() -> np.ndarray:
    """An explosion: low-passed noise with a long decay and a low rumble."""
    t = _times(0.7)
    rumble = sine(60.0 * t - 20.0 * t * t)
    burst = smooth(noise(len(t), 3), 24) * 3.0 + 0.4 * rumble
    return np.asarray(np.clip(0.8 * burst * envelope(t, 0.7, attack=0.003, power=3), -1.0, 1.0), dtype=np.float64)


def game_over() -> np.ndarray:
    """A falling three-note phrase (G4, E4, C4), the last held."""
    return 0.7 * notes([392.0, 329.63, 261.63], [0.22, 0.22, 0.6], _soft_square)


def restart() -> np.ndarray:
    """A rising arpeggio (C5, E5, G5, C6): here we go again."""
    return 0.6 * notes([523.25, 659.25, 783.99, 1046.5], [0.07, 0.07, 0.07, 0.2], _soft_square)


def fanfare() -> np.ndarray:
    """A little fanfare (G5, G5, C6 held): a goal reached (Ballworld's hoop)."""
    return 0.65 * notes([783.99, 783.99, 1046.5], [0.09, 0.09, 0.45], _soft_square, power=1)


#: effect name -> the function that makes its samples (float64 in [-1, 1], RATE per second)
EFFECTS: dict[str, Callable[[], np.ndarray]] = {
    "hop": hop, "jump": jump, "score": score, "bump": bump, "hit": hit, "pickup": pickup, "fire": fire,
    "explode": explode, "game_over": game_over, "restart": restart, "fanfare": fanfare,
}


def to_pcm16(samples: np.ndarray) -> np.ndarray:
    """Float samples in [-1, 1] as 16-bit integers (clipped, rounded half to even)."""
    return np.asarray(np.round(np.clip(samples, -1.0, 1.0) * 32767.0), dtype="<i2")


def write_wav(path: str | Path, samples: np.ndarray, rate: int = RATE) -> Path:
    """Write mono float samples as a 16-bit PCM WAV file; returns the path."""
    path = Path(path)
    with wave.open(str(path), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(rate)
        out.writeframes(to_pcm16(samples).tobytes())
    return path


def write_effects(folder: str | Path, names: list[str] | None = None) -> list[Path]:
    """Write each effect (all of :data:`EFFECTS` by default) as ``folder/NAME.wav``; returns the paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    return [write_wav(folder / f"{name}.wav", EFFECTS[name]()) for name in (names or list(EFFECTS))]
