"""Compiled loops of the autopilot's look-ahead (see :mod:`games.ballworld.autopilot`).

Two kernels, both plain loops in the order of the readable numpy version
(:mod:`games.ballworld.autopilot_reference`), so their numbers are the
same bit for bit:

- :func:`player_paths`: the player's position at every prediction step
  under every plan (a dozen plans, a few dozen steps);
- :func:`ball_contacts`: one pass over the columns that keeps only the
  balls that can reach the player within the horizon, predicts each of
  those step by step, and counts per plan the balls first met from above
  (jumps) and from the side or below (bumps).
"""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel

#: balls predicted together: their dozen numbers each stay in the first-level cache over all the steps
CHUNK = 256


@kernel
def player_paths(walk: np.ndarray, hop_at: np.ndarray, steps: int, dt: float,
                 px0: float, py0: float, vy0: float, pr: float, g: float,
                 walk_speed: float, thrust0: float, since_hop0: float, chain0: int, fresh_press: bool,
                 hop_time: float, hop_wait: float, hop_acceleration: float, max_chain: int,
                 ceiling: float, use_ceiling: bool, xmin: float, xmax: float, floor: float
                 ) -> tuple[np.ndarray, np.ndarray]:
    """(steps, plans) x and y of the player under each plan (walk direction, hop start time)."""
    n_plans = len(walk)
    px_out = np.empty((steps, n_plans))
    py_out = np.empty((steps, n_plans))
    lo, hi = xmin + pr, xmax - pr
    for p in range(n_plans):
        thrust, since_hop, chain, started = thrust0, since_hop0, chain0, False
        px, py, vy = px0, py0, vy0
        vx = walk[p] * walk_speed
        for k in range(steps):
            chain_ok = chain < max_chain if max_chain else True
            start = (k * dt >= hop_at[p] - 1e-9) and not started and (since_hop >= hop_wait - 1e-9) and chain_ok
            if k == 0 and not fresh_press:
                start = False
            if start:
                thrust = hop_time
                since_hop = 0.0
                chain += 1
                started = True
            since_hop = since_hop + dt
            used = min(thrust, dt)
            coasting = vy + g * dt
            vy = vy + (g + hop_acceleration * used / dt) * dt
            if use_ceiling:
                room = max(ceiling - py - pr, 0.0)
                v_max = math.sqrt(2.0 * -g * room)
                if used > 0:
                    vy = max(min(vy, v_max), coasting)
            thrust = thrust - used
            px = min(max(px + vx * dt, lo), hi)
            py = py + vy * dt
            if py <= floor:
                py = floor
                vy = 0.0
                chain = 0
            px_out[k, p] = px
            py_out[k, p] = py
    return px_out, py_out


@kernel
def ball_contacts(pos: np.ndarray, vel: np.ndarray, force_acc: np.ndarray, acc: np.ndarray,
                  radius: np.ndarray, bounciness: np.ndarray, max_speed: np.ndarray, fixed: np.ndarray,
                  player_row: int, px: np.ndarray, py: np.ndarray, groups: np.ndarray, pr: float, dt: float,
                  sight: float, margin: float, ymin: float, prefilter: bool
                  ) -> tuple[np.ndarray, np.ndarray, int]:
    """Per plan, how many balls the player first meets from above (jumps) and otherwise (bumps); and how many looked at.

    A ball is any moving row other than ``player_row`` within ``sight`` of
    the player in x; ``px``, ``py`` are the player's (steps, plans)
    positions and ``groups`` cuts the plans into runs (plans ``groups[j]``
    to ``groups[j + 1]``: those that walk the same way). Each ball is
    stepped as the reference does (speed limit, bounce on the ground) and
    counted once per plan, at its first touch.

    With ``prefilter`` the kernel leaves out what cannot touch, which
    never changes the counts:

    - a ball whose x cannot come within touching reach of the player's
      (of every plan, over the horizon) is not predicted at all: over K
      steps a ball's x moves at most ``|vx| T + |ax| dt^2 K (K + 1) / 2``,
      never faster than its speed limit (the limit and a bounce only slow
      it), and not to the right when both vx and ax point left (nor the
      other way);
    - at a step, a run of plans looks only at the balls inside the box
      around its player positions grown by the touching reach.
    """
    steps, n_plans = px.shape
    n_groups = len(groups) - 1
    jumps = np.zeros(n_plans, np.int64)
    bumps = np.zeros(n_plans, np.int64)
    box = np.empty((steps, n_groups + 1, 4))  # per step: each run's box, then the box around all of them
    for k in range(steps):
        for j in range(n_groups + 1):
            a, b = (groups[j], groups[j + 1]) if j < n_groups else (0, n_plans)
            box[k, j, 0], box[k, j, 1] = px[k, a:b].min(), px[k, a:b].max()
            box[k, j, 2], box[k, j, 3] = py[k, a:b].min(), py[k, a:b].max()
    px0 = pos[player_row, 0]
    player_x0, player_x1 = px.min(), px.max()  # every plan's player x over the whole horizon
    span = steps * dt
    drift = dt * dt * steps * (steps + 1) / 2
    # pass 1: the balls to predict
    rows = np.empty(len(radius), np.int64)
    n = 0
    for i in range(len(radius)):
        if i == player_row or fixed[i]:
            continue
        dx = abs(pos[i, 0] - px0)
        if not dx < sight:
            continue
        if prefilter:
            # over the horizon x moves at most |vx| T + |ax| dt^2 K (K + 1) / 2, never faster than the speed
            # limit, and never against both vx and ax (the limit scales vx, a bounce only turns vy)
            vx, ax = vel[i, 0], force_acc[i, 0] + acc[i, 0]
            travel = min(abs(vx) * span + abs(ax) * drift, max_speed[i] * span) * (1 + 1e-9) + 1e-6
            lo = -travel if (vx < 0 or ax < 0) else 0.0
            hi = travel if (vx > 0 or ax > 0) else 0.0
            reach = pr + radius[i] + margin + 1e-6
            if pos[i, 0] + lo > player_x1 + reach or pos[i, 0] + hi < player_x0 - reach:
                continue
        rows[n] = i
        n += 1
    # the balls' numbers, one array each, made here: the compiler knows they overlap nothing, so the loop that
    # moves the balls runs several balls per instruction
    bx, by, bvx, bvy = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    bax, bay, bmax, br, bb = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    reach2, grow = np.empty(n), np.empty(n)
    for c in range(n):
        i = rows[c]
        bx[c], by[c], bvx[c], bvy[c] = pos[i, 0], pos[i, 1], vel[i, 0], vel[i, 1]
        bax[c], bay[c] = force_acc[i, 0] + acc[i, 0], force_acc[i, 1] + acc[i, 1]
        bmax[c], br[c], bb[c] = max_speed[i], radius[i], bounciness[i]
        reach = pr + radius[i] + margin
        reach2[c], grow[c] = reach * reach, reach + 1e-6
    touched = np.zeros((n_plans, n), np.bool_)
    inside = np.empty(CHUNK, np.int64)
    near = np.empty(CHUNK, np.int64)
    # pass 2, a chunk of balls at a time (small enough to stay in the CPU's first cache), step by step:
    # every ball of the chunk moves, then each run of plans looks only at the balls inside its box
    for c0 in range(0, n, CHUNK):
        c1 = min(n, c0 + CHUNK)
        for k in range(steps):
            for c in range(c0, c1):  # branch-free (selects), so it vectorises
                vx, vy = bvx[c] + bax[c] * dt, bvy[c] + bay[c] * dt
                speed2 = vx * vx + vy * vy  # squares, not hypot: a tenth of the time
                limit = bmax[c]
                scale = limit / max(math.sqrt(speed2), 1e-12)
                over = speed2 > limit * limit
                vx = vx * scale if over else vx
                vy = vy * scale if over else vy
                x, y = bx[c] + vx * dt, by[c] + vy * dt
                r = br[c]
                low = y - r < ymin
                y = 2 * (ymin + r) - y if low else y
                vy = abs(vy) * bb[c] if low else vy
                bx[c], by[c], bvx[c], bvy[c] = x, y, vx, vy
            x0, x1, y0, y1 = box[k, n_groups, 0], box[k, n_groups, 1], box[k, n_groups, 2], box[k, n_groups, 3]
            m = 0
            for c in range(c0, c1):
                g, x, y = grow[c], bx[c], by[c]
                inside[m] = c  # kept only where it lies in the box around every plan (branch-free)
                m += (not prefilter) | ((x0 - g < x) & (x < x1 + g) & (y0 - g < y) & (y < y1 + g))
            for j in range(n_groups):
                gx0, gx1, gy0, gy1 = box[k, j, 0], box[k, j, 1], box[k, j, 2], box[k, j, 3]
                q = 0
                for t in range(m):
                    c = inside[t]
                    g, x, y = grow[c], bx[c], by[c]
                    near[q] = c
                    q += (not prefilter) | ((gx0 - g < x) & (x < gx1 + g) & (gy0 - g < y) & (y < gy1 + g))
                for p in range(groups[j], groups[j + 1]):
                    qx, qy = px[k, p], py[k, p]
                    top = qy - pr - margin
                    n_jumps = n_bumps = 0
                    for t in range(q):
                        c = near[t]
                        y = by[c]
                        dx, dy = bx[c] - qx, y - qy
                        hit = (dx * dx + dy * dy < reach2[c]) & (not touched[p, c])  # a first touch
                        touched[p, c] |= hit
                        above = top > y
                        n_jumps += hit & above
                        n_bumps += hit & (not above)
                    jumps[p] += n_jumps
                    bumps[p] += n_bumps
    return jumps, bumps, n
