"""Arena's autopilot: turn toward the nearest gem, thrust when facing it, and brake for a rock ahead.

A pure function of the world state (no memory, no RNG), so runs with it are
reproducible and replay exactly from a recording. Distances are measured the
short way round the wrapping arena, as the ship flies.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.ecs.components import Player
from popecs.ecs.world import World
from popecs.input.state import InputSample

from games.arena.rules import Gem, Rock

FACING = 0.35        # radians: thrust when the gem is this close to the heading
ROCK_AHEAD = 2.5     # brake when a rock is nearer than this, in front of the ship
SLOW_NEAR = 1.5      # no thrust this close to the gem (it would overshoot)


def _wrapped(delta: np.ndarray, size: np.ndarray) -> np.ndarray:
    """Offsets the short way round a wrapping world of ``size``."""
    out: np.ndarray = delta - size * np.round(delta / size)
    return out


def autopilot(world: World, step: int) -> InputSample:
    """This step's keys for the ship."""
    ship = world.first(Player)
    if ship is None or not world.exists(ship):
        return InputSample.of(("restart",))
    cols, b = world.columns, world.border
    size = np.array([b.xmax - b.xmin, b.ymax - b.ymin])
    row = world.row_of(ship)
    here, heading = cols.pos[row], float(cols.heading[row])
    actions: list[str] = []
    rocks = world.rows_with(Rock)
    if len(rocks):
        to_rocks = _wrapped(cols.pos[rocks] - here, size)
        dist = np.hypot(to_rocks[:, 0], to_rocks[:, 1]) - cols.radius[rocks]
        ahead = to_rocks @ np.array([math.cos(heading), math.sin(heading)]) > 0
        if bool(np.any((dist < ROCK_AHEAD) & ahead)):
            actions.append("down")
    gems = world.rows_with(Gem)
    if len(gems) == 0:
        return InputSample.of(actions)
    to_gems = _wrapped(cols.pos[gems] - here, size)
    gem_dist = np.hypot(to_gems[:, 0], to_gems[:, 1])
    k = int(np.argmin(gem_dist))
    off = (math.atan2(float(to_gems[k, 1]), float(to_gems[k, 0])) - heading + math.pi) % (2 * math.pi) - math.pi
    if off > 0.05:
        actions.append("left")
    elif off < -0.05:
        actions.append("right")
    slow = float(np.hypot(*cols.vel[row])) < 2.0
    if abs(off) < FACING and "down" not in actions and (gem_dist[k] > SLOW_NEAR or slow):
        actions.append("up")
    return InputSample.of(actions)
