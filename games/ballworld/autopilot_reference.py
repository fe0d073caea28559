"""The autopilot's look-ahead as readable numpy over every ball in sight: the reference its kernels are tested against.

:func:`games.ballworld.autopilot.plan_counts` does the same work in two
compiled loops (:mod:`games.ballworld._kernels`) and only over the balls
that can reach the player; this module steps every ball within SIGHT with
whole-array numpy, in the same order of operations, so both give the same
counts bit for bit. It is too slow to steer a game with many balls (tens
of ms at 100k) and is kept for the tests and for reading.
"""
from __future__ import annotations

import numpy as np

from popecs.ecs.world import World
from popecs.input.listeners import Hopper

from games.ballworld import autopilot as ap


def balls_in_sight(world: World, player: int) -> np.ndarray:
    """Rows of the moving balls (every moving row but the player's) within SIGHT of the player in x."""
    cols = world.columns
    px0 = cols.pos[world.row_of(player), 0]
    return np.flatnonzero((np.abs(cols.pos[:, 0] - px0) < ap.SIGHT) & (cols.entity != player) & ~cols.fixed)


def player_paths(world: World, player: int, hopper: Hopper) -> tuple[np.ndarray, np.ndarray]:
    """(steps, plans) x and y of the player under each of ap.PLANS."""
    cols = world.columns
    b = world.border
    prow = world.row_of(player)
    pr = float(cols.radius[prow])
    floor = b.ymin + pr
    n_plans = len(ap.PLANS)
    walk, hop_at = ap.plan_arrays()
    thrust = np.full(n_plans, hopper.thrust_left)  # the hop under way goes on: the autopilot holds it
    since_hop = np.full(n_plans, world.time - hopper.last_hop)
    chain = np.full(n_plans, 0 if hopper.standing(cols, prow) else hopper.chain)
    started = np.zeros(n_plans, bool)
    fresh_press = not hopper.hop_held  # a hop needs a new press: only possible now if the key is up
    px = np.full(n_plans, cols.pos[prow, 0])
    py = np.full(n_plans, cols.pos[prow, 1])
    vy = np.full(n_plans, cols.vel[prow, 1])
    vx = walk * hopper.walk_speed
    g = float(cols.force_acc[prow, 1])
    dt = ap.PLAN_DT
    xs, ys = [], []
    for k in range(ap.STEPS):
        # a planned hop starts once the re-hop wait and the chain limit allow it
        chain_ok = (chain < hopper.max_chain) if hopper.max_chain else np.ones(n_plans, bool)
        start = (k * dt >= hop_at - 1e-9) & ~started & (since_hop >= hopper.hop_wait - 1e-9) & chain_ok
        if k == 0 and not fresh_press:
            start[:] = False
        thrust = np.where(start, hopper.hop_time, thrust)
        since_hop = np.where(start, 0.0, since_hop) + dt
        chain = chain + start
        started |= start
        used = np.minimum(thrust, dt)
        coasting = vy + g * dt
        vy = vy + (g + hopper.hop_acceleration * used / dt) * dt
        if np.isfinite(hopper.ceiling) and g < 0:  # the hopper's ceiling: thrust never lifts the top above it
            room = np.maximum(hopper.ceiling - py - pr, 0.0)
            v_max = np.sqrt(2.0 * -g * room)
            vy = np.where(used > 0, np.maximum(np.minimum(vy, v_max), coasting), vy)
        thrust = thrust - used
        px = np.clip(px + vx * dt, b.xmin + pr, b.xmax - pr)
        py = py + vy * dt
        landed = py <= floor
        py = np.where(landed, floor, py)
        vy = np.where(landed, 0.0, vy)
        chain = np.where(landed, 0, chain)
        xs.append(px)
        ys.append(py)
    return np.array(xs), np.array(ys)


def ball_contacts(world: World, player: int, px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per plan, the balls in sight first met from above (jumps) and otherwise (bumps), over the paths (px, py)."""
    cols = world.columns
    b = world.border
    pr = float(cols.radius[world.row_of(player)])
    near = balls_in_sight(world, player)
    bx, by = cols.pos[near, 0].copy(), cols.pos[near, 1].copy()
    bvx, bvy = cols.vel[near, 0].copy(), cols.vel[near, 1].copy()
    bax = cols.force_acc[near, 0] + cols.acc[near, 0]
    bay = cols.force_acc[near, 1] + cols.acc[near, 1]
    br, bb, bmax = cols.radius[near], cols.bounciness[near], cols.max_speed[near]
    reach = pr + br + ap.MARGIN
    reach2 = reach * reach
    n_plans = px.shape[1]
    touched = np.zeros((n_plans, len(near)), bool)
    jumps = np.zeros(n_plans, np.int64)
    bumps = np.zeros(n_plans, np.int64)
    dt = ap.PLAN_DT
    for k in range(ap.STEPS):
        bvx, bvy = bvx + bax * dt, bvy + bay * dt
        speed2 = bvx * bvx + bvy * bvy
        over = speed2 > bmax * bmax
        if over.any():
            scale = np.where(over, bmax / np.maximum(np.sqrt(speed2), 1e-12), 1.0)
            bvx, bvy = bvx * scale, bvy * scale
        bx, by = bx + bvx * dt, by + bvy * dt
        low = by - br < b.ymin
        by = np.where(low, 2 * (b.ymin + br) - by, by)
        bvy = np.where(low, np.abs(bvy) * bb, bvy)
        dx = bx[None, :] - px[k][:, None]
        dy = by[None, :] - py[k][:, None]
        hit = (dx * dx + dy * dy < reach2[None, :]) & ~touched
        jumped = (py[k][:, None] - pr - ap.MARGIN) > by[None, :]
        jumps += (hit & jumped).sum(1)
        bumps += (hit & ~jumped).sum(1)
        touched |= hit
    return jumps, bumps


def plan_counts(world: World, player: int, hopper: Hopper) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(jumps, bumps, hooped) per plan, as :func:`games.ballworld.autopilot.plan_counts` gives them."""
    px, py = player_paths(world, player, hopper)
    jumps, bumps = ball_contacts(world, player, px, py)
    return jumps, bumps, ap.hooped(world, player, px, py)


def predict(world: World, player: int, hopper: Hopper) -> np.ndarray:
    """The score of each plan (the reference of :func:`games.ballworld.autopilot.predict`)."""
    return ap.plan_scores(*plan_counts(world, player, hopper))
