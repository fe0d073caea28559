"""Progress bars (tqdm) on stderr for long work: headless runs, encoding recordings, spawning, content builds.

A bar shows only when its stream is a terminal and progress is not turned
off (``--quiet`` calls :func:`set_quiet`), and only once the work has taken
longer than :data:`DEFAULT_DELAY` seconds, so short runs print nothing.
``POPECS_PROGRESS=1`` forces bars on (even off a terminal), ``POPECS_PROGRESS=0``
turns them off; ``POPECS_PROGRESS_DELAY`` overrides the delay (0 also redraws
the bar at every step, which tests use to see every state it shows).
"""
from __future__ import annotations

import os
import shutil
import sys
from typing import IO, Any
from collections.abc import Iterable

from tqdm import tqdm

#: seconds of work before a bar appears
DEFAULT_DELAY = 2.0

_quiet = False


def set_quiet(quiet: bool) -> None:
    """Turn every progress bar of this process off (``--quiet``) or back to automatic."""
    global _quiet
    _quiet = bool(quiet)


def progress_enabled(stream: IO[str] | None = None) -> bool:
    """Whether a bar on ``stream`` (default stderr) would show: not quiet, and a terminal or forced on."""
    if _quiet:
        return False
    forced = os.environ.get("POPECS_PROGRESS", "")
    if forced in ("0", "1"):
        return forced == "1"
    stream = stream if stream is not None else sys.stderr
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # closed or not a real stream
        return False


def _delay() -> float:
    try:
        return max(0.0, float(os.environ.get("POPECS_PROGRESS_DELAY", DEFAULT_DELAY)))
    except ValueError:
        return DEFAULT_DELAY


def progress(iterable: Iterable[Any] | None = None, *, total: float | None = None, desc: str = "",
             unit: str = "it", stream: IO[str] | None = None, enabled: bool | None = None,
             delay: float | None = None, **tqdm_options: Any) -> tqdm:
    """A tqdm bar over ``iterable`` (or a manual one of ``total`` steps) on ``stream`` (default stderr).

    ``enabled=None`` decides with :func:`progress_enabled`; a disabled bar
    is a silent no-op with the same methods, so callers never branch.
    """
    stream = stream if stream is not None else sys.stderr
    show = progress_enabled(stream) if enabled is None else bool(enabled)
    delay = _delay() if delay is None else delay
    if delay == 0:
        tqdm_options.setdefault("mininterval", 0)
    columns, rows = terminal_size(stream)
    return tqdm(iterable, total=total, desc=desc, unit=unit, file=stream, disable=not show, delay=delay,
                ncols=columns, nrows=rows, leave=False, **tqdm_options)


def terminal_size(stream: IO[str]) -> tuple[int, int]:
    """(columns, rows) of the terminal, 80x24 where it reports 0 (tqdm draws nothing on a 0-row pseudo-terminal)."""
    try:
        size = os.get_terminal_size(stream.fileno())
    except (AttributeError, OSError, ValueError):
        size = shutil.get_terminal_size()
    return size.columns or 80, size.lines or 24
