"""Ballworld's autopilot: walks right, hops over incoming balls, and hops into the hoop.

Each step it tries a few short plans (walk right / stand / walk left, with or
without starting a hop), predicts the next ~0.9 s of the player and of the
nearby balls (ballistic flight, bounces on the ground, speed limits), scores
each plan by the contacts it leads to (a jump is good, a bump is bad, the
hoop is best) and takes the best one. It is a pure function of the world
state (no memory, no RNG), so a run with the autopilot is reproducible,
survives save/load, and replays exactly from a recording.

The look-ahead is two compiled loops (:mod:`games.ballworld._kernels`):
the player's paths under every plan, and one pass over the columns that
predicts only the balls that can reach the player. A plan's score is a
sum of counts (jumps, bumps, a hoop), so it does not depend on the order
the balls are looked at. :mod:`games.ballworld.autopilot_reference` is the
same look-ahead in whole-array numpy over every ball in sight, which the
tests hold the kernels to.
"""
from __future__ import annotations

import numpy as np

from popecs.ecs.components import Player
from popecs.ecs.world import World
from popecs.input.listeners import Hopper

from games.ballworld import _kernels
from games.ballworld.rules import Hoop

#: (walk direction, seconds until it starts a hop: 0 now, inf never), in order of preference when scores tie.
#: Hops planned for later only make "walk on, hop in a moment" look as good as it is: the one taken
#: now is the first step of the best plan (receding horizon).
PLANS = tuple((walk, hop_at) for walk in (1, 0, -1) for hop_at in (np.inf, 0.0, 0.25, 0.5))
HORIZON = 0.9      # seconds looked ahead
PLAN_DT = 1 / 30   # prediction step
SIGHT = 12.0       # balls farther than this are ignored
JUMP, BUMP, HOOP, PROGRESS = 1.0, -3.0, 6.0, 0.05
MARGIN = 0.15      # a coarse prediction step sees a touch late (and higher): count it earlier and lower
STEPS = int(HORIZON / PLAN_DT)


_WALK = np.array([p[0] for p in PLANS], float)
_HOP_AT = np.array([p[1] for p in PLANS], float)
_WALK.flags.writeable = _HOP_AT.flags.writeable = False
#: runs of plans that walk the same way (their player x is the same at every step): the kernel boxes each run
_GROUPS = np.flatnonzero(np.r_[True, _WALK[1:] != _WALK[:-1], True]).astype(np.int64)


def plan_arrays() -> tuple[np.ndarray, np.ndarray]:
    """PLANS as two read-only float arrays: walk direction and hop start time of each plan."""
    return _WALK, _HOP_AT


def plan_scores(jumps: np.ndarray, bumps: np.ndarray, hooped: np.ndarray) -> np.ndarray:
    """Each plan's score from its counts: progress to the right, jumps, bumps and reaching a hoop."""
    walk, _ = plan_arrays()
    score: np.ndarray = PROGRESS * walk + JUMP * jumps + BUMP * bumps + HOOP * hooped
    return score


def hooped(world: World, player: int, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Per plan, whether its path (``(steps, plans)`` arrays) enters a hoop (counted once, whatever the hoops)."""
    cols = world.columns
    pr = float(cols.radius[world.row_of(player)])
    rows = world.rows_of(world.ids_with(Hoop), missing=-1)
    rows = rows[rows >= 0]
    if not len(rows):
        return np.zeros(px.shape[1], bool)
    hx, hy, hr = cols.pos[rows, 0], cols.pos[rows, 1], cols.radius[rows]
    inside = np.hypot(px[..., None] - hx, py[..., None] - hy) < pr + hr  # (steps, plans, hoops)
    found: np.ndarray = inside.any(axis=(0, 2))
    return found


def player_paths(world: World, player: int, hopper: Hopper) -> tuple[np.ndarray, np.ndarray]:
    """(STEPS, plans) x and y of the player under each plan in PLANS.

    A planned hop starts once the re-hop wait and the chain limit allow it
    (and, on the first step, only if the hop key is up: a hop needs a fresh
    press); a hop under way goes on, as the autopilot holds it; thrust never
    lifts the top above the hopper's ceiling; the player lands on the floor.
    """
    cols = world.columns
    b = world.border
    prow = world.row_of(player)
    pr = float(cols.radius[prow])
    g = float(cols.force_acc[prow, 1])
    walk, hop_at = plan_arrays()
    chain = 0 if hopper.standing(cols, prow) else int(hopper.chain)
    use_ceiling = bool(np.isfinite(hopper.ceiling) and g < 0)
    px, py = _kernels.player_paths(
        walk, hop_at, STEPS, PLAN_DT, float(cols.pos[prow, 0]), float(cols.pos[prow, 1]), float(cols.vel[prow, 1]),
        pr, g, float(hopper.walk_speed), float(hopper.thrust_left), float(world.time - hopper.last_hop), chain,
        not hopper.hop_held, float(hopper.hop_time), float(hopper.hop_wait), float(hopper.hop_acceleration),
        int(hopper.max_chain), float(hopper.ceiling) if use_ceiling else 0.0, use_ceiling,
        float(b.xmin), float(b.xmax), float(b.ymin + pr))
    return px, py


def plan_counts(world: World, player: int, hopper: Hopper, *,
                prefilter: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(jumps, bumps, hooped) per plan: the balls each plan's path first meets from above, otherwise, and a hoop.

    One compiled pass over the columns (:func:`games.ballworld._kernels.ball_contacts`)
    predicts only the balls whose x can come within touching reach of the
    player's over the horizon and tests a ball at a step only inside the
    box around every plan's player there; ``prefilter=False`` predicts and
    tests every ball within SIGHT at every step (the same counts, slower).
    """
    cols = world.columns
    px, py = player_paths(world, player, hopper)
    prow = world.row_of(player)
    jumps, bumps, _ = _kernels.ball_contacts(
        cols.pos, cols.vel, cols.force_acc, cols.acc, cols.radius, cols.bounciness, cols.max_speed, cols.fixed,
        prow, px, py, _GROUPS, float(cols.radius[prow]), PLAN_DT, SIGHT, MARGIN,
        float(world.border.ymin), prefilter)
    return jumps, bumps, hooped(world, player, px, py)


def predict(world: World, player: int, hopper: Hopper, *, prefilter: bool = True) -> np.ndarray:
    """The score of each plan in PLANS."""
    return plan_scores(*plan_counts(world, player, hopper, prefilter=prefilter))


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
    scores = predict(world, player, hopper)
    walk, hop_at = PLANS[int(np.argmax(scores))]  # argmax keeps the first (preferred) plan on ties
    hop = hop_at == 0.0
    actions = {"right"} if walk > 0 else {"left"} if walk < 0 else set()
    holding = hopper.hop_held and hopper.thrust_left > 1e-9
    can_start = _can_start(world, hopper, world.row_of(player))
    if holding or (hop and can_start):
        actions.add("hop")
    return actions
