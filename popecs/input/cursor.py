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
from popecs.input._listen import _field, _rows
from popecs.input.state import InputState


@component
@dataclass
class Cursor:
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
        """Move the bodies at ``rows`` toward the cursor, ``cursors[k]`` driving ``rows[k]`` (whole columns at once).

        ``border`` (the world's; the ListenerSystem passes it) is what
        ``clamp`` keeps the target inside.
        """
        rows = _rows(rows)
        if not len(rows):
            return
        cols.acc[rows] = 0.0
        where = state.mouse
        if where is None or dt <= 0:
            cols.vel[rows] = 0.0
            return
        n = len(rows)
        target = np.empty((n, 2))
        target[:, 0], target[:, 1] = where
        clamp = _field(cursors, "clamp", bool)
        if border is not None and clamp.any():
            r = cols.radius[rows]
            for axis, lo, hi in ((0, border.xmin, border.xmax), (1, border.ymin, border.ymax)):
                low = lo + r
                high = np.maximum(low, hi - r)  # a body wider than the world sits at its low edge
                target[:, axis] = np.where(clamp, np.clip(target[:, axis], low, high), target[:, axis])
        delta = target - cols.pos[rows]
        dist = np.hypot(delta[:, 0], delta[:, 1])
        cap = _field(cursors, "max_speed", float)
        moving = dist >= _field(cursors, "min_move", float)
        moving &= dist > 0
        speed = np.where(moving, dist / dt, 0.0)
        scale = np.where(speed > cap, cap / np.where(speed > 0, speed, 1.0), 1.0) / dt
        cols.vel[rows] = delta * np.where(moving, scale, 0.0)[:, None]
        cols.max_speed[rows] = np.maximum(cols.max_speed[rows], cap)
        faces = moving & _field(cursors, "face", bool)
        if faces.any():
            cols.heading[rows[faces]] = np.arctan2(delta[faces, 1], delta[faces, 0])
