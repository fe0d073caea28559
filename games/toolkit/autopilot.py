"""The toolkit demo's autopilot: turn the ship toward the nearest enemy, thrust when it is far, and fire.

A pure function of the world state (no memory, no RNG), so runs with it are
reproducible and replay exactly from a recording.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.ecs.components import Player
from popecs.ecs.world import World
from popecs.input.state import InputSample

from games.toolkit.rules import Enemy

AIM_TOLERANCE = 0.12   # radians: fire when the nearest enemy is this close to the heading
FAR = 6.0              # thrust toward enemies farther than this


def autopilot(world: World, step: int) -> InputSample:
    """This step's keys for the ship."""
    player = world.first(Player)
    if player is None or not world.exists(player):
        return InputSample.of(("restart",))
    cols = world.columns
    row = world.row_of(player)
    enemies = world.rows_with(Enemy)
    if len(enemies) == 0:
        return InputSample.of(())
    delta = cols.pos[enemies] - cols.pos[row]
    dist = np.hypot(delta[:, 0], delta[:, 1])
    k = int(np.argmin(dist))
    want = math.atan2(float(delta[k, 1]), float(delta[k, 0]))
    off = (want - float(cols.heading[row]) + math.pi) % (2 * math.pi) - math.pi
    actions: list[str] = []
    if off > AIM_TOLERANCE / 2:
        actions.append("left")
    elif off < -AIM_TOLERANCE / 2:
        actions.append("right")
    if abs(off) < AIM_TOLERANCE:
        actions.append("fire")
        if dist[k] > FAR:
            actions.append("up")
    return InputSample.of(actions)
