"""Worms' autopilot, an input policy: steer toward the best bubble, keep clear of worms and walls, shoot segments.

Each step it sums a pull toward the bubble worth most for its distance
(``r**2 / (distance + 2)``), a push away from every worm segment nearer than
``DANGER`` (stronger the nearer) and a push off the walls, and presses the
arrow keys nearest that direction (eight ways). It points the mouse at the
nearest segment within ``RANGE`` (a little ahead of it) and holds fire
while one is there. It reads only the world state (no memory, no RNG), so a
run is reproducible and replays exactly from a recording.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.ecs.components import Player
from popecs.ecs.world import World
from popecs.input import InputSample, mouse_axes

from games.worms.rules import Bubble, Segment

DANGER = 4.5      # segments nearer than this push the player away
RANGE = 11.0      # segments nearer than this are shot at
LEAD = 0.12       # seconds of a target's motion aimed ahead
WALL = 2.0        # walls nearer than this push the player off


def steer(world: World, player_row: int) -> tuple[float, float]:
    """The direction the player wants to go: toward food, away from worms and walls."""
    cols = world.columns
    p = cols.pos[player_row]
    want = np.zeros(2)
    bubbles = world.rows_with(Bubble)
    if len(bubbles):
        d = cols.pos[bubbles] - p
        dist = np.hypot(d[:, 0], d[:, 1])
        worth = cols.radius[bubbles] ** 2 / (dist + 2.0)
        best = int(np.argmax(worth))  # the first of equal worths: one answer for one state
        want += d[best] / max(dist[best], 1e-9)
    segments = world.rows_with(Segment)
    if len(segments):
        d = p - cols.pos[segments]
        dist = np.maximum(np.hypot(d[:, 0], d[:, 1]) - cols.radius[segments], 0.05)
        near = dist < DANGER
        if near.any():
            weight = ((DANGER - dist[near]) / DANGER) ** 2 * 3.0 / dist[near]
            want += (d[near] * weight[:, None]).sum(axis=0)
    b = world.border
    for gap, axis, sign in ((p[0] - b.xmin, 0, 1.0), (b.xmax - p[0], 0, -1.0),
                            (p[1] - b.ymin, 1, 1.0), (b.ymax - p[1], 1, -1.0)):
        if gap < WALL:
            want[axis] += sign * (WALL - gap) / WALL * 2.0
    return float(want[0]), float(want[1])


def keys_for(dx: float, dy: float) -> set[str]:
    """The arrow actions nearest the direction (dx, dy), eight ways; none for no direction."""
    if math.hypot(dx, dy) < 1e-6:
        return set()
    sector = round(math.atan2(dy, dx) / (math.pi / 4)) % 8
    return [{"right"}, {"right", "up"}, {"up"}, {"left", "up"}, {"left"}, {"left", "down"}, {"down"},
            {"right", "down"}][sector]


def aim(world: World, player_row: int) -> tuple[float, float] | None:
    """Where to point the mouse: a little ahead of the nearest segment in range, or None."""
    segments = world.rows_with(Segment)
    if not len(segments):
        return None
    cols = world.columns
    d = cols.pos[segments] - cols.pos[player_row]
    dist = np.hypot(d[:, 0], d[:, 1])
    i = int(np.argmin(dist))
    if dist[i] > RANGE:
        return None
    target = cols.pos[segments[i]] + cols.vel[segments[i]] * LEAD * (1.0 + dist[i] / RANGE)
    return float(target[0]), float(target[1])


def autopilot(world: World, step: int) -> InputSample:
    """This step's actions (arrows, fire) and mouse position for the player."""
    player = world.first(Player)
    if player is None:
        return InputSample.of(set(), mouse_axes())
    row = int(world.row_of(player))
    actions = keys_for(*steer(world, row))
    target = aim(world, row)
    if target is None:
        return InputSample.of(actions, mouse_axes())
    return InputSample.of(actions | {"fire"}, mouse_axes(*target))
