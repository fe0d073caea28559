"""Airhockey's autopilot: plays your striker through the mouse, as a person would.

It is an input policy: each step it reports the mouse's world position
(the axes mouse_x, mouse_y and mouse_in), so the striker moves through the
cursor listener exactly as under a real mouse, and a run with it records
and replays like one. It aims as the robot does (:func:`games.airhockey.rules.aim_points`:
through the puck from behind it, round it when in front, in front of its
own goal while the puck is away) and moves the mouse toward that point at
most ``HAND_SPEED`` units a second, a quick hand's speed, so it hits hard
but is not everywhere at once. It is a pure function of the world state
(no memory, no RNG): runs are reproducible and survive save/load.
"""
from __future__ import annotations

import numpy as np

from popecs.ecs.components import Player
from popecs.ecs.world import World
from popecs.input.state import InputSample, mouse_axes

from games.airhockey.rules import Puck, Robot, aim_points

#: how fast the autopilot's hand moves the mouse, world units per second
HAND_SPEED = 15.0
#: where across the robot's goal mouth it shoots: this far off the centre, on the side away from the robot
SHOT = 1.3
#: the game's fixed step (world.toml's [game].step default), seconds
STEP = 1.0 / 120.0
#: the end walls' faces (world.toml's [rules].end_wall_x)
END_WALL_X = 12.0


def autopilot(world: World, step: int) -> InputSample:
    """This step's input: the mouse where the hand has got to on its way to the aim point (no buttons)."""
    me = world.first(Player)
    pucks = world.rows_with(Puck)
    if me is None or not len(pucks):
        return InputSample.of((), mouse_axes())
    cols = world.columns
    row = world.row_of(me)
    puck_row = int(np.min(pucks))
    here = cols.pos[row:row + 1]
    robots = world.rows_with(Robot)
    robot_y = float(cols.pos[int(np.min(robots)), 1]) if len(robots) else 0.0
    shot = np.array([-SHOT if robot_y >= 0 else SHOT])  # at the goal's open side, away from the robot
    aim = aim_points(here, -np.ones(1), cols.pos[puck_row:puck_row + 1], cols.radius[row:row + 1],
                     float(cols.radius[puck_row]), END_WALL_X, shot, float(world.border.ymax))[0]
    move = aim - here[0]
    dist = float(np.hypot(move[0], move[1]))
    reach = HAND_SPEED * STEP
    if dist > reach:
        move *= reach / dist
    x, y = here[0] + move
    return InputSample.of((), mouse_axes(float(x), float(y)))
