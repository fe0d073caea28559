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


def _per_listener_rows(listeners: Sequence[Any], names: tuple[str, ...],
                       value: Callable[..., Sequence[float]], width: int) -> np.ndarray:
    """An (n, width) float array whose row k is ``value(*settings)`` of listener k (see :func:`_per_listener`).

    ``value`` runs once per distinct setting (the input is read a handful of
    times however many listeners share those actions).
    """
    table: list[tuple[float, ...]] = []
    memo: dict[tuple[Any, ...], int] = {}

    def of(settings: tuple[Any, ...]) -> int:
        index = memo.get(settings)
        if index is None:
            index = memo[settings] = len(table)
            table.append(tuple(float(x) for x in value(*settings)))
        return index

    settings = zip(*(map(attrgetter(name), listeners) for name in names), strict=True)
    index = np.fromiter(map(of, settings), dtype=np.intp, count=len(listeners))
    return np.asarray(table, dtype=np.float64).reshape(-1, width)[index]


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
