"""Exceptions raised by :mod:`popecs.md2` for malformed models and skins."""
from __future__ import annotations


class MD2Error(ValueError):
    """A model (or skin) that cannot be read or written as MD2.

    Raised for every malformed input, never another exception type; the
    message names the field, the offending value or offset, and what was
    expected.
    """


class SkinError(MD2Error):
    """A skin image that cannot be read; the message names the file."""
