"""Mixing: voices (a sound at a gain and playback rate) summed into blocks, at a master volume, mutable.

A :class:`Mixer` is a cursor over an endless stream of samples: ``start``
puts a voice at the cursor, ``render(n)`` sums the sounding voices into
the next ``n`` samples and moves on. The live device pulls blocks from
one (in its own thread), and :class:`SoundTrack` pulls them step by step
into a WAV file, so the same mixing serves both. All of it is numpy over
whole voices; the loops are bounded by the voices sounding (``voices``).
"""
from __future__ import annotations

import math
import threading
import wave
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from popecs.audio.synth import RATE, to_pcm16


@dataclass
class MixSettings:
    """What every output of a game shares: the master volume (0 to 1) and mute."""

    volume: float = 1.0
    muted: bool = False


def voice(samples: np.ndarray, gain: float = 1.0, rate: float = 1.0) -> np.ndarray:
    """``samples`` played ``rate`` times as fast (higher and shorter for rate > 1), at ``gain``: float32.

    Output sample k is the input at position ``k * rate``, linearly
    interpolated, so a sound of n samples lasts ``floor((n - 1) / rate) + 1``
    samples and every frequency in it is multiplied by ``rate``.
    """
    samples = np.asarray(samples, dtype=np.float32)
    if not (math.isfinite(rate) and rate > 0):
        raise ValueError(f"a voice's rate must be a finite number > 0, got {rate!r}")
    if rate == 1.0:
        out = samples * np.float32(gain)
    else:
        n_out = math.floor((len(samples) - 1) / rate) + 1
        at = np.arange(n_out, dtype=np.float64) * rate
        out = (np.interp(at, np.arange(len(samples), dtype=np.float64), samples) * gain).astype(np.float32)
    return np.asarray(out, dtype=np.float32)


class Mixer:
    """Voices started at a cursor, summed block by block; at most ``voices`` sound at once (the oldest stop)."""

    def __init__(self, settings: MixSettings | None = None, voices: int = 16) -> None:
        if voices < 1:
            raise ValueError(f"a mixer needs room for at least one voice, got voices={voices}")
        self.settings = settings or MixSettings()
        self.max_voices = int(voices)
        self._voices: list[list[object]] = []  # [samples, position]
        self.position = 0  # samples rendered so far

    @property
    def sounding(self) -> int:
        """How many voices are still sounding."""
        return len(self._voices)

    def start(self, samples: np.ndarray) -> None:
        """Start a voice (from :func:`voice`) at the cursor; the oldest stops when there are too many."""
        if len(samples):
            self._voices.append([samples, 0])
            if len(self._voices) > self.max_voices:
                del self._voices[0]

    def render(self, count: int) -> np.ndarray:
        """The next ``count`` samples (float32 in [-1, 1]): the voices summed, at the volume; silence when muted."""
        out = np.zeros(count, dtype=np.float32)
        keep = []
        for v in self._voices:  # bounded by max_voices
            samples, pos = v
            assert isinstance(samples, np.ndarray) and isinstance(pos, int)
            part = samples[pos:pos + count]
            out[:len(part)] += part
            v[1] = pos + len(part)
            if pos + len(part) < len(samples):
                keep.append(v)
        self._voices = keep
        self.position += count
        if self.settings.muted:
            out[:] = 0.0
        elif self.settings.volume != 1.0:
            out *= np.float32(self.settings.volume)
        np.clip(out, -1.0, 1.0, out=out)
        return out


class SoundTrack:
    """The mixed sound of a run, written step by step to a 16-bit mono WAV file (``--record-audio``).

    Step ``s`` begins at sample ``round((s - start_step) * step * rate)``:
    a sound raised in step s starts exactly there, so the track lines up
    with the run's game time (and a recording of the same run).
    """

    def __init__(self, path: str | Path, *, step: float, start_step: int = 0, settings: MixSettings | None = None,
                 voices: int = 16, rate: int = RATE) -> None:
        self.path = Path(path)
        self.step, self.start_step, self.rate = float(step), int(start_step), int(rate)
        self.mixer = Mixer(settings, voices)
        self._lock = threading.Lock()
        self._out: wave.Wave_write | None = wave.open(str(self.path), "wb")  # noqa: SIM115 - open until close()
        self._out.setnchannels(1)
        self._out.setsampwidth(2)
        self._out.setframerate(self.rate)

    def offset(self, step: int) -> int:
        """The first sample of step ``step``."""
        return math.floor((step - self.start_step) * self.step * self.rate + 0.5)

    def play(self, samples: np.ndarray, step: int) -> None:
        """Start a voice at the beginning of step ``step`` (steps come in order)."""
        with self._lock:
            self._advance(self.offset(step))
            self.mixer.start(samples)

    def flush(self, step: int) -> None:
        """Write the track up to the beginning of step ``step`` now (as loud, or as muted, as it is now)."""
        with self._lock:
            self._advance(self.offset(step))

    def _advance(self, sample: int) -> None:
        count = sample - self.mixer.position
        if count > 0 and self._out is not None:
            self._out.writeframes(to_pcm16(self.mixer.render(count)).tobytes())

    def close(self, end_step: int) -> Path:
        """Write the track up to the beginning of step ``end_step`` and close the file; returns its path."""
        with self._lock:
            if self._out is not None:
                self._advance(self.offset(end_step))
                self._out.close()
                self._out = None
        return self.path

    @property
    def seconds(self) -> float:
        """How long the track written so far lasts."""
        return self.mixer.position / self.rate
