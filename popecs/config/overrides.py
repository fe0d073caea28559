"""Overriding keys of a world configuration by dotted path (``rules.grace``, ``spawners.balls.rate``).

A sweep (``popecs sweep --set``) or a test changes a few keys of a game's
world.toml without writing a file: :func:`apply_overrides` puts each value
into a copy of the raw TOML tables, then the loader checks the result as
if the file had said so (:func:`popecs.config.loader.load_config` with
``overrides=``), so a bad value gets the loader's usual ConfigError (file,
key, what was expected). A path may go through an array of tables by
index (``spawn.0.position``).
"""
from __future__ import annotations

import copy
import tomllib
from typing import Any
from collections.abc import Mapping

from popecs.config.errors import ConfigError


def parse_value(text: str) -> Any:
    """A value as written after ``=`` in TOML (``0.5``, ``true``, ``[1, 2]``, ``"a b"``), else the text itself.

    A bare word that is not TOML (``hello``) is taken as a string, so a
    string key can be given without quotes.
    """
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def format_value(value: Any) -> str:
    """A value as TOML writes it (the inverse of :func:`parse_value` for numbers, booleans, strings, lists)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return value
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_quoted(v) for v in value) + "]"
    return repr(value) if isinstance(value, float) else str(value)


def _quoted(value: Any) -> str:
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return format_value(value)


def apply_overrides(raw: Mapping[str, Any], overrides: Mapping[str, Any], file: str) -> dict[str, Any]:
    """A copy of the raw configuration ``raw`` with each ``dotted.path: value`` of ``overrides`` set.

    Every table on the way must exist (a typo in a table's name is a
    ConfigError naming the tables there); the last key may be new (the
    loader then says whether its table knows it).
    """
    out = copy.deepcopy(dict(raw))
    for path, value in overrides.items():
        parts = path.split(".")
        if not path or any(not p for p in parts) or len(parts) < 2:
            raise ConfigError(file, path, "an override needs a dotted key path like rules.KEY or "
                                          "spawners.NAME.KEY")
        node: Any = out
        for depth, part in enumerate(parts[:-1]):
            where = ".".join(parts[:depth + 1])
            node = _child(node, part, where, ".".join(parts[:depth]), file)
        last = parts[-1]
        if isinstance(node, list):
            index = _index(node, last, path, file)
            node[index] = value
        elif isinstance(node, dict):
            node[last] = value
        else:
            raise ConfigError(file, ".".join(parts[:-1]), f"is {node!r}, not a table: {path} can't be set")
    return out


def _child(node: Any, part: str, where: str, parent: str, file: str) -> Any:
    """The table (or array) ``part`` of ``node``, created empty for a top-level section the file leaves out."""
    if isinstance(node, list):
        return node[_index(node, part, where, file)]
    if not isinstance(node, dict):
        raise ConfigError(file, parent, f"is {node!r}, not a table: {where} can't be set")
    if part not in node:
        if not parent:  # a whole section the file leaves to its defaults ([rules], [camera], ...)
            node[part] = {}
            return node[part]
        there = ", ".join(sorted(k for k, v in node.items() if isinstance(v, dict | list))) or "(none)"
        raise ConfigError(file, where, f"no such table in [{parent}]; the tables there: {there}")
    child = node[part]
    if not isinstance(child, dict | list):
        raise ConfigError(file, where, f"is {child!r}, not a table: a key below it can't be set")
    return child


def _index(node: list[Any], part: str, where: str, file: str) -> int:
    try:
        index = int(part)
    except ValueError:
        raise ConfigError(file, where, f"is an array: give an index 0 to {len(node) - 1}, got {part!r}") from None
    if not 0 <= index < len(node):
        raise ConfigError(file, where, f"index {index} is out of range (the array has {len(node)} entries)")
    return index
