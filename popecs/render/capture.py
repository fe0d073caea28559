"""Screenshots and recordings of a Surface, written with Pillow.

:func:`screenshot` saves the current framebuffer as a PNG (the window binds
it to F12). :class:`Recorder` collects frames and writes an animated GIF or
numbered PNG files; :func:`record` drives a draw function for N frames.
"""
from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Callable

import numpy as np

from popecs.render.context import Surface


def screenshot(surface: Surface, path: str | os.PathLike | None = None) -> Path:
    """Save ``surface``'s pixels to ``path`` (default: screenshot-<time>.png); returns the path."""
    if path is None:
        path = Path(f"screenshot-{time.strftime('%Y%m%d-%H%M%S')}.png")
    return surface.save_png(path)


class Recorder:
    """Frames grabbed from a Surface, written as an animated GIF or a folder of PNGs.

    ``path`` ending in ``.gif`` writes one animated GIF at ``fps``; anything
    else is a folder that gets ``frame_00000.png``, ... ``max_frames``
    bounds memory (frames beyond it are dropped and counted in ``dropped``);
    ``scale`` < 1 keeps smaller frames (a 0.5 recording of 1280x720 holds
    640x360 RGB, a sixteenth of the memory of full RGBA).
    """

    def __init__(self, path: str | os.PathLike, fps: float = 30.0, max_frames: int = 600, scale: float = 1.0) -> None:
        if not 0 < scale <= 1:
            raise ValueError(f"recording scale must be in (0, 1], got {scale!r}")
        self.path = Path(path)
        self.fps = float(fps)
        self.max_frames = int(max_frames)
        self.scale = float(scale)
        self.frames: list[np.ndarray] = []
        self.dropped = 0

    def add(self, surface: Surface) -> None:
        """Grab the surface's current pixels as the next frame."""
        self.add_pixels(surface.read_pixels())

    def add_pixels(self, rgba: np.ndarray) -> None:
        """Add an (h, w, 4) uint8 image as the next frame."""
        if len(self.frames) >= self.max_frames:
            self.dropped += 1
            return
        rgb = np.asarray(rgba, dtype=np.uint8)[..., :3]
        if self.scale != 1.0:
            from PIL import Image

            h, w = rgb.shape[:2]
            size = (max(1, round(w * self.scale)), max(1, round(h * self.scale)))
            rgb = np.asarray(Image.fromarray(np.ascontiguousarray(rgb), "RGB").resize(size, Image.BILINEAR))
        self.frames.append(np.ascontiguousarray(rgb))

    def save(self) -> Path:
        """Write the frames; returns the GIF path or the PNG folder."""
        from PIL import Image

        if not self.frames:
            raise ValueError(f"nothing to write to {self.path}: no frames were recorded")
        if self.path.suffix.lower() == ".gif":
            self.path.parent.mkdir(parents=True, exist_ok=True)
            images = [Image.fromarray(f, "RGB") for f in self.frames]
            images[0].save(self.path, save_all=True, append_images=images[1:],
                           duration=max(1, round(1000.0 / self.fps)), loop=0)
            return self.path
        self.path.mkdir(parents=True, exist_ok=True)
        for i, f in enumerate(self.frames):
            Image.fromarray(f, "RGB").save(self.path / f"frame_{i:05d}.png")
        return self.path


def record(surface: Surface, draw_frame: Callable[[int], None], frames: int, path: str | os.PathLike,
           fps: float = 30.0) -> Path:
    """Call ``draw_frame(i)`` for i in range(frames), grabbing each, and write them to ``path``."""
    rec = Recorder(path, fps=fps, max_frames=frames)
    for i in range(frames):
        draw_frame(i)
        rec.add(surface)
    return rec.save()
