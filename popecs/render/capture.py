"""Screenshots and recordings of a Surface, written with Pillow; formats chosen by the file's extension.

Screenshots: ``.png``, ``.jpg``/``.jpeg`` (saved as RGB), ``.webp``.
:func:`screenshot` with no path (the window's F12) names a new file that
never overwrites an earlier one.

Recordings (:class:`Recorder`): ``.gif``, animated ``.webp``, ``.png`` (an
animated PNG, APNG), or a folder of numbered PNGs when the path ends in
``/``. Each frame is stamped with the time it was shown, so the frame
durations written add up to the time recorded (GIF durations are whole
centiseconds: they are rounded along the running total, never each on its
own). :func:`record_problem` and :func:`screenshot_problem` say, before a
run starts, why a path would not work.
"""
from __future__ import annotations

import os
import time
from pathlib import Path
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from popecs.render.context import Surface

if TYPE_CHECKING:
    from PIL import Image

#: screenshot extension -> Pillow format
SCREENSHOT_FORMATS = {".png": "PNG", ".jpg": "JPEG", ".jpeg": "JPEG", ".webp": "WEBP"}
#: recording extension -> Pillow format (plus a folder of PNGs for a path ending in "/")
RECORDING_FORMATS = {".gif": "GIF", ".webp": "WEBP", ".png": "PNG"}
#: the shortest frame a GIF viewer honours: browsers show 0 or 1 centisecond frames for 10 cs
GIF_MIN_CENTISECONDS = 2


def supported_screenshots() -> str:
    """The screenshot formats, for messages: ``.png, .jpg, .jpeg, .webp``."""
    return ", ".join(SCREENSHOT_FORMATS)


def supported_recordings() -> str:
    """The recording formats, for messages."""
    return ".gif, .webp (animated), .png (APNG), or a folder of PNG frames (a path ending in /)"


def screenshot_problem(path: str | os.PathLike[str]) -> str | None:
    """Why ``path`` is not a screenshot name this module can write (its extension), or None when it is."""
    suffix = Path(path).suffix.lower()
    if str(path).endswith(("/", os.sep)) or suffix not in SCREENSHOT_FORMATS:
        shown = f"'{suffix}'" if suffix else "no extension"
        return f"unsupported image format ({shown}); supported: {supported_screenshots()}"
    return None


def record_problem(path: str | os.PathLike[str]) -> str | None:
    """Why ``path`` is not a recording this module can write (its extension), or None when it is."""
    if str(path).endswith(("/", os.sep)):
        return None
    suffix = Path(path).suffix.lower()
    if suffix not in RECORDING_FORMATS:
        shown = f"'{suffix}'" if suffix else "no extension"
        return f"unsupported recording format ({shown}); supported: {supported_recordings()}"
    return None


def save_image(rgba: np.ndarray, path: str | os.PathLike[str]) -> Path:
    """Write an (h, w, 4) uint8 image to ``path`` in the format its extension names (JPEG as RGB)."""
    from PIL import Image

    path = Path(path)
    problem = screenshot_problem(path)
    if problem:
        raise ValueError(f"{path}: {problem}")
    fmt = SCREENSHOT_FORMATS[path.suffix.lower()]
    image = Image.fromarray(np.ascontiguousarray(rgba, dtype=np.uint8), "RGBA")
    if fmt == "JPEG":
        image = image.convert("RGB")
    path.parent.mkdir(parents=True, exist_ok=True)
    image.save(path, format=fmt, **({"quality": 92} if fmt == "JPEG" else {}))
    return path


def unused_path(path: str | os.PathLike[str]) -> Path:
    """``path`` itself when no file has that name, else ``stem-2.ext``, ``stem-3.ext`` ... (the first free one)."""
    path = Path(path)
    candidate, n = path, 1
    while candidate.exists():
        n += 1
        candidate = path.with_name(f"{path.stem}-{n}{path.suffix}")
    return candidate


def screenshot(surface: Surface, path: str | os.PathLike[str] | None = None,
               folder: str | os.PathLike[str] = ".") -> Path:
    """Save ``surface``'s pixels; returns the path written.

    With no ``path`` the file is ``folder/screenshot-<date>-<time>.png``,
    with ``-2``, ``-3`` ... added when that name is taken: a screenshot never
    overwrites another, however quickly they are taken.
    """
    if path is None:
        path = unused_path(Path(folder) / f"screenshot-{time.strftime('%Y%m%d-%H%M%S')}.png")
    return save_image(surface.read_pixels(), path)


def centisecond_durations(times: np.ndarray, end: float,
                          minimum: int = GIF_MIN_CENTISECONDS) -> tuple[np.ndarray, np.ndarray]:
    """(indices of frames to keep, their durations in centiseconds) for frames shown from ``times`` to ``end``.

    Each frame's start is rounded to the centisecond on the running total, so
    the durations add up to ``end - times[0]`` within half a centisecond;
    frames that would last less than ``minimum`` centiseconds are left out
    (their time goes to the frame before), as GIF viewers can't show them.
    """
    starts = np.round((np.asarray(times, dtype=np.float64) - times[0]) * 100.0).astype(np.int64)
    total = round((end - times[0]) * 100.0)
    keep = [0]
    for i in range(1, len(starts)):  # one pass over the recorded frames when saving, not per game frame
        if starts[i] - starts[keep[-1]] >= minimum and total - starts[i] >= minimum:
            keep.append(i)
    kept = np.asarray(keep)
    bounds = np.append(starts[kept], max(total, starts[kept[-1]] + 1))
    return kept, np.diff(bounds)


def millisecond_durations(times: np.ndarray, end: float) -> np.ndarray:
    """Durations in whole milliseconds, rounded along the running total so they add up to ``end - times[0]``."""
    stamps = np.round((np.append(np.asarray(times, dtype=np.float64), end) - times[0]) * 1000.0).astype(np.int64)
    durations: np.ndarray = np.maximum(np.diff(stamps), 1)
    return durations


class Recorder:
    """Frames grabbed from a Surface, written as an animated GIF, WebP, APNG or a folder of PNGs.

    The format is ``path``'s extension (see :data:`RECORDING_FORMATS`); a path
    ending in ``/`` (or, from Python, one without an extension, or
    ``folder=True``) is a folder of ``frame_00000.png`` ... The command line
    is stricter (:func:`record_problem`: a folder must end in ``/``). ``add(surface,
    at=seconds)`` stamps each frame with the time it appears; ``save(end=)``
    gives the last frame the time up to ``end``. Without stamps frames are
    ``1/fps`` apart. ``max_frames`` bounds memory (later frames are dropped
    and counted in ``dropped``; the recording then ends where the first was
    dropped); ``scale`` < 1 keeps smaller frames (a 0.5 recording of 1280x720
    holds 640x360 RGB, a sixteenth of the memory of full RGBA).
    """

    def __init__(self, path: str | os.PathLike[str], fps: float = 30.0, max_frames: int = 600, scale: float = 1.0, *,
                 folder: bool | None = None) -> None:
        if not 0 < scale <= 1:
            raise ValueError(f"recording scale must be in (0, 1], got {scale!r}")
        if folder is None:  # a Path can't end in "/": from Python, a name without an extension is a folder too
            folder = str(path).endswith(("/", os.sep)) or not Path(path).suffix
        problem = None if folder else record_problem(path)
        if problem:
            raise ValueError(f"{path}: {problem}")
        self.is_folder = bool(folder)
        self.path = Path(path)
        self.fps = float(fps)
        self.max_frames = int(max_frames)
        self.scale = float(scale)
        self.frames: list[np.ndarray] = []
        self.times: list[float] = []
        self.dropped = 0
        self._cut_at: float | None = None

    def add(self, surface: Surface, at: float | None = None) -> None:
        """Grab the surface's current pixels as the next frame, shown from time ``at`` (seconds)."""
        if len(self.frames) >= self.max_frames:  # don't even read the pixels back
            self._drop(at)
            return
        self.add_pixels(surface.read_pixels(), at)

    def _drop(self, at: float | None) -> None:
        if self._cut_at is None:
            self._cut_at = at if at is not None else len(self.frames) / self.fps
        self.dropped += 1

    def add_pixels(self, rgba: np.ndarray, at: float | None = None) -> None:
        """Add an (h, w, 4) uint8 image as the next frame, shown from time ``at`` (default: 1/fps after the last)."""
        if len(self.frames) >= self.max_frames:
            self._drop(at)
            return
        if at is None:
            at = self.times[-1] + 1.0 / self.fps if self.times else 0.0
        elif self.times and at < self.times[-1]:
            raise ValueError(f"recording frame times must not go back: {at} after {self.times[-1]}")
        rgb = np.asarray(rgba, dtype=np.uint8)[..., :3]
        if self.scale != 1.0:
            from PIL import Image

            h, w = rgb.shape[:2]
            size = (max(1, round(w * self.scale)), max(1, round(h * self.scale)))
            rgb = np.asarray(Image.fromarray(np.ascontiguousarray(rgb), "RGB").resize(size, Image.Resampling.BILINEAR))
        self.frames.append(np.ascontiguousarray(rgb))
        self.times.append(float(at))

    def duration(self, end: float | None = None) -> float:
        """Seconds the recording lasts when saved with ``end`` (default: one 1/fps frame after the last)."""
        if not self.times:
            return 0.0
        return self._end(end) - self.times[0]

    def _end(self, end: float | None) -> float:
        if end is None:
            end = self.times[-1] + 1.0 / self.fps
        if self._cut_at is not None:
            end = min(end, self._cut_at)
        return max(end, self.times[-1])

    def save(self, end: float | None = None, *, progress: bool | None = None) -> Path:
        """Write the frames (the last one lasting until ``end`` seconds); returns the file or folder.

        ``progress`` shows a bar on stderr while encoding (None: when it is a
        terminal and not quiet; see popecs.loop.progress).
        """
        from PIL import Image

        from popecs.loop.progress import progress as bar

        if not self.frames:
            raise ValueError(f"nothing to write to {self.path}: no frames were recorded")
        stop = self._end(end)
        times = np.asarray(self.times)
        if self.is_folder:
            self.path.mkdir(parents=True, exist_ok=True)
            for i, f in enumerate(bar(self.frames, desc=f"writing {self.path}", unit="frame", enabled=progress)):
                Image.fromarray(f, "RGB").save(self.path / f"frame_{i:05d}.png")
            return self.path
        fmt = RECORDING_FORMATS[self.path.suffix.lower()]
        if fmt == "GIF":
            kept, durations = centisecond_durations(times, stop)
            durations = durations * 10  # Pillow takes milliseconds and writes centiseconds
        else:
            kept, durations = np.arange(len(self.frames)), millisecond_durations(times, stop)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        encoding = bar(total=len(kept), desc=f"encoding {self.path.name}", unit="frame", enabled=progress)
        frames = _EncodingFrames(self.frames, kept[1:], encoding)
        options = {"lossless": False, "quality": 80} if fmt == "WEBP" else {}
        try:
            Image.fromarray(self.frames[kept[0]], "RGB").save(
                self.path, format=fmt, save_all=True, append_images=frames,
                duration=[int(d) for d in durations], loop=0, **options)
        finally:
            encoding.close()
        return self.path


class _EncodingFrames:
    """The frames after the first as Pillow images, made as the encoder asks for them, moving ``bar`` along.

    Re-iterable (Pillow's APNG writer walks the frames twice): each walk
    sets the bar to the position of the frame the encoder is on.
    """

    def __init__(self, frames: list[np.ndarray], indices: np.ndarray, bar: Any) -> None:
        self.frames, self.indices, self.bar = frames, indices, bar

    def __len__(self) -> int:
        return len(self.indices)

    def __iter__(self) -> Iterator[Image.Image]:
        from PIL import Image

        for done, i in enumerate(self.indices, 1):  # frame 0 (the first) is written before these
            self.bar.update(done - self.bar.n)  # back to the start on a second walk
            yield Image.fromarray(self.frames[i], "RGB")
        self.bar.update(self.bar.total - self.bar.n)


def record(surface: Surface, draw_frame: Callable[[int], None], frames: int, path: str | os.PathLike[str],
           fps: float = 30.0) -> Path:
    """Call ``draw_frame(i)`` for i in range(frames), grabbing each, and write them to ``path``."""
    rec = Recorder(path, fps=fps, max_frames=frames)
    for i in range(frames):
        draw_frame(i)
        rec.add(surface, at=i / fps)
    return rec.save(end=frames / fps)
