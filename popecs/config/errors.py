"""The one error a broken configuration gives: file, key, and what was expected."""
from __future__ import annotations


class ConfigError(ValueError):
    """A game configuration is wrong: says which file, which key, what was found and what was expected."""

    def __init__(self, file: str, key: str, message: str) -> None:
        self.file, self.key = file, key
        super().__init__(f"{file}: [{key}] {message}" if key else f"{file}: {message}")
