"""A small declarative checker for TOML tables: known keys, types, ranges, defaults.

Every problem becomes a :class:`~popecs.config.errors.ConfigError` naming
the file, the dotted key and what was expected, so a broken configuration
stops at start-up with one clear message.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any
from collections.abc import Callable

from popecs.config.errors import ConfigError

_MISSING = object()


@dataclass(frozen=True)
class Field:
    """One key of a table: what kind of value it holds and its default (none: required)."""

    #: "number", "positive", "nonneg", "nonneg_inf", "unit", "int", "bool", "str", "vec2", "color", "list[str]",
    #: "table" or "any"
    kind: str
    default: Any = _MISSING
    choices: tuple[str, ...] = ()
    doc: str = ""
    low: float | None = None  # smallest allowed number (numbers, ints, and each entry of a vec2); None: no bound
    high: float | None = None  # largest allowed number; None: no bound beyond the kind's own

    @property
    def required(self) -> bool:
        """Whether the key must be present."""
        return self.default is _MISSING


def _num(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


_CHECKS: dict[str, tuple[Callable[[Any], bool], str]] = {
    "number": (lambda v: _num(v) and math.isfinite(v), "a finite number"),
    "positive": (lambda v: _num(v) and math.isfinite(v) and v > 0, "a number > 0"),
    "nonneg": (lambda v: _num(v) and math.isfinite(v) and v >= 0, "a finite number >= 0"),
    "nonneg_inf": (lambda v: _num(v) and (v == math.inf or (math.isfinite(v) and v >= 0)), "a number >= 0 (or inf)"),
    "unit": (lambda v: _num(v) and 0 <= v <= 1, "a number in [0, 1]"),
    "int": (lambda v: isinstance(v, int) and not isinstance(v, bool), "an integer"),
    "bool": (lambda v: isinstance(v, bool), "true or false"),
    "str": (lambda v: isinstance(v, str), "a string"),
    "vec2": (lambda v: isinstance(v, list) and len(v) == 2 and all(_num(x) and math.isfinite(x) for x in v),
             "a pair of numbers like [1.0, 2.0]"),
    "color": (lambda v: isinstance(v, list) and len(v) in (3, 4) and all(_num(x) and 0 <= x <= 1 for x in v),
              "an [r, g, b] or [r, g, b, a] list of numbers in [0, 1]"),
    "list[str]": (lambda v: isinstance(v, list) and all(isinstance(x, str) for x in v), "a list of strings"),
    "table": (lambda v: isinstance(v, dict), "a table"),
    "any": (lambda v: True, "anything"),
}


def check_table(data: Any, schema: dict[str, Field], file: str, where: str) -> dict[str, Any]:
    """Validate ``data`` against ``schema``; returns a dict with defaults filled in."""
    if not isinstance(data, dict):
        raise ConfigError(file, where, f"must be a table, got {type(data).__name__} {data!r}")
    unknown = sorted(set(data) - set(schema))
    if unknown:
        raise ConfigError(file, _join(where, unknown[0]),
                          f"unknown key; expected one of: {', '.join(sorted(schema))}")
    out: dict[str, Any] = {}
    for key, field in schema.items():
        path = _join(where, key)
        if key not in data:
            if field.required:
                raise ConfigError(file, path, f"is required ({_CHECKS[field.kind][1]})")
            out[key] = field.default
            continue
        value = data[key]
        ok, expected = _CHECKS[field.kind]
        if not ok(value):
            raise ConfigError(file, path, f"must be {expected}, got {value!r}")
        _check_bounds(value, field, file, path)
        if field.choices:
            values = value if isinstance(value, list) else [value]
            for item in values:
                if item not in field.choices:
                    raise ConfigError(file, path,
                                      f"must be one of {', '.join(repr(c) for c in field.choices)}, got {item!r}")
        out[key] = value
    return out


def _check_bounds(value: Any, field: Field, file: str, path: str) -> None:
    """Raise ConfigError when a number (or an entry of a number list) lies outside ``field.low``..``field.high``."""
    if field.low is None and field.high is None:
        return
    numbers = value if isinstance(value, list) else [value]
    for x in numbers:
        if not _num(x):
            continue
        if field.low is not None and x < field.low:
            raise ConfigError(file, path, f"must be at least {field.low:g}, got {value!r}")
        if field.high is not None and x > field.high:
            raise ConfigError(file, path, f"must be at most {field.high:g}, got {value!r}")


def _join(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key
