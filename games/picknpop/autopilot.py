"""PickNPop's autopilot: it plays with the mouse, as a person would.

An input policy: each step it returns the mouse's axes (world position,
wheel) and buttons, so its runs record and replay like a person's. It
moves the cursor at most ``MOUSE_SPEED`` world units a second. Jewels
first: with the hand it takes the nearest loose jewel, carries it to a free
place in the target box and lets go there; then, with the pin, it clicks
each peanut in turn (the nearest first), and only when the bubble under
the cursor is a peanut, so it never pops a jewel. It switches tools with
the mouse wheel. It keeps no memory of its own (everything comes from the
world and its input state), so a run survives save/load and replays exactly.
"""
from __future__ import annotations

import numpy as np

from popecs.ecs.world import World
from popecs.input.state import InputSample, InputState, mouse_axes

from games.picknpop import rules as pnp

#: how far the cursor moves in a second, in world units (the table is 24 wide)
MOUSE_SPEED = 30.0
#: the cursor is "on" its goal within this
CLOSE = 0.05
#: room between slots in the target box (a jewel is 0.6 in radius)
SLOT = 1.5


def _step_toward(here: tuple[float, float], goal: tuple[float, float], reach: float) -> tuple[float, float]:
    d = np.subtract(goal, here)
    n = float(np.hypot(*d))
    if n <= reach:
        return float(goal[0]), float(goal[1])
    return float(here[0] + d[0] * reach / n), float(here[1] + d[1] * reach / n)


def free_slot(world: World, box: list[float], radius: float) -> tuple[float, float] | None:
    """A place in the target ``box`` (xmin, ymin, xmax, ymax) where a jewel of ``radius`` fits clear of the
    boxed ones, or None."""
    x0, y0, x1, y1 = (float(v) for v in box)
    xs = np.arange(x0 + radius + 0.15, x1 - radius - 0.1, SLOT)
    ys = np.arange(y0 + radius + 0.15, y1 - radius - 0.1, SLOT)
    cols = world.columns
    boxed = np.flatnonzero(cols.column(pnp.STATE_COLUMN) == pnp.BOXED)
    for y in ys:  # bounded by the slots (16)
        for x in xs:
            if not len(boxed):
                return float(x), float(y)
            d = np.hypot(cols.pos[boxed, 0] - x, cols.pos[boxed, 1] - y)
            if (d >= cols.radius[boxed] + radius + 0.05).all():
                return float(x), float(y)
    return None


def _nearest(world: World, tag: type, here: tuple[float, float]) -> int:
    """The row of the loose bubble with ``tag`` nearest ``here``, or -1."""
    rows = world.rows_of(world.ids_with(tag), missing=-1)
    rows = rows[rows >= 0]
    if len(rows):
        pending = world.rows_of(world.pending_delete_ids(), missing=-1)
        rows = rows[(world.columns.column(pnp.STATE_COLUMN)[rows] == pnp.LOOSE) & ~np.isin(rows, pending)]
    if not len(rows):
        return -1
    d = np.hypot(world.columns.pos[rows, 0] - here[0], world.columns.pos[rows, 1] - here[1])
    return int(rows[int(np.argmin(d))])


def autopilot(world: World, step: int) -> InputSample:
    """This step's mouse: where the cursor is, the wheel, and whether the left button is down."""
    state = world.resources.get(pnp.KEY)
    game_over = bool(world.resources.get("game_over", False))
    inp = InputState.of(world)
    here = inp.mouse
    b = world.border
    if here is None:
        here = (0.5 * (b.xmin + b.xmax), 0.5 * (b.ymin + b.ymax))
    if state is None or game_over:
        return InputSample.of((), mouse_axes(*here))
    reach = MOUSE_SPEED * float(state["dt"])
    down = inp.is_down("mouse_left")
    cols = world.columns
    box = state["target_box"]
    if state["held"] >= 0 and world.exists(state["held"]):
        row = world.row_of(state["held"])
        slot = free_slot(world, box, float(cols.radius[row]))
        if slot is None:
            return InputSample.of((), mouse_axes(*here))  # nowhere to put it: let go
        goal = (slot[0] - state["offset"][0], slot[1] - state["offset"][1])
        there = _step_toward(here, goal, reach)
        arrived = np.hypot(cols.pos[row, 0] - slot[0], cols.pos[row, 1] - slot[1]) < CLOSE
        return InputSample.of(() if arrived else ("mouse_left",), mouse_axes(*there))
    jewel = _nearest(world, pnp.Jewel, here)
    want = "hand" if jewel >= 0 and free_slot(world, box, float(cols.radius[jewel])) is not None else "pin"
    if state["tool"] != want:
        return InputSample.of((), mouse_axes(*here, wheel=1.0))  # two tools: one wheel click switches
    row = jewel if want == "hand" else _nearest(world, pnp.Peanut, here)
    if row < 0:
        return InputSample.of((), mouse_axes(*here))
    goal = (float(cols.pos[row, 0]), float(cols.pos[row, 1]))
    there = _step_toward(here, goal, reach)
    on_it = float(np.hypot(there[0] - goal[0], there[1] - goal[1])) < 0.4 * float(cols.radius[row])
    if on_it and not down and _under(world, there) == row:
        return InputSample.of(("mouse_left",), mouse_axes(*there))
    return InputSample.of((), mouse_axes(*there))


def _under(world: World, point: tuple[float, float]) -> int:
    """The loose bubble the tools would take at ``point``."""
    return pnp.bubble_under(world, point)
