"""Checks applied where values enter the world, so bad data never reaches the columns."""
from __future__ import annotations

import math
from typing import Any
from collections.abc import Iterable

import numpy as np


class ComponentValueError(ValueError):
    """A component field was given a value it cannot hold (names the field and the value)."""


class DeadEntityError(LookupError):
    """A handle was used after its entity was deleted."""


EDGE_NAMES = ("bounce", "wrap", "clamp", "die")
EDGE_CODES = {name: code for code, name in enumerate(EDGE_NAMES)}


def finite_scalar(field: str, value: Any) -> float:
    """``value`` as a float, or ComponentValueError if it is not a finite number."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ComponentValueError(f"{field} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ComponentValueError(f"{field} must be finite, got {value!r}")
    return v


def positive(field: str, value: Any) -> float:
    """A finite number > 0."""
    v = finite_scalar(field, value)
    if v <= 0:
        raise ComponentValueError(f"{field} must be > 0, got {value!r}")
    return v


def non_negative(field: str, value: Any, allow_inf: bool = False) -> float:
    """A number >= 0 (optionally +inf, e.g. an unlimited lifetime)."""
    if allow_inf:
        try:
            if float(value) == math.inf:
                return math.inf
        except (TypeError, ValueError):
            pass
    v = finite_scalar(field, value)
    if v < 0:
        raise ComponentValueError(f"{field} must be >= 0, got {value!r}")
    return v


def unit_interval(field: str, value: Any) -> float:
    """A number in [0, 1]."""
    v = finite_scalar(field, value)
    if not 0.0 <= v <= 1.0:
        raise ComponentValueError(f"{field} must be in [0, 1], got {value!r}")
    return v


def vec2(field: str, value: Any) -> tuple[float, float]:
    """A pair of finite numbers (a tuple, list, numpy array or anything with x and y)."""
    if hasattr(value, "x") and hasattr(value, "y"):
        value = (value.x, value.y)
    try:
        items = list(value) if not isinstance(value, (str, bytes)) else None
    except TypeError:
        items = None
    if items is None or len(items) != 2:
        raise ComponentValueError(f"{field} must be a pair (x, y) of numbers, got {value!r}")
    return finite_scalar(f"{field}.x", items[0]), finite_scalar(f"{field}.y", items[1])


def edge_code(field: str, value: Any) -> int:
    """The code of an edge strategy given by name ('bounce', 'wrap', 'clamp', 'die')."""
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool) and 0 <= int(value) < len(EDGE_NAMES):
        return int(value)
    if isinstance(value, str) and value.lower() in EDGE_CODES:
        return EDGE_CODES[value.lower()]
    raise ComponentValueError(f"{field} must be one of {', '.join(EDGE_NAMES)}, got {value!r}")


def bits(field: str, value: Any) -> int:
    """An unsigned 32-bit mask."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= int(value) <= 0xFFFFFFFF:
        raise ComponentValueError(f"{field} must be an integer bit mask in [0, 2**32), got {value!r}")
    return int(value)


def all_finite(name: str, arrays: Iterable[np.ndarray]) -> None:
    """Raise ComponentValueError if any array holds NaN or infinity (used on bulk writes)."""
    for arr in arrays:
        if not np.isfinite(arr).all():
            raise ComponentValueError(f"{name} must be finite; got non-finite values")
