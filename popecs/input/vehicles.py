"""Pop's vehicle listeners: the spaceship (turn and thrust, momentum kept) and the car (the heading follows it).

Both turn with Pop's key-hold schedule (listener.cpp): ``turn_rate_start``
(0.2 pi rad/s) while the turn key has been held under ``ramp_time``
(0.1 s), then ``turn_rate`` (2 pi rad/s), so a tap aims finely and a hold
swings round. With ``stick`` the gamepad's left stick (axes ``move_x``,
``move_y``) drives them too: its lean turns at up to ``turn_rate`` and
throttles, in place of the keys while it is pushed. Each kind runs over
all of its bodies in one compiled loop (:mod:`popecs.input._kernels`); the
settings are gathered into arrays only when listeners come or go or a
setting is assigned, so a step costs no per-entity Python work.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from popecs.ecs import validate as v
from popecs.ecs.components import component
from popecs.input import _kernels
from popecs.input._listen import Tunable, _group_table, _groups, _rows, _steering, cached_settings
from popecs.input.state import InputState

#: Pop's turn rates (rad/s): slow while a turn key has been held under the ramp time, then fast
TURN_RATE_START = 0.2 * math.pi
TURN_RATE = 2.0 * math.pi
RAMP_TIME = 0.1
#: the listener fields that name the actions, in the order _steering takes them
_ACTION_FIELDS = ("left_action", "right_action", "up_action", "down_action", "stick")


def _check_actions(kind: str, listener: Any) -> None:
    for name in _ACTION_FIELDS[:4]:
        value = getattr(listener, name)
        if not isinstance(value, str) or not value:
            raise v.ComponentValueError(f"{kind}.{name} must be an action name, got {value!r}")
    if not isinstance(listener.stick, bool):
        raise v.ComponentValueError(f"{kind}.stick must be true or false, got {listener.stick!r}")


def _inputs(groups: Any, state: InputState) -> np.ndarray:
    """The steering inputs (turn, hold, throttle, analog) of each distinct set of actions, one row each."""
    return _group_table(groups[0], lambda *names: _steering(state, *names), 4)


def _ship_settings(ships: Sequence[Spaceship]) -> tuple[np.ndarray, Any]:
    """The ships' settings, one row each, and their action groups (gathered once, see cached_settings)."""
    settings = np.array([(s.thrust, s.reverse_thrust, s.turn_rate_start, s.turn_rate, s.ramp_time)
                         for s in ships], dtype=np.float64)  # one pass over the ships when they change
    return settings, _groups(ships, _ACTION_FIELDS)


def _car_settings(cars: Sequence[Car]) -> tuple[np.ndarray, Any]:
    """The cars' settings, one row each, and their action groups (gathered once, see cached_settings)."""
    settings = np.array([(c.acceleration, c.brake, c.reverse_acceleration, c.turn_rate_start, c.turn_rate,
                          c.ramp_time) for c in cars], dtype=np.float64)  # one pass over the cars when they change
    return settings, _groups(cars, _ACTION_FIELDS)


@component
@dataclass
class Spaceship(Tunable):
    """Pop's cListenerSpaceship: up thrusts along the heading, down thrusts back, left/right turn.

    Turning changes the heading only, so the ship keeps its momentum (drift
    and turn to brake, as in Spacewar). ``thrust`` is the own acceleration
    along the heading while up is held, ``reverse_thrust`` backward while
    down is held (both or neither: none). The turn rate rises with how long
    the key is held (see the module docstring).
    """

    thrust: float = 10.0
    reverse_thrust: float = 10.0
    turn_rate: float = TURN_RATE
    turn_rate_start: float = TURN_RATE_START
    ramp_time: float = RAMP_TIME
    left_action: str = "left"
    right_action: str = "right"
    up_action: str = "up"
    down_action: str = "down"
    stick: bool = True

    def __post_init__(self) -> None:
        for name in ("thrust", "reverse_thrust", "turn_rate", "turn_rate_start", "ramp_time"):
            setattr(self, name, v.non_negative(f"Spaceship.{name}", getattr(self, name)))
        _check_actions("Spaceship", self)

    def listen(self, state: InputState, cols: Any, row: int, dt: float, now: float) -> None:
        """Turn and thrust the body at ``row`` (:meth:`listen_many` of one)."""
        Spaceship.listen_many([self], state, cols, [row], dt, now)

    @staticmethod
    def listen_many(ships: Sequence[Spaceship], state: InputState, cols: Any, rows: Any, dt: float,
                    now: float) -> None:
        """Turn and thrust the bodies at ``rows``, ``ships[k]`` driving ``rows[k]``, in one compiled loop."""
        rows = _rows(rows)
        if not len(rows):
            return
        settings, groups = cached_settings(Spaceship, ships, _ship_settings)
        _kernels.spaceship_step(settings, _inputs(groups, state), groups[1], rows, cols.acc, cols.heading, float(dt))


@component
@dataclass
class Car(Tunable):
    """Pop's cListenerCar: left/right steer, up accelerates, down brakes to a stop and then reverses.

    The heading follows the motion: each step it first turns to the
    velocity (or against it while reversing: a knock sideways turns the
    car), then steers, and the velocity turns with it, so a car goes where
    it points and never slides. Up gives ``acceleration`` along the heading
    (and brakes when rolling backward); down brakes at ``brake`` while
    rolling forward, stopping exactly, and once stopped, held on, reverses
    at ``reverse_acceleration``.
    """

    acceleration: float = 10.0
    brake: float = 10.0
    reverse_acceleration: float = 5.0
    turn_rate: float = TURN_RATE
    turn_rate_start: float = TURN_RATE_START
    ramp_time: float = RAMP_TIME
    left_action: str = "left"
    right_action: str = "right"
    up_action: str = "up"
    down_action: str = "down"
    stick: bool = True

    def __post_init__(self) -> None:
        for name in ("acceleration", "brake", "reverse_acceleration", "turn_rate", "turn_rate_start", "ramp_time"):
            setattr(self, name, v.non_negative(f"Car.{name}", getattr(self, name)))
        _check_actions("Car", self)

    def listen(self, state: InputState, cols: Any, row: int, dt: float, now: float) -> None:
        """Steer and drive the body at ``row`` (:meth:`listen_many` of one)."""
        Car.listen_many([self], state, cols, [row], dt, now)

    @staticmethod
    def listen_many(cars: Sequence[Car], state: InputState, cols: Any, rows: Any, dt: float, now: float) -> None:
        """Steer and drive the bodies at ``rows``, ``cars[k]`` driving ``rows[k]``, in one compiled loop."""
        rows = _rows(rows)
        if not len(rows):
            return
        settings, groups = cached_settings(Car, cars, _car_settings)
        _kernels.car_step(settings, _inputs(groups, state), groups[1], rows, cols.vel, cols.acc, cols.heading,
                          float(dt))
