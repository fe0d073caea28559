"""Sound files in: .wav, .ogg (Vorbis), .flac and .mp3, decoded by miniaudio to mono float samples at RATE."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from popecs.audio.synth import RATE

#: the file types a [sounds] entry may name
SUPPORTED = (".wav", ".ogg", ".flac", ".mp3")


class SoundFileError(ValueError):
    """A sound file that can't be used: an unsupported type, or one that can't be read or decoded."""


_CACHE: dict[tuple[str, int, int], np.ndarray] = {}


def decode(path: str | Path, rate: int = RATE) -> np.ndarray:
    """The file's samples as a read-only float32 array: mono (channels averaged), ``rate`` per second.

    miniaudio decodes every supported type and resamples; the result is
    kept (per path, size and modification time), so a restart or a second
    game costs nothing.
    """
    path = Path(path)
    if path.suffix.lower() not in SUPPORTED:
        raise SoundFileError(f"{path}: unsupported sound type {path.suffix or '(none)'!r}; "
                             f"expected one of {', '.join(SUPPORTED)}")
    try:
        stat = path.stat()
    except OSError as exc:
        raise SoundFileError(f"{path}: cannot read it: {exc.strerror or exc}") from None
    key = (f"{path.resolve()}@{rate}", stat.st_size, stat.st_mtime_ns)
    cached = _CACHE.get(key)
    if cached is not None:
        return cached
    import miniaudio

    try:
        decoded = miniaudio.decode_file(str(path), output_format=miniaudio.SampleFormat.FLOAT32, nchannels=1,
                                        sample_rate=rate)
    except (miniaudio.DecodeError, miniaudio.MiniaudioError) as exc:
        raise SoundFileError(f"{path}: cannot decode it as {path.suffix.lower()[1:]} audio: {exc}") from None
    samples = np.asarray(decoded.samples, dtype=np.float32)
    if not len(samples):
        raise SoundFileError(f"{path}: has no samples")
    samples.flags.writeable = False
    _CACHE[key] = samples
    return samples
