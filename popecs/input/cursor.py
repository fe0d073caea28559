"""Pop's cursor listener: the critter moves to the mouse's world position (an air hockey striker, a pointer).

The mouse position is the input state's ``mouse`` (axes ``mouse_x``,
``mouse_y``, world units), so a recording replays the same moves.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from popecs.ecs import validate as v
from popecs.ecs.components import component
from popecs.input import _kernels
from popecs.input._listen import Tunable, _rows, cached_settings
from popecs.input.state import InputState


def _settings(cursors: Sequence[Cursor]) -> np.ndarray:
    """clamp, max_speed, min_move and face of every cursor listener, one row each (gathered once, see
    cached_settings)."""
    return np.array([(c.clamp, c.max_speed, c.min_move, c.face) for c in cursors],
                    dtype=np.float64)  # one pass over the cursors when they change


@component
@dataclass
class Cursor(Tunable):
    """Pop's cListenerCursor: each step the velocity is (cursor - position) / dt, so the body is there next step.

    As in Pop the own acceleration is cleared, the target is the cursor
    clamped into the world border less the body's radius (``clamp``), a
    cursor nearer than ``min_move`` leaves the body still (no jitter), and
    the speed may reach ``max_speed`` (Pop's temporary 100): the body's own
    speed limit is raised to it, so a fast mouse makes a hard hit. With no
    cursor over the window the body stops. ``face`` turns the heading
    toward the motion.
    """

    max_speed: float = 100.0
    min_move: float = 0.1
    clamp: bool = True
    face: bool = False

    def __post_init__(self) -> None:
        self.max_speed = v.non_negative("Cursor.max_speed", self.max_speed)
        self.min_move = v.non_negative("Cursor.min_move", self.min_move)
        for name in ("clamp", "face"):
            if not isinstance(getattr(self, name), bool):
                raise v.ComponentValueError(f"Cursor.{name} must be true or false, got {getattr(self, name)!r}")

    def listen(self, state: InputState, cols: Any, row: int, dt: float, now: float, border: Any = None) -> None:
        """Move the body at ``row`` toward the cursor (:meth:`listen_many` of one)."""
        Cursor.listen_many([self], state, cols, [row], dt, now, border=border)

    @staticmethod
    def listen_many(cursors: Sequence[Cursor], state: InputState, cols: Any, rows: Any, dt: float, now: float,
                    border: Any = None) -> None:
        """Move the bodies at ``rows`` toward the cursor, ``cursors[k]`` driving ``rows[k]``, in one compiled loop.

        ``border`` (the world's; the ListenerSystem passes it) is what
        ``clamp`` keeps the target inside.
        """
        rows = _rows(rows)
        if not len(rows):
            return
        where = state.mouse
        if where is None or dt <= 0:
            cols.acc[rows] = 0.0
            cols.vel[rows] = 0.0
            return
        bounds = (np.array([border.xmin, border.xmax, border.ymin, border.ymax], dtype=np.float64)
                  if border is not None else np.full(4, np.nan))
        settings = cached_settings(Cursor, cursors, _settings)
        _kernels.cursor_step(settings, float(where[0]), float(where[1]), bounds, rows, cols.pos, cols.vel, cols.acc,
                             cols.radius, cols.max_speed, cols.heading, float(dt))
