"""Dambuilder's autopilot: builds a staircase dam with the mouse, as a player would, then watches the flow.

It is an input policy: each step it gives the mouse's position and buttons
and the keys, as the player's hand would, so a run with it records and
replays like any other. It works towards :data:`LAYOUT`, a staircase of
flat shelves that sends the stream zig-zagging down the basin (six walls:
the four parked ones, dragged in, and two more made with "="):

- too few walls: move the cursor to the next free place and press "=";
- too many: right-click (the pin) the newest;
- (the buttons come with the actions the world.toml binds to them: the left
  button with ``grab``, the right with ``remove``, as a real click does);
- a wall off its place (the walls in id order take the places in order):
  move the cursor onto it, press the left button, carry it there at
  :data:`DRAG_SPEED` and let go; an upright one is first turned with R.

It is a pure function of the world state (the dam's grab state lives in
``world.resources``), so it survives save/load and replays exactly.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from popecs.input import InputSample, InputState, mouse_axes

from games.dambuilder.rules import DamWall, dam_state, is_upright, wall_ids

#: the dam it builds: wall centres (x, y) and whether upright, for the 32 x 18 basin of world.toml
LAYOUT: tuple[tuple[float, float, bool], ...] = (
    (15.0, 14.5, False), (19.0, 12.0, False), (13.0, 9.5, False),
    (19.0, 7.0, False), (13.0, 4.5, False), (18.5, 2.5, False),
)
#: how far the cursor carries a wall in one step (world units): 36 units a second at 120 steps a second
DRAG_SPEED = 0.3
#: a wall this near its place is there; the cursor this near a point is on it
NEAR = 1e-6


def _sample(actions: set[str], point: tuple[float, float]) -> InputSample:
    return InputSample.of(actions, mouse_axes(float(point[0]), float(point[1])))


def _toward(start: tuple[float, float], goal: tuple[float, float], most: float) -> tuple[float, float]:
    """The point at most ``most`` from ``start`` on the way to ``goal``."""
    d = np.subtract(goal, start)
    n = float(np.hypot(*d))
    if n <= most:
        return goal
    return (start[0] + d[0] * most / n, start[1] + d[1] * most / n)


def _on(mouse: tuple[float, float] | None, point: tuple[float, float]) -> bool:
    return mouse is not None and abs(mouse[0] - point[0]) < NEAR and abs(mouse[1] - point[1]) < NEAR


def autopilot(world: Any, step: int) -> InputSample:
    """This step's mouse and keys."""
    state = InputState.of(world)
    mouse = state.mouse
    dam = dam_state(world)
    ids = wall_ids(world)
    cols = world.columns
    rows = world.rows_of(ids)
    centres = [(float(x), float(y)) for x, y in cols.pos[rows].tolist()]
    upright = is_upright(cols.heading[rows]).tolist()
    rest = mouse if mouse is not None else (16.0, 9.0)
    grabbed = int(dam["grab"])
    if grabbed >= 0:  # carrying a wall: on to its place, then let go
        k = int(np.flatnonzero(ids == grabbed)[0]) if grabbed in ids else len(LAYOUT)
        if k >= len(LAYOUT):
            return _sample(set(), rest)
        goal = LAYOUT[k][:2]
        here = centres[k]
        if abs(here[0] - goal[0]) < NEAR and abs(here[1] - goal[1]) < NEAR:
            return _sample(set(), rest)
        offset = dam["offset"]
        step_to = _toward(here, goal, DRAG_SPEED)
        return _sample({"mouse_left", "grab"}, (step_to[0] - offset[0], step_to[1] - offset[1]))
    if len(ids) > len(LAYOUT):  # one too many: pin the newest
        target = centres[-1]
        if _on(mouse, target) and not state.is_down("remove"):
            return _sample({"mouse_right", "remove"}, target)
        return _sample(set(), target)
    for k, (x, y, up) in enumerate(LAYOUT[:len(ids)]):
        here = centres[k]
        if upright[k] != up:
            if _on(mouse, here) and not state.is_down("rotate"):
                return _sample({"rotate"}, here)
            return _sample(set(), here)
        if abs(here[0] - x) >= NEAR or abs(here[1] - y) >= NEAR:
            if _on(mouse, here) and not state.is_down("grab"):
                return _sample({"mouse_left", "grab"}, here)
            return _sample(set(), here)
    if len(ids) < len(LAYOUT):  # a wall short: "=" at its place makes a new one there
        x, y, _ = LAYOUT[len(ids)]
        if _on(mouse, (x, y)) and not state.is_down("replicate"):
            return _sample({"replicate"}, (x, y))
        return _sample(set(), (x, y))
    return _sample(set(), rest)


__all__ = ["DRAG_SPEED", "LAYOUT", "DamWall", "autopilot"]
