"""Playing the mix on the machine's audio device (miniaudio), or silence and one notice when there is none.

miniaudio tries the system's backends (PulseAudio, ALSA, JACK on Linux;
WASAPI, Core Audio elsewhere); its silent ``null`` backend is used only
when asked for (tests). A machine without a device (CI, a server, a
container) gets silence and one notice per process, never an error. The
native libraries' own complaints while probing (ALSA prints many lines)
are kept off the terminal.
"""
from __future__ import annotations

import atexit
import contextlib
import logging
import os
import sys
import tempfile
import threading
from collections.abc import Callable, Generator, Iterator, Sequence
from typing import Any

import numpy as np

from popecs.audio.mixer import Mixer, MixSettings
from popecs.audio.synth import RATE

log = logging.getLogger("popecs.audio")

#: whether this process already said it has no audio device (it says so once)
_noticed = False


def reset_notice() -> None:
    """Let the next failed device say so again (tests)."""
    global _noticed
    _noticed = False


def notice_once(reason: str, notice: Callable[[str], object] | None = None) -> bool:
    """Say once per process that sound is off because ``reason``; returns whether it was said now."""
    global _noticed
    if _noticed:
        return False
    _noticed = True
    (notice or log.warning)(f"no audio device ({reason}): playing without sound")
    return True


@contextlib.contextmanager
def _quiet_stderr() -> Iterator[None]:
    """Send what native code writes to file descriptor 2 elsewhere for a moment (ALSA's probing chatter)."""
    try:
        fd = sys.stderr.fileno()
    except (AttributeError, OSError, ValueError):  # a replaced stderr (pytest's capture): nothing to hide
        yield
        return
    sys.stderr.flush()
    saved = os.dup(fd)
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), fd)
        try:
            yield
        finally:
            os.dup2(saved, fd)
            os.close(saved)


def open_device(backends: Sequence[str] | None = None, rate: int = RATE, buffer_ms: int = 30) -> Any:
    """A started-later miniaudio PlaybackDevice (mono float32 at ``rate``); raises OSError when none opens.

    ``backends`` are miniaudio backend names ("pulseaudio", "alsa", "null" ...);
    None: every real backend this miniaudio has (not "null").
    """
    try:
        import miniaudio
    except ImportError as exc:  # pragma: no cover - a runtime dependency
        raise OSError(f"miniaudio is not installed: {exc}") from None
    if backends is None:
        chosen = [b for b in miniaudio.get_enabled_backends()
                  if b not in (miniaudio.Backend.NULL, miniaudio.Backend.CUSTOM)]
    else:
        chosen = []
        for name in backends:
            try:
                chosen.append(miniaudio.Backend[name.upper()])
            except KeyError:
                raise OSError(f"unknown audio backend {name!r}; miniaudio has: "
                              f"{', '.join(b.name.lower() for b in miniaudio.Backend)}") from None
    if not chosen:
        raise OSError("miniaudio has no audio backend here")
    try:
        with _quiet_stderr():
            return miniaudio.PlaybackDevice(output_format=miniaudio.SampleFormat.FLOAT32, nchannels=1,
                                            sample_rate=rate, buffersize_msec=buffer_ms, backends=chosen,
                                            app_name="popecs")
    except miniaudio.MiniaudioError as exc:
        raise OSError(f"miniaudio: {' '.join(str(a) for a in exc.args)}") from None


class LiveOutput:
    """The mix played as it happens: voices start now, and the device's thread pulls the mixed blocks.

    Without a device it is silent (``playing`` is False) after one notice.
    ``device_factory`` (tests) replaces :func:`open_device`.
    """

    def __init__(self, settings: MixSettings | None = None, *, voices: int = 16, backends: Sequence[str] | None = None,
                 notice: Callable[[str], object] | None = None,
                 device_factory: Callable[[], Any] | None = None) -> None:
        self.mixer = Mixer(settings, voices)
        self._lock = threading.Lock()
        self.device: Any = None
        self.reason = ""
        self._backend = ""
        try:
            self.device = (device_factory or (lambda: open_device(backends)))()
            self._backend = str(getattr(self.device, "backend", ""))
            stream = self._stream()
            next(stream)
            self.device.start(stream)
            atexit.register(self.close)  # a run that ends by an error still stops the device's thread
        except OSError as exc:
            self.device = None
            self.reason = str(exc)
            notice_once(self.reason, notice)

    @property
    def playing(self) -> bool:
        """Whether sound goes to a device."""
        return self.device is not None

    @property
    def backend(self) -> str:
        """The backend of the device it opened ("" when none opened), kept after :meth:`close`."""
        return self._backend

    def _stream(self) -> Generator[bytes, int, None]:
        count = yield b""
        while True:
            with self._lock:
                block = self.mixer.render(int(count))
            count = yield block.tobytes()

    def play(self, samples: np.ndarray, step: int = 0) -> None:
        """Start a voice now (nothing without a device)."""
        if self.device is not None:
            with self._lock:
                self.mixer.start(samples)

    def close(self) -> None:
        """Stop and release the device (again: nothing)."""
        if self.device is not None:
            with contextlib.suppress(Exception):
                self.device.close()
            self.device = None
            atexit.unregister(self.close)
