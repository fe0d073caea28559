"""PickNPop's rules: the pin and hand tools, the two boxes, the 45 s round and the score out of 1000.

- No player critter: the mouse plays. The *pin* pops the bubble under the
  cursor on a click (one click, one bubble: the one whose centre is
  nearest the cursor); the *hand* picks a bubble up while the button is
  held and lets it go when it is released. Keys 3 and 4, the mouse wheel
  or a click on the toolbar choose the tool; Z is the left button.
- A bubble let go *fully* inside the pink target box stays there: a jewel
  is boxed (it scores, stops, and takes the ``boxed_jewel`` look in its
  own colour); a peanut never counts and flies out. A bubble let go only
  *partly* inside flies back out, toward the packing box.
- Loose bubbles drift in the yellow packing box (no faster than
  ``drift_speed``, turning back at its walls); one outside it flies back
  in at ``fly_speed``.
- The round lasts ``round_seconds`` of game time, or until every peanut is
  popped and every jewel popped or boxed. Then the game is over (Enter
  plays again) and the background fades from white to black.
- The score: see :func:`values` and :func:`final_bonus`. A perfect game
  (every peanut popped and every jewel boxed, by ``par_seconds``) scores
  exactly ``MAXSCORE`` = 1000.

Everything runs on whole columns (the pick, the drift, the fly-back), one
held bubble and one click per step at most.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from popecs.config.errors import ConfigError
from popecs.config.schema import Field
from popecs.ecs import priorities
from popecs.ecs.columns import ColumnSpec
from popecs.ecs.components import Counters, Player, Score, tag
from popecs.ecs.system import System
from popecs.ecs.world import World
from popecs.events import emit
from popecs.input.state import InputState
from popecs.render.components import sprite_row_values
from popecs.tools.picking import pick_row

Peanut = tag("Peanut")
Jewel = tag("Jewel")
Bubble = tag("Bubble")

#: a perfect game's score, exactly (Pop's MAXSCORE)
MAXSCORE = 1000
#: the tools, in toolbar (and wheel) order
TOOLS = ("pin", "hand")
#: the per-body column that says where a bubble is in the game
STATE_COLUMN = "pnp_state"
LOOSE, HELD, BOXED = 0, 1, 2
#: world.resources key of the round's state (saved, part of the digest)
KEY = "picknpop"
#: world.resources key the runner reads the background colour from each frame
BACKGROUND = "background"

RULES_SCHEMA = {
    "round_seconds": Field("positive", 45.0, doc="how long a round lasts, in game seconds"),
    "packing_box": Field("any", [0.5, 0.6, 13.5, 11.6],
                         doc="the yellow packing box: [xmin, ymin, xmax, ymax] in world units"),
    "target_box": Field("any", [15.75, 2.5, 23.25, 9.5],
                        doc="the pink target box: [xmin, ymin, xmax, ymax] in world units"),
    "toolbar": Field("vec2", [21.6, 12.6], doc="where the first toolbar button sits (the next one 1.3 to its right)"),
    "peanuts": Field("vec2", [20, 28], doc="[least, most] peanuts in a round (drawn from the seed)"),
    "jewels": Field("vec2", [4, 7], doc="[least, most] jewels in a round"),
    "peanut_share": Field("int", 500, low=0, high=MAXSCORE, doc="points all the peanuts are worth together"),
    "jewel_share": Field("int", 400, low=0, high=MAXSCORE, doc="points all the jewels boxed are worth together"),
    "time_share": Field("int", 100, low=0, high=MAXSCORE, doc="the time bonus of a perfect clear by par_seconds"),
    "par_seconds": Field("nonneg", 30.0, doc="a perfect clear by then earns the whole time bonus"),
    "jewel_penalty": Field("int", 50, low=0, high=MAXSCORE, doc="points a popped jewel costs"),
    "drift_speed": Field("positive", 1.5, doc="loose bubbles in the packing box drift no faster than this"),
    "fly_speed": Field("positive", 9.0, doc="a bubble outside the packing box flies back in at this speed"),
    "fade_seconds": Field("positive", 1.0, doc="seconds the background takes from white to black at the end"),
}


# -- geometry (whole arrays) ------------------------------------------------
def inside(pos: np.ndarray, radius: np.ndarray, box: tuple[float, float, float, float]) -> np.ndarray:
    """Per body, whether its whole disc is inside ``box`` (xmin, ymin, xmax, ymax)."""
    x0, y0, x1, y1 = box
    ok: np.ndarray = ((pos[:, 0] - radius >= x0) & (pos[:, 0] + radius <= x1)
                      & (pos[:, 1] - radius >= y0) & (pos[:, 1] + radius <= y1))
    return ok


def overlaps(pos: np.ndarray, radius: np.ndarray, box: tuple[float, float, float, float]) -> np.ndarray:
    """Per body, whether any of its disc is inside ``box`` (the disc meets the rectangle)."""
    x0, y0, x1, y1 = box
    dx = pos[:, 0] - np.clip(pos[:, 0], x0, x1)
    dy = pos[:, 1] - np.clip(pos[:, 1], y0, y1)
    hit: np.ndarray = dx * dx + dy * dy < radius * radius
    return hit


def _box(rules: dict[str, Any], key: str) -> tuple[float, float, float, float]:
    x0, y0, x1, y1 = (float(v) for v in rules[key])
    return x0, y0, x1, y1


# -- the score ----------------------------------------------------------------
def values(rules: dict[str, Any], peanuts: int, jewels: int) -> dict[str, int]:
    """What each thing is worth in a round with ``peanuts`` and ``jewels``.

    A peanut is worth ``peanut_share // peanuts``, a boxed jewel
    ``jewel_share // jewels``; the correction (Pop's ``_scorecorrection``) is
    what integer division leaves over, ``MAXSCORE - time_share`` minus every
    peanut and jewel, so that a perfect game adds up to exactly MAXSCORE.
    """
    peanut = rules["peanut_share"] // max(1, peanuts)
    jewel = rules["jewel_share"] // max(1, jewels)
    correction = MAXSCORE - rules["time_share"] - peanut * peanuts - jewel * jewels
    return {"peanut": peanut, "jewel": jewel, "penalty": rules["jewel_penalty"], "correction": correction}


def time_bonus(rules: dict[str, Any], seconds: float) -> int:
    """The time bonus of a perfect clear after ``seconds``: all of ``time_share`` by par, then less, to 0 at the end."""
    par, length, share = float(rules["par_seconds"]), float(rules["round_seconds"]), int(rules["time_share"])
    if seconds <= par:
        return share
    if seconds >= length:
        return 0
    return int(share * (length - seconds) / (length - par))


def final_bonus(rules: dict[str, Any], state: dict[str, Any], seconds: float) -> int:
    """What the end of the round adds: for a perfect clear, the time bonus and the correction; otherwise 0."""
    if state["popped"] == state["peanuts"] and state["boxed"] == state["jewels"]:
        return time_bonus(rules, seconds) + int(state["correction"])
    return 0


def round_state(world: World) -> dict[str, Any]:
    """The round's state in ``world.resources`` (tool, held bubble, counts, values, the end)."""
    state: dict[str, Any] = world.resources[KEY]
    return state


def seconds_left(game: Any) -> float:
    """Game seconds left in the round (0 once it is over)."""
    state = round_state(game.world)
    if state["ended"] is not None:
        return 0.0
    left: float = max(0.0, float(game.config.rules["round_seconds"]) - (game.world.time - float(state["start"])))
    return left


# -- the step -----------------------------------------------------------------
class PickNPopSystem(System):
    """Each step, after input and before the forces: the tools, the boxes, the drift and the round's end."""

    priority = priorities.LISTENERS - 10
    keeps_time = True  # the background fades on after the game is over (the world is frozen then)

    def __init__(self, world: World, game: Any) -> None:
        super().__init__(world)
        self.game = game

    def process(self, dt: float) -> None:
        game, world = self.game, self.world
        state = round_state(world)
        if game.game_over:
            self._fade(state, game.clock.step)
            return
        world.resources[BACKGROUND] = [1.0, 1.0, 1.0]
        rules = game.config.rules
        inp = InputState.of(world)
        self._choose_tool(state, inp)
        mouse = inp.mouse
        clicked = inp.pressed("mouse_left") and mouse is not None
        if clicked and mouse is not None and self._toolbar_click(state, mouse):
            clicked = False
        if state["tool"] == "pin" and clicked and mouse is not None:
            pop_at(game, mouse)
        elif state["tool"] == "hand":
            if state["held"] < 0 and clicked and mouse is not None:
                grab_at(game, mouse)
            elif state["held"] >= 0:
                if inp.is_down("mouse_left") and mouse is not None:
                    carry_to(game, mouse)
                else:
                    let_go(game)
        if dt > 0:
            drift(game)
        elapsed = world.time - state["start"]
        peanuts_left = state["peanuts"] - state["popped"]
        jewels_left = state["jewels"] - state["boxed"] - state["jewels_popped"]
        if peanuts_left == 0 and jewels_left == 0:
            end_round(game, elapsed, "cleared")
        elif elapsed + dt >= rules["round_seconds"] - 1e-9:  # this step takes the clock to the end
            end_round(game, rules["round_seconds"], "time")

    def _choose_tool(self, state: dict[str, Any], inp: InputState) -> None:
        """Keys 3 / 4 pick the pin / the hand; each wheel click goes to the next (or previous) tool."""
        tool = state["tool"]
        if inp.pressed("pin_tool"):
            tool = "pin"
        if inp.pressed("hand_tool"):
            tool = "hand"
        wheel = round(inp.wheel)
        if wheel:
            tool = TOOLS[(TOOLS.index(tool) - wheel) % len(TOOLS)]
        self._set_tool(state, tool)

    def _toolbar_click(self, state: dict[str, Any], mouse: tuple[float, float]) -> bool:
        """A click on a toolbar button picks its tool (and does nothing else)."""
        for i, (x, y) in enumerate(toolbar_positions(self.game.config.rules)):  # bounded by the two tools
            if math.hypot(mouse[0] - x, mouse[1] - y) <= BUTTON_RADIUS:
                self._set_tool(state, TOOLS[i])
                return True
        return False

    def _set_tool(self, state: dict[str, Any], tool: str) -> None:
        if tool == state["tool"]:
            return
        if state["held"] >= 0:
            let_go(self.game)
        state["tool"] = tool
        place_tool_ring(self.game)
        emit(self.world, "tool")

    def _fade(self, state: dict[str, Any], step: float) -> None:
        """After the end: the background goes from white to black over ``fade_seconds``."""
        state["fade"] = float(state["fade"]) + step
        shade = max(0.0, 1.0 - state["fade"] / self.game.config.rules["fade_seconds"])
        self.world.resources[BACKGROUND] = [shade, shade, shade]


BUTTON_RADIUS = 0.5


def toolbar_positions(rules: dict[str, Any]) -> list[tuple[float, float]]:
    """Where each tool's button sits, in TOOLS order."""
    x, y = rules["toolbar"]
    return [(float(x) + 1.3 * i, float(y)) for i in range(len(TOOLS))]


def place_tool_ring(game: Any) -> None:
    """Put the ring round the active tool's button."""
    world = game.world
    rows = game.prefab_rows("tool_ring")
    if len(rows):
        tool = round_state(world)["tool"]
        world.columns.pos[rows] = toolbar_positions(game.config.rules)[TOOLS.index(tool)]
        world.columns.prev_pos[rows] = world.columns.pos[rows]


def _scorekeeper(game: Any) -> tuple[Score, Counters]:
    player = game.world.first(Player)
    return game.world.component(player, Score), game.world.component(player, Counters)


def bubble_under(world: World, point: tuple[float, float], *, loose_only: bool = True) -> int:
    """The row of the bubble under ``point`` (the one whose centre is nearest), or -1."""
    cols = world.columns
    bubbles = np.zeros(len(cols), bool)
    rows = world.rows_of(world.ids_with(Bubble), missing=-1)
    bubbles[rows[rows >= 0]] = True
    if loose_only:
        bubbles &= cols.column(STATE_COLUMN) == LOOSE
    pending = world.rows_of(world.pending_delete_ids(), missing=-1)
    bubbles[pending[pending >= 0]] = False
    return pick_row(cols.pos, cols.radius, point, candidates=bubbles)


def pop_at(game: Any, point: tuple[float, float]) -> int:
    """The pin's click: pop the loose bubble under ``point`` (a peanut scores, a jewel costs); its entity or -1."""
    world = game.world
    row = bubble_under(world, point)
    if row < 0:
        return -1
    entity = int(world.columns.entity[row])
    state = round_state(world)
    score, counters = _scorekeeper(game)
    if world.has(Jewel, [entity])[0]:
        state["jewels_popped"] += 1
        score.add(-int(state["values"]["penalty"]))
        counters.bump("jewels_popped")
        emit(world, "bad_pop", positions=world.columns.pos[row:row + 1].copy())
    else:
        state["popped"] += 1
        score.add(int(state["values"]["peanut"]))
        counters.bump("peanuts_popped")
        emit(world, "pop", positions=world.columns.pos[row:row + 1].copy())
    world.delete_rows_later(np.array([row]))
    return entity


def grab_at(game: Any, point: tuple[float, float]) -> int:
    """The hand's click: pick up the loose bubble under ``point``; its entity or -1."""
    world = game.world
    row = bubble_under(world, point)
    if row < 0:
        return -1
    cols = world.columns
    entity = int(cols.entity[row])
    state = round_state(world)
    state["held"] = entity
    state["offset"] = [float(cols.pos[row, 0] - point[0]), float(cols.pos[row, 1] - point[1])]
    cols.column(STATE_COLUMN)[row] = HELD
    cols.fixed[row] = True
    cols.vel[row] = 0.0
    emit(world, "grab")
    return entity


def carry_to(game: Any, point: tuple[float, float]) -> None:
    """Move the held bubble with the cursor (keeping where on it the hand took it), inside the world."""
    world = game.world
    state = round_state(world)
    row = world.row_of(state["held"])
    cols, b = world.columns, world.border
    r = float(cols.radius[row])
    x = min(max(point[0] + state["offset"][0], b.xmin + r), b.xmax - r)
    y = min(max(point[1] + state["offset"][1], b.ymin + r), b.ymax - r)
    cols.pos[row] = (x, y)
    cols.vel[row] = 0.0


def let_go(game: Any) -> str:
    """Drop the held bubble: boxed (a jewel fully in the target), flown out (partly in), or loose; says which."""
    world = game.world
    state = round_state(world)
    entity, state["held"] = state["held"], -1
    if entity < 0 or not world.exists(entity):
        return "none"
    row = world.row_of(entity)
    cols = world.columns
    rules = game.config.rules
    target = _box(rules, "target_box")
    pos, radius = cols.pos[row:row + 1], cols.radius[row:row + 1]
    is_jewel = bool(world.has(Jewel, [entity])[0])
    cols.fixed[row] = False
    cols.column(STATE_COLUMN)[row] = LOOSE
    if is_jewel and inside(pos, radius, target)[0]:
        box_jewel(game, row)
        return "boxed"
    if overlaps(pos, radius, target)[0]:
        cols.vel[row] = _fly_home(rules, pos)[0]
        _scorekeeper(game)[1].bump("fly_outs")
        emit(world, "fly_out", positions=pos.copy())
        return "flew out"
    return "loose"


def box_jewel(game: Any, row: int) -> None:
    """A jewel fully inside the target box: it stays, scores, and looks boxed (in its own colour)."""
    world = game.world
    cols = world.columns
    state = round_state(world)
    cols.column(STATE_COLUMN)[row] = BOXED
    cols.fixed[row] = True
    cols.vel[row] = 0.0
    for name, value in game.boxed_look.items():  # bounded by the sprite columns
        if name != "color":
            cols.column(name)[row] = value
    state["boxed"] += 1
    score, counters = _scorekeeper(game)
    score.add(int(state["values"]["jewel"]))
    counters.bump("jewels_boxed")
    emit(world, "boxed", positions=cols.pos[row:row + 1].copy())


def _fly_home(rules: dict[str, Any], pos: np.ndarray) -> np.ndarray:
    """(n, 2) velocities at ``fly_speed`` toward the packing box's centre."""
    x0, y0, x1, y1 = _box(rules, "packing_box")
    d = np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1)]) - pos
    n = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-9)
    vel: np.ndarray = d / n[:, None] * float(rules["fly_speed"])
    return vel


def drift(game: Any) -> None:
    """Loose bubbles: outside the packing box, fly home; inside, turn back at its walls and drift no faster."""
    world = game.world
    cols = world.columns
    n = len(cols)
    if n == 0:
        return
    rows = np.flatnonzero(cols.column(STATE_COLUMN)[:n] == LOOSE)
    rows = rows[world.has(Bubble, cols.entity[rows])] if len(rows) else rows
    if not len(rows):
        return
    rules = game.config.rules
    x0, y0, x1, y1 = _box(rules, "packing_box")
    pos, vel, r = cols.pos[rows], cols.vel[rows], cols.radius[rows]
    home = (pos[:, 0] >= x0) & (pos[:, 0] <= x1) & (pos[:, 1] >= y0) & (pos[:, 1] <= y1)
    away = ~home
    if away.any():
        vel[away] = _fly_home(rules, pos[away])
    vx, vy = vel[:, 0], vel[:, 1]
    vx[home & (pos[:, 0] - r < x0) & (vx < 0)] *= -1.0
    vx[home & (pos[:, 0] + r > x1) & (vx > 0)] *= -1.0
    vy[home & (pos[:, 1] - r < y0) & (vy < 0)] *= -1.0
    vy[home & (pos[:, 1] + r > y1) & (vy > 0)] *= -1.0
    speed = np.hypot(vx, vy)
    fast = home & (speed > rules["drift_speed"])
    vel[fast] *= (rules["drift_speed"] / speed[fast])[:, None]
    cols.vel[rows] = vel


def end_round(game: Any, seconds: float, why: str) -> None:
    """The round is over after ``seconds``: the end bonus (a perfect clear), the message, game over."""
    world = game.world
    state = round_state(world)
    if state["ended"] is not None:
        return
    if state["held"] >= 0:
        let_go(game)
    bonus = final_bonus(game.config.rules, state, seconds)
    score = _scorekeeper(game)[0]
    score.add(bonus)
    state["bonus"] = bonus
    state["ended"] = float(seconds)
    state["why"] = why
    perfect = score.value == MAXSCORE
    head = "Perfect!" if perfect else "Cleared!" if why == "cleared" else "Time!"
    game.message = f"{head} {score.value} / {MAXSCORE} - Enter plays again"
    game.game_over = True


# -- the hooks ----------------------------------------------------------------
def _check(game: Any) -> None:
    cfg, rules = game.config, game.config.rules
    for key in ("packing_box", "target_box"):
        box = rules[key]
        numbers = isinstance(box, list) and len(box) == 4 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in box)
        if not numbers or not (box[0] < box[2] and box[1] < box[3]):
            raise ConfigError(cfg.file, f"rules.{key}", f"must be [xmin, ymin, xmax, ymax] with min < max, got {box!r}")
    for key in ("peanuts", "jewels"):
        lo_hi = rules[key]
        if not all(isinstance(v, int) for v in lo_hi) or not (1 <= lo_hi[0] <= lo_hi[1] <= 1000):
            raise ConfigError(cfg.file, f"rules.{key}", f"must be [least, most] with 1 <= least <= most <= 1000, "
                                                        f"got {lo_hi!r}")
    shares = rules["peanut_share"] + rules["jewel_share"] + rules["time_share"]
    if shares > MAXSCORE:
        raise ConfigError(cfg.file, "rules", f"peanut_share + jewel_share + time_share must be at most {MAXSCORE}, "
                                             f"got {shares}")
    if rules["par_seconds"] >= rules["round_seconds"]:
        raise ConfigError(cfg.file, "rules.par_seconds",
                          f"must be less than round_seconds ({rules['round_seconds']:g}), got {rules['par_seconds']:g}")
    for name in ("peanuts", "jewels"):
        if name not in cfg.spawners:
            raise ConfigError(cfg.file, f"spawners.{name}", "is required: PickNPop's rules spawn the round from it")
    for name in ("packing_box", "target_box", "pin_button", "hand_button", "tool_ring", "boxed_jewel"):
        if name not in cfg.prefabs:
            raise ConfigError(cfg.file, f"prefabs.{name}", "is required by PickNPop's rules")


def setup(game: Any) -> None:
    """Check the rules, add the state column, learn the boxed look and add the step system."""
    _check(game)
    game.world.add_column(STATE_COLUMN, ColumnSpec(np.int8, (), LOOSE))
    prefabs = game.prefabs
    look = prefabs._sprite(game.config.prefabs["boxed_jewel"])
    game.boxed_look = sprite_row_values(look, prefabs.book_layer["boxed_jewel"])
    game.add_system(PickNPopSystem(game.world, game))


def populate(game: Any) -> None:
    """A new round: the boxes and toolbar, a drawn number of peanuts and jewels, the values, the clock."""
    world, rules, cfg = game.world, game.config.rules, game.config
    for name, key in (("packing_box", "packing_box"), ("target_box", "target_box")):
        x0, y0, x1, y1 = _box(rules, key)
        game.prefabs.spawn(name, (0.5 * (x0 + x1), 0.5 * (y0 + y1)))
    for name, at in zip(("pin_button", "hand_button"), toolbar_positions(rules), strict=True):
        game.prefabs.spawn(name, at)
    peanuts = int(world.rng.integers(rules["peanuts"][0], rules["peanuts"][1] + 1))
    jewels = int(world.rng.integers(rules["jewels"][0], rules["jewels"][1] + 1))
    world.resources[KEY] = {
        "tool": "pin", "held": -1, "offset": [0.0, 0.0], "start": float(world.time),
        "peanuts": peanuts, "jewels": jewels, "popped": 0, "boxed": 0, "jewels_popped": 0,
        "values": values(rules, peanuts, jewels), "correction": values(rules, peanuts, jewels)["correction"],
        "ended": None, "why": "", "bonus": 0, "fade": 0.0,
        "target_box": [float(v) for v in rules["target_box"]], "dt": float(game.clock.step),
    }
    world.resources[BACKGROUND] = [1.0, 1.0, 1.0]
    game.prefabs.spawn("tool_ring", toolbar_positions(rules)[0])
    game.spawners.spawn_many(cfg.spawners["peanuts"], peanuts, later=False)
    game.spawners.spawn_many(cfg.spawners["jewels"], jewels, later=False)
    place_tool_ring(game)


def summary(game: Any) -> dict[str, Any]:
    """PickNPop's report fields (and HUD fields: left, peanuts, jewels, tool)."""
    state = round_state(game.world)
    return {
        "left": math.ceil(seconds_left(game) - 1e-9),
        "peanuts": state["peanuts"] - state["popped"],
        "jewels": f"{state['boxed']}/{state['jewels']}",
        "tool": state["tool"],
        "peanuts_total": state["peanuts"],
        "jewels_total": state["jewels"],
        "peanuts_popped": state["popped"],
        "jewels_boxed": state["boxed"],
        "jewels_popped": state["jewels_popped"],
        "round_end": state["why"],
        "end_bonus": state["bonus"],
    }
