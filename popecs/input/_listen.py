"""Helpers the bulk listeners share: input read once per distinct setting, fields as arrays."""
from __future__ import annotations

from collections.abc import Callable, Sequence
from operator import attrgetter
from typing import Any

import numpy as np

from popecs.input.state import InputState


def _direction(state: InputState, left: str, right: str, down: str = "", up: str = "") -> tuple[float, float]:
    x = (1.0 if state.is_down(right) else 0.0) - (1.0 if state.is_down(left) else 0.0)
    y = (1.0 if up and state.is_down(up) else 0.0) - (1.0 if down and state.is_down(down) else 0.0)
    return x, y


def _field(listeners: Sequence[Any], name: str, dtype: Any) -> np.ndarray:
    """One field of every listener, as an array (a C-level map over the listeners: bounded by them)."""
    return np.fromiter(map(attrgetter(name), listeners), dtype=dtype, count=len(listeners))


def _per_listener(listeners: Sequence[Any], names: tuple[str, ...], value: Any, dtype: Any) -> np.ndarray:
    """``value(*settings)`` for every listener, where settings are its ``names`` fields (action names).

    Worked out once per distinct setting, so the input is asked a handful
    of times however many listeners share it.
    """
    memo: dict[tuple[Any, ...], Any] = {}

    def of(settings: tuple[Any, ...]) -> Any:
        found = memo.get(settings, memo)
        if found is memo:
            found = memo[settings] = value(*settings)
        return found

    settings = zip(*(map(attrgetter(name), listeners) for name in names), strict=True)
    return np.fromiter(map(of, settings), dtype=dtype, count=len(listeners))


def _rows(rows: Any) -> np.ndarray:
    return np.asarray(rows, dtype=np.intp).reshape(-1)


def _steering(state: InputState, left: str, right: str, up: str, down: str,
              stick: bool) -> tuple[float, float, float, float]:
    """(turn, hold, throttle, analog) from the keys (and the gamepad stick when ``stick``).

    ``turn`` is +1 for ``left`` (counter-clockwise), -1 for ``right``, 0 for
    neither or both; ``hold`` how long that key has been held (s);
    ``throttle`` +1 for ``up``, -1 for ``down``. A stick pushed past its dead
    zone (axes ``move_x``, ``move_y``) replaces the keys with its analog
    value; then ``analog`` is 1 (the turn rate is not ramped: the stick's
    lean already gives fine control).
    """
    left_down, right_down = state.is_down(left), state.is_down(right)
    turn = float(left_down) - float(right_down)
    hold = state.held_for(left if left_down else right) if turn else 0.0
    throttle = float(state.is_down(up)) - float(state.is_down(down))
    analog = 0.0
    if stick:
        sx, sy = state.axis("move_x"), state.axis("move_y")
        if sx:
            turn, hold, analog = -max(-1.0, min(1.0, sx)), 0.0, 1.0
        if sy:
            throttle = max(-1.0, min(1.0, sy))
    return turn, hold, throttle, analog


#: bumped whenever a field of a :class:`Tunable` listener is assigned (construction included)
_VERSION = [0]
#: below this many listeners the settings are gathered afresh (cheap), which keeps the cache for the bulk call
_CACHE_MIN = 8
_CACHE: dict[type, tuple[Sequence[Any], int, int, Any]] = {}


class Tunable:
    """Base of listener components whose settings ``listen_many`` keeps as arrays between steps.

    Assigning any field (``ship.thrust = 20``) marks every such cache stale,
    so the next step gathers the settings again; steps in between gather
    nothing per entity.
    """

    def __setattr__(self, name: str, value: Any) -> None:
        object.__setattr__(self, name, value)
        _VERSION[0] += 1


def cached_settings(kind: type, listeners: Sequence[Any], build: Callable[[Sequence[Any]], Any]) -> Any:
    """``build(listeners)``, kept until another list of listeners comes (the ListenerSystem makes a new one
    when entities or components come or go), its length changes, or a setting is assigned.

    One entry per listener kind. A caller of ``listen_many`` that replaces a
    listener inside its own list passes a new list (the ListenerSystem does).
    """
    if len(listeners) < _CACHE_MIN:
        return build(listeners)
    entry = _CACHE.get(kind)
    if entry is not None and entry[0] is listeners and entry[1] == len(listeners) and entry[2] == _VERSION[0]:
        return entry[3]
    value = build(listeners)
    _CACHE[kind] = (listeners, len(listeners), _VERSION[0], value)
    return value


def _groups(listeners: Sequence[Any], names: tuple[str, ...]) -> tuple[list[tuple[Any, ...]], np.ndarray]:
    """The distinct ``names`` settings of the listeners and, per listener, the index of its own."""
    keys: list[tuple[Any, ...]] = []
    memo: dict[tuple[Any, ...], int] = {}

    def of(settings: tuple[Any, ...]) -> int:
        index = memo.get(settings)
        if index is None:
            index = memo[settings] = len(keys)
            keys.append(settings)
        return index

    settings = zip(*(map(attrgetter(name), listeners) for name in names), strict=True)
    return keys, np.fromiter(map(of, settings), dtype=np.intp, count=len(listeners))


def _group_table(keys: Sequence[tuple[Any, ...]], value: Callable[..., Sequence[float]], width: int) -> np.ndarray:
    """A (groups, width) array: ``value(*key)`` of each distinct setting (``value`` runs once per group)."""
    table = np.array([tuple(float(x) for x in value(*key)) for key in keys], dtype=np.float64)  # per group
    return table.reshape(-1, width)
