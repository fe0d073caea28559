"""Reading a model file's bytes from whatever a caller hands a loader: a path, bytes, or a binary file.

The MD2 and MD3 readers take the same kinds of source and refuse the same mistakes (an unreadable
path, a text-mode file, an object that is none of these) with their own error type, naming the format.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import BinaryIO

#: what a model loader accepts
Source = str | os.PathLike[str] | bytes | bytearray | memoryview | BinaryIO


def read_source(source: Source, fmt: str, error: type[Exception]) -> bytes:
    """The bytes of ``source``; ``error`` (a message naming the ``fmt`` file format) when they cannot be had."""
    if isinstance(source, (bytes, bytearray, memoryview)):
        return bytes(source)
    if isinstance(source, (str, os.PathLike)):
        try:
            return Path(source).read_bytes()
        except OSError as exc:
            raise error(f"cannot read {fmt} file {os.fspath(source)!r}: {exc.strerror or exc}") from exc
    if hasattr(source, "read"):
        try:
            data = source.read()
        except (OSError, ValueError) as exc:
            raise error(f"cannot read {fmt} from file object: {exc}") from exc
        if not isinstance(data, (bytes, bytearray, memoryview)):
            raise error(f"{fmt} file object must be opened in binary mode (read() gave {type(data).__name__})")
        return bytes(data)
    raise error(f"{fmt} source must be a path, bytes or a binary file object, not {type(source).__name__}")
