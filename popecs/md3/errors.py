"""Exceptions and warnings of :mod:`popecs.md3` for malformed models, skins, configurations and textures."""
from __future__ import annotations

import logging
from contextlib import contextmanager
from contextvars import ContextVar
from collections.abc import Iterator

#: The logger every popecs.md3 warning goes to (besides the model's ``warnings`` list).
logger = logging.getLogger("popecs.md3")
logger.addHandler(logging.NullHandler())  # a library: shown where the application configures logging


class MD3Error(ValueError):
    """A model, player, skin or animation.cfg that cannot be read or written.

    Raised for every malformed input, never another exception type; the
    message names the field, the offending value or offset, and what was
    expected.
    """


class TextureError(MD3Error):
    """A texture image that cannot be read; the message names the file."""


#: the file being read (set by :func:`reading_file`), so its warnings are logged with its name, once
_reading: ContextVar[str | None] = ContextVar("popecs_md3_reading", default=None)
#: (file, message) pairs already logged as warnings in this process
_logged: set[tuple[str, str]] = set()


@contextmanager
def reading_file(path: str) -> Iterator[None]:
    """While reading ``path``: warnings are logged as ``PATH: message``, at WARNING once per process, then DEBUG.

    A game, a test run or a batch of environments loads the same player file again and
    again; its oddity is news the first time only. The model's ``warnings`` list still
    holds every oddity on every load. Sources that are not files (bytes, file objects)
    are logged at WARNING every time: nothing says two of them are the same file.
    """
    token = _reading.set(path)
    try:
        yield
    finally:
        _reading.reset(token)


def warn(sink: list[str], message: str) -> None:
    """Record a tolerated oddity: append it to ``sink`` and log it on :data:`logger` (see :func:`reading_file`)."""
    sink.append(message)
    path = _reading.get()
    if path is None:
        logger.warning("%s", message)
    elif (path, message) in _logged:
        logger.debug("%s: %s (again)", path, message)
    else:
        _logged.add((path, message))
        logger.warning("%s: %s", path, message)
