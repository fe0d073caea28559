"""Spacewar's autopilot: an input policy that turns toward the nearest threat, thrusts a little and fires.

Each step it picks a target: a missile or enemy shot within ``DANGER``
(shoot it down), else the nearest asteroid or UFO straight across the
world (shots die at its edge, so never the way round), and aims at where it will be when a shot gets
there (one lead step). It turns with Left/Right toward that point, fires
when the nose is within ``FIRE_CONE`` of it and it is in range, and thrusts
while it is far and the ship is slow, or backs off (Down) when an asteroid
is about to ram it; near a sun (the sun variant) it turns away and thrusts
out first. It is a pure function of the world state (no memory,
no RNG), so a run is reproducible, survives save/load, and replays exactly
from a recording. At game over it waits (the summary keeps the score).
"""
from __future__ import annotations

import math

import numpy as np

from popecs.ecs.components import Player, tag
from popecs.ecs.world import World

from games.spacewar.rules import Asteroid, Sun, Ufo, wrapped

EnemyShot = tag("EnemyShot")

SHOT_SPEED = 10.0   # the gun's muzzle speed (world.toml)
DANGER = 3.0        # enemy shots nearer than this are the target
FIRE_CONE = 0.18    # radians off the aim point at which it fires
FIRE_RANGE = 8.0    # fire at targets this close
TURN_DEADBAND = 0.04
CRUISE = 1.2        # thrust while slower than this and the target is far
FAR = 4.5
RAM = 1.4           # an asteroid this close (surface to surface) and closing: back off
SUN_GAP = 2.0       # nearer than this to a sun's surface (sun variant): turn away from it and thrust


def _rows(world: World, kind: type) -> np.ndarray:
    rows = world.rows_of(world.ids_with(kind), missing=-1)
    out: np.ndarray = rows[rows >= 0]
    return out


def autopilot(world: World, step: int) -> set[str]:
    """This step's actions for the ship."""
    player = world.first(Player)
    if player is None or not world.exists(player):
        return set()
    cols = world.columns
    b = world.border
    size = np.array([b.xmax - b.xmin, b.ymax - b.ymin])
    me = world.row_of(player)
    pos, vel, heading = cols.pos[me], cols.vel[me], float(cols.heading[me])
    rocks = np.concatenate([_rows(world, Asteroid), _rows(world, Ufo)])
    shots = _rows(world, EnemyShot)
    target = -1
    if len(shots):
        d = np.hypot(*wrapped(cols.pos[shots] - pos, size).T)
        k = int(np.argmin(d))
        if d[k] < DANGER:
            target = int(shots[k])
    actions: set[str] = set()
    if len(rocks):
        off = wrapped(cols.pos[rocks] - pos, size)  # rams come the short way round
        gap = np.hypot(off[:, 0], off[:, 1]) - cols.radius[rocks]
        k = int(np.argmin(gap))
        if gap[k] < RAM and float(np.dot(cols.vel[rocks[k]] - vel, off[k])) < 0:
            actions.add("down")
    if target < 0 and len(rocks):
        # shots die at the world's edge, so aim straight across the world, never round it
        off = cols.pos[rocks] - pos
        target = int(rocks[int(np.argmin(np.hypot(off[:, 0], off[:, 1]) - cols.radius[rocks]))])
    suns = _rows(world, Sun)
    if len(suns):
        off = pos - cols.pos[suns]
        gap = np.hypot(off[:, 0], off[:, 1]) - cols.radius[suns]
        k = int(np.argmin(gap))
        if gap[k] < SUN_GAP:
            return _steer(heading, math.atan2(off[k, 1], off[k, 0]), thrust=True)
    if target < 0:
        return actions
    off = cols.pos[target] - pos
    dist = float(np.hypot(*off))
    lead = off + (cols.vel[target] - vel) * (dist / SHOT_SPEED)
    want = math.atan2(lead[1], lead[0])
    turn = (want - heading + math.pi) % (2 * math.pi) - math.pi
    if turn > TURN_DEADBAND:
        actions.add("left")
    elif turn < -TURN_DEADBAND:
        actions.add("right")
    if abs(turn) < FIRE_CONE and dist < FIRE_RANGE:
        actions.add("fire")
    speed = float(np.hypot(*vel))
    if "down" not in actions and dist > FAR and speed < CRUISE and abs(turn) < 0.5:
        actions.add("up")
    return actions


def _steer(heading: float, want: float, *, thrust: bool) -> set[str]:
    """Turn toward the direction ``want`` (radians); thrust once roughly facing it."""
    turn = (want - heading + math.pi) % (2 * math.pi) - math.pi
    actions = {"left"} if turn > TURN_DEADBAND else {"right"} if turn < -TURN_DEADBAND else set()
    if thrust and abs(turn) < 0.6:
        actions.add("up")
    return actions
