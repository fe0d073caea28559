"""md3demo's autopilot: walk toward the nearest target, turn to face it, fire when it is near, hop now and then.

A pure function of the world state and the step number (no memory, no RNG), so runs replay exactly.
"""
from __future__ import annotations

import numpy as np

from popecs.ecs.components import Player
from popecs.ecs.world import World
from popecs.input.state import InputSample

from games.md3demo.rules import Target

FIRE_RANGE = 8.0     # fire when the nearest target is this close and in front
KEEP_AWAY = 3.0      # stop walking this close to it
HOP_EVERY = 300      # steps between hops (2.5 s at 120 steps a second)


def autopilot(world: World, step: int) -> InputSample:
    """This step's keys for the player."""
    player = world.first(Player)
    if player is None or not world.exists(player):
        return InputSample.of(("restart",))
    cols = world.columns
    row = world.row_of(player)
    here = cols.pos[row]
    actions: list[str] = []
    if step % HOP_EVERY == HOP_EVERY // 2:
        actions.append("hop")
    targets = world.rows_with(Target)
    if len(targets) == 0:
        return InputSample.of(actions)
    dx = cols.pos[targets, 0] - here[0]
    k = int(np.argmin(np.abs(dx)))
    ahead = float(dx[k])
    facing = 1.0 if np.cos(cols.heading[row]) >= 0 else -1.0
    if abs(ahead) > KEEP_AWAY or ahead * facing < 0:  # walk toward it (and so turn to face it)
        actions.append("right" if ahead > 0 else "left")
    if abs(ahead) < FIRE_RANGE and ahead * facing > 0:
        actions.append("fire")
    return InputSample.of(actions)
