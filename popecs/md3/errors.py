"""Exceptions and warnings of :mod:`popecs.md3` for malformed models, skins, configurations and textures."""
from __future__ import annotations

import logging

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


def warn(sink: list[str], message: str) -> None:
    """Record a tolerated oddity: append it to ``sink`` and log it on :data:`logger`."""
    sink.append(message)
    logger.warning("%s", message)
