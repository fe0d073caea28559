"""Ballworld's autopilot: walks right, hops over incoming balls, and hops into the hoop.

Each step it tries a few short plans (walk right / stand / walk left, with or
without starting a hop), predicts the next ~0.9 s of the player and of the
nearby balls (ballistic flight, bounces on the ground, speed limits), scores
each plan by the contacts it leads to (a jump is good, a bump is bad, the
hoop is best) and takes the best one. It is a pure function of the world
state (no memory, no RNG), so a run with the autopilot is reproducible,
survives save/load, and replays exactly from a recording.
"""
from __future__ import annotations

import numpy as np

from popecs.ecs.components import Player
from popecs.ecs.world import World
from popecs.input.listeners import Hopper

from games.ballworld.rules import Hoop

#: (walk direction, seconds until it starts a hop: 0 now, inf never), in order of preference when scores tie.
#: Hops planned for later only make "walk on, hop in a moment" look as good as it is: the one taken
#: now is the first step of the best plan (receding horizon).
PLANS = tuple((walk, hop_at) for walk in (1, 0, -1) for hop_at in (np.inf, 0.0, 0.25, 0.5))
HORIZON = 0.9      # seconds looked ahead
PLAN_DT = 1 / 30   # prediction step
SIGHT = 12.0       # balls farther than this are ignored
JUMP, BUMP, HOOP, PROGRESS = 1.0, -3.0, 6.0, 0.05
#: below this many balls in reach, the per-step boxes cost more numpy calls than they save
BOX_MIN = 256
MARGIN = 0.15      # a coarse prediction step sees a touch late (and higher): count it earlier and lower


def _balls_in_reach(world: World, player: int, hopper: Hopper, *, prefilter: bool = True) -> np.ndarray:
    """Rows of the moving balls within SIGHT of the player that can touch it within the HORIZON.

    A ball counts only if it touches the player, i.e. comes within
    ``pr + br + MARGIN`` of it, so its x must come that close too. Over the
    look-ahead the player's x moves at most ``walk_speed * T`` and a ball's
    at most ``|vx| T + |ax| dt**2 K (K + 1) / 2`` (K prediction steps of dt,
    T = K dt; the speed limit only slows it, a bounce on the ground only
    turns vy), so a ball whose x starts farther than the sum of those (plus
    a slack for rounding) never touches and leaves every plan's score as
    it is. ``prefilter=False`` keeps every ball within SIGHT (the reference).
    """
    cols = world.columns
    prow = world.row_of(player)
    px0 = cols.pos[prow, 0]
    near = np.flatnonzero((np.abs(cols.pos[:, 0] - px0) < SIGHT) & (cols.entity != player) & ~cols.fixed)
    if not prefilter or not len(near):
        return near
    steps = int(HORIZON / PLAN_DT)
    dt = PLAN_DT
    span = steps * dt
    ax = np.abs(cols.force_acc[near, 0] + cols.acc[near, 0])
    reach = (float(cols.radius[prow]) + MARGIN + abs(hopper.walk_speed) * span + cols.radius[near]
             + np.abs(cols.vel[near, 0]) * span + ax * (dt * dt * steps * (steps + 1) / 2))
    dx = np.abs(cols.pos[near, 0] - px0)
    keep = dx <= reach * (1 + 1e-9) + 1e-6
    kept: np.ndarray = near[keep]
    return kept


def _near_steps(p_steps: list[tuple[np.ndarray, np.ndarray]], b_steps: list[tuple[np.ndarray, np.ndarray]],
                reach: np.ndarray) -> np.ndarray:
    """(steps, balls) bool: whether the ball lies within ``reach`` (plus a rounding slack) of that step's player box.

    The box bounds the player's position under every plan at that step. A
    touch needs ``hypot(dx, dy) < reach``, so ``|dx|`` and ``|dy|`` below it
    too: a ball outside the grown box touches no plan at that step. Bulk
    over all (step, ball) at once.
    """
    if not b_steps:
        return np.zeros((0, len(reach)), bool)
    px = np.array([p[0] for p in p_steps])
    py = np.array([p[1] for p in p_steps])
    bx = np.array([q[0] for q in b_steps])
    by = np.array([q[1] for q in b_steps])
    grow = reach[None, :] + 1e-6
    near: np.ndarray = (bx > px.min(1)[:, None] - grow) & (bx < px.max(1)[:, None] + grow)
    near &= by > py.min(1)[:, None] - grow
    near &= by < py.max(1)[:, None] + grow
    return near


def _predict(world: World, player: int, hopper: Hopper, *, prefilter: bool = True) -> np.ndarray:
    """The score of each plan in PLANS (``prefilter=False``: look ahead over every ball within SIGHT)."""
    cols = world.columns
    b = world.border
    prow = world.row_of(player)
    pr = float(cols.radius[prow])
    floor = b.ymin + pr
    n_plans = len(PLANS)
    walk = np.array([p[0] for p in PLANS], float)
    hop_at = np.array([p[1] for p in PLANS], float)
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

    near = _balls_in_reach(world, player, hopper, prefilter=prefilter)
    bx, by = cols.pos[near, 0].copy(), cols.pos[near, 1].copy()
    bvx, bvy = cols.vel[near, 0].copy(), cols.vel[near, 1].copy()
    bax = cols.force_acc[near, 0] + cols.acc[near, 0]
    bay = cols.force_acc[near, 1] + cols.acc[near, 1]
    br, bb, bmax = cols.radius[near], cols.bounciness[near], cols.max_speed[near]
    hoops = [world.body(e) for e, _ in world.query(Hoop)]

    score = PROGRESS * walk
    hooped = np.zeros(n_plans, bool)
    dt = PLAN_DT
    # pass 1: the player under each plan and the balls (the same for every plan), step by step
    p_steps: list[tuple[np.ndarray, np.ndarray]] = []
    b_steps: list[tuple[np.ndarray, np.ndarray]] = []
    hoop_steps: list[list[np.ndarray]] = []
    for k in range(int(HORIZON / PLAN_DT)):
        # the player: a planned hop starts once the re-hop wait and the chain limit allow it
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
        p_steps.append((px, py))
        # the balls
        bvx, bvy = bvx + bax * dt, bvy + bay * dt
        speed = np.hypot(bvx, bvy)
        over = speed > bmax
        if over.any():
            scale = np.where(over, bmax / np.maximum(speed, 1e-12), 1.0)
            bvx, bvy = bvx * scale, bvy * scale
        bx, by = bx + bvx * dt, by + bvy * dt
        low = by - br < b.ymin
        by = np.where(low, 2 * (b.ymin + br) - by, by)
        bvy = np.where(low, np.abs(bvy) * bb, bvy)
        b_steps.append((bx, by))
        incs = []
        for hoop in hoops:
            hx, hy = hoop.position
            inside = np.hypot(px - hx, py - hy) < pr + hoop.radius
            incs.append(np.where(inside & ~hooped, HOOP, 0.0))
            hooped |= inside
        hoop_steps.append(incs)
    # only the balls near the player's box at a step can touch it then: the others are left out of that step
    reach = pr + br + MARGIN
    boxed = prefilter and len(near) >= BOX_MIN
    near_at = _near_steps(p_steps, b_steps, reach) if boxed else None
    touched = np.zeros((n_plans, len(near)), bool)
    # pass 2: first contacts decide, in the same order of sums as one pass over every ball
    for k, ((px, py), (bx, by)) in enumerate(zip(p_steps, b_steps, strict=True)):
        if near_at is None:
            close, cx, cy, cr, was = None, bx, by, br, touched
        else:
            close = np.flatnonzero(near_at[k])
            cx, cy, cr, was = bx[close], by[close], br[close], touched[:, close]
        if len(cr):
            dist = np.hypot(cx[None, :] - px[:, None], cy[None, :] - py[:, None])
            hit = (dist < pr + cr[None, :] + MARGIN) & ~was
            if hit.any():
                jumped = (py[:, None] - pr - MARGIN) > cy[None, :]
                score = score + np.where(hit & jumped, JUMP, 0.0).sum(1) + np.where(hit & ~jumped, BUMP, 0.0).sum(1)
                if close is None:
                    touched |= hit
                else:
                    touched[:, close] = was | hit
        for inc in hoop_steps[k]:
            score = score + inc
    return score


def _can_start(world: World, hopper: Hopper, row: int) -> bool:
    """Whether pressing hop now starts a hop (the re-hop wait, a fresh press, the chain limit)."""
    chain_ok = hopper.max_chain == 0 or hopper.chain < hopper.max_chain or hopper.standing(world.columns, row)
    return world.time - hopper.last_hop >= hopper.hop_wait and not hopper.hop_held and chain_ok


def autopilot(world: World, step: int) -> set[str]:
    """This step's actions for the player."""
    player = world.first(Player)
    if player is None:
        return set()
    hopper = world.try_component(player, Hopper)
    if hopper is None:
        return {"right"}
    scores = _predict(world, player, hopper)
    walk, hop_at = PLANS[int(np.argmax(scores))]  # argmax keeps the first (preferred) plan on ties
    hop = hop_at == 0.0
    actions = {"right"} if walk > 0 else {"left"} if walk < 0 else set()
    holding = hopper.hop_held and hopper.thrust_left > 1e-9
    can_start = _can_start(world, hopper, world.row_of(player))
    if holding or (hop and can_start):
        actions.add("hop")
    return actions
