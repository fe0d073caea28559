"""Dambuilder's rules: the dam's walls you edit with the mouse, the drain, and the score.

- **Walls.** Every ``DamWall`` entity is one static box wall
  (:class:`popecs.collisions.walls.Wall`) ``wall_length`` long and
  ``wall_thickness`` thick, lying along its heading (flat at 0, upright at
  pi/2). The entity is the wall's handle and picture and meets nothing
  itself; :class:`DamSystem` rebuilds the collision walls from the wall
  entities whenever one of them moved, turned, came or went.
- **Editing** (the game's own mouse controls, Pop's Drag, Replicate and Pin
  cursors): hold the left button on a wall to drag it (it keeps its offset
  from the cursor and stays inside the basin); "=" copies the wall under
  the cursor ``replicate_offset`` away (or puts a new flat wall at the cursor),
  up to ``max_walls``; a right click (the pin) removes the wall under the
  cursor; R, the middle button or the wheel turns it a quarter turn.
- **Flow and score.** A critter whose centre sinks below ``drain_height``
  has passed the dam: it goes and scores ``round(points_per_second * s)``,
  ``s`` its seconds in the basin. A critter still in the basin after
  ``drown_time`` s is stuck: it goes and scores nothing. So a dam that
  stops the flow scores nothing, and with critters pouring in at a fixed
  rate a slower flow scores more (each passing critter brings its longer
  time). No critter passing for ``blocked_after`` s while some wait shows
  "The dam is blocked".
- **Restart.** There is no game over; Enter starts over at any time: the
  parked walls, no critters, score 0.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from popecs.collisions.walls import Wall
from popecs.config.errors import ConfigError
from popecs.config.schema import Field
from popecs.ecs import priorities
from popecs.ecs.components import Counters, Score, tag
from popecs.ecs.system import System
from popecs.events import emit
from popecs.input.state import InputState

Critter = tag("Critter")
DamWall = tag("DamWall")

RULES_SCHEMA = {
    "wall_length": Field("positive", 4.0, doc="every wall's length along its heading"),
    "wall_thickness": Field("positive", 0.4, doc="every wall's thickness across its heading"),
    "wall_bounciness": Field("unit", 0.3, doc="a wall's restitution (times the critter's bounciness)"),
    "max_walls": Field("int", 12, low=0, high=1000, doc="replicate adds no walls beyond this many"),
    "min_walls": Field("int", 0, low=0, high=1000, doc="remove takes no walls below this many"),
    "drain_height": Field("number", 0.8, doc="a critter whose centre sinks below this height has passed the dam"),
    "points_per_second": Field("nonneg", 1.0, doc="a passed critter scores round(this * its seconds in the basin)"),
    "drown_time": Field("positive", 25.0, doc="a critter still in the basin after this many seconds goes, scoring 0"),
    "blocked_after": Field("positive", 6.0, doc="no critter passed for this long while some wait: the dam is blocked"),
    "pick_margin": Field("nonneg", 0.3, doc="how far outside a wall's box the cursor still picks it"),
    "replicate_offset": Field("vec2", [0.0, -1.2], doc="where replicate puts the copy, from the wall it copies"),
}

#: world.resources key of the dam's state: the grabbed wall and its offset, the flow's figures
DAM = "dam"
#: the messages the HUD shows mid-screen
BLOCKED_MESSAGE = "The dam is blocked - open a way through"
#: upright walls: a heading within this of pi/2 (mod pi)
_QUARTER = 0.5 * math.pi


def dam_state(world: Any) -> dict[str, Any]:
    """The dam's state in ``world.resources`` (saved, part of the digest), made on first use."""
    state: dict[str, Any] = world.resources.setdefault(DAM, {})
    state.setdefault("grab", -1)
    state.setdefault("offset", [0.0, 0.0])
    state.setdefault("last_pass", float(world.time))
    state.setdefault("transit_sum", 0.0)
    return state


def is_upright(heading: np.ndarray) -> np.ndarray:
    """Whether each heading lies upright (nearer pi/2 than 0, mod pi)."""
    return np.asarray(np.abs(np.cos(heading)) < math.cos(0.25 * math.pi))


def wall_boxes(centres: np.ndarray, headings: np.ndarray, length: float, thickness: float) -> np.ndarray:
    """(n, 4) boxes ``xmin, ymin, xmax, ymax`` of walls at ``centres`` lying along ``headings``."""
    up = is_upright(headings)
    half = np.where(up[:, None], [0.5 * thickness, 0.5 * length], [0.5 * length, 0.5 * thickness])
    return np.concatenate([centres - half, centres + half], axis=1).reshape(-1, 4)


def wall_ids(world: Any) -> np.ndarray:
    """The live dam walls' entity ids, in id order (the pending deletes left out)."""
    ids: np.ndarray = world.ids_with(DamWall)
    gone = world.pending_delete_ids()
    return ids[~np.isin(ids, gone)] if len(gone) else ids


def dam_boxes(game: Any) -> tuple[np.ndarray, np.ndarray]:
    """The live walls' ids and their boxes."""
    world, rules = game.world, game.config.rules
    ids = wall_ids(world)
    rows = world.rows_of(ids)
    cols = world.columns
    return ids, wall_boxes(cols.pos[rows], cols.heading[rows], rules["wall_length"], rules["wall_thickness"])


def wall_at(game: Any, point: tuple[float, float] | None) -> int:
    """The wall under ``point`` (within ``pick_margin``; the newest when several): its id, or -1."""
    if point is None:
        return -1
    ids, box = dam_boxes(game)
    m = game.config.rules["pick_margin"]
    x, y = point
    inside = (box[:, 0] - m <= x) & (x <= box[:, 2] + m) & (box[:, 1] - m <= y) & (y <= box[:, 3] + m)
    found = np.flatnonzero(inside)
    return int(ids[found[-1]]) if len(found) else -1


class DamSystem(System):
    """Each step after the input, before the listeners: the mouse edits the dam, and the walls follow the entities."""

    priority = priorities.INPUT - 20  # after the input (and the developer's cursor tools), before everything

    def __init__(self, world: Any, game: Any) -> None:
        super().__init__(world)
        self.game = game
        self._synced: np.ndarray | None = None

    def process(self, dt: float) -> None:
        if InputState.of(self.world).pressed("restart") and not self.game.game_over:
            self.game.restart()  # Dambuilder has no game over: Enter starts over at any time (Pop's Game | Restart)
        self.edit()
        self.sync_walls()

    # -- editing -------------------------------------------------------------
    def edit(self) -> None:
        """Drag, replicate, remove and turn walls, as this step's mouse and keys say."""
        game, world = self.game, self.world
        state = InputState.of(world)
        dam = dam_state(world)
        mouse = state.mouse
        grabbed = int(dam["grab"])
        if grabbed >= 0 and not world.exists(grabbed):
            grabbed = dam["grab"] = -1
        if grabbed >= 0 and (not state.is_down("grab") or mouse is None):
            dam["grab"] = -1
            emit(world, "wall_drop", positions=[tuple(world.body(grabbed).position)])
            grabbed = -1
        elif grabbed < 0 and state.pressed("grab"):
            picked = wall_at(game, mouse)
            if picked >= 0 and mouse is not None:
                x, y = world.body(picked).position
                dam["grab"], dam["offset"] = picked, [x - mouse[0], y - mouse[1]]
                grabbed = picked
                emit(world, "wall_grab", positions=[(x, y)])
        if grabbed >= 0 and mouse is not None:
            self.place(grabbed, (mouse[0] + dam["offset"][0], mouse[1] + dam["offset"][1]))
        if state.pressed("replicate") and mouse is not None:
            self.replicate(wall_at(game, mouse), mouse)
        if state.pressed("remove"):
            self.remove(wall_at(game, mouse))
        turns = int(state.pressed("rotate")) + int(state.wheel != 0.0)
        if turns:
            target = grabbed if grabbed >= 0 else wall_at(game, mouse)
            if target >= 0:
                self.turn(target)

    def place(self, wall: int, centre: tuple[float, float]) -> None:
        """Move ``wall``'s centre to ``centre``, kept so the whole wall stays inside the basin (a teleport)."""
        world, rules = self.world, self.game.config.rules
        row = world.row_of(wall)
        box = wall_boxes(np.array([centre], float), world.columns.heading[row:row + 1],
                         rules["wall_length"], rules["wall_thickness"])[0]
        hx, hy = 0.5 * (box[2] - box[0]), 0.5 * (box[3] - box[1])
        b = world.border
        x = min(max(centre[0], b.xmin + hx), b.xmax - hx)
        y = min(max(centre[1], b.ymin + hy), b.ymax - hy)
        world.columns.pos[row] = (x, y)
        world.columns.prev_pos[row] = (x, y)

    def replicate(self, source: int, mouse: tuple[float, float]) -> int:
        """A copy of wall ``source`` beside it (for -1: a new flat wall at ``mouse``); returns it, or -1 at the cap."""
        game, world, rules = self.game, self.world, self.game.config.rules
        if len(wall_ids(world)) >= rules["max_walls"]:
            return -1
        if source >= 0:
            x, y = world.body(source).position
            heading = float(world.columns.heading[world.row_of(source)])
            dx, dy = rules["replicate_offset"]
            at, name = (x + dx, y + dy), "wall_upright" if is_upright(np.array([heading]))[0] else "wall"
        else:
            at, name = mouse, "wall"
        made = game.prefabs.spawn(name, at)
        self.place(made, at)
        if game.player is not None:
            world.component(game.player, Counters).bump("walls_added")
        emit(world, "wall_add", positions=[tuple(world.body(made).position)])
        return int(made)

    def remove(self, wall: int) -> bool:
        """Remove ``wall`` (Pop's pin): False for -1 or at ``min_walls``."""
        world = self.world
        if wall < 0 or len(wall_ids(world)) <= self.game.config.rules["min_walls"]:
            return False
        where = tuple(world.body(wall).position)
        dam = dam_state(world)
        if int(dam["grab"]) == wall:
            dam["grab"] = -1
        world.delete(wall)
        if self.game.player is not None:
            world.component(self.game.player, Counters).bump("walls_removed")
        emit(world, "wall_remove", positions=[where])
        return True

    def turn(self, wall: int) -> None:
        """Turn ``wall`` a quarter turn about its centre (flat <-> upright), kept inside the basin."""
        world = self.world
        row = world.row_of(wall)
        cols = world.columns
        upright = bool(is_upright(cols.heading[row:row + 1])[0])
        cols.heading[row] = cols.prev_heading[row] = 0.0 if upright else _QUARTER
        self.place(wall, tuple(cols.pos[row]))
        emit(world, "wall_turn", positions=[tuple(cols.pos[row])])

    # -- the collision walls ---------------------------------------------------
    def sync_walls(self) -> None:
        """Make the collision walls the wall entities' boxes, when these changed (a rebuild of at most max_walls)."""
        game = self.game
        _, box = dam_boxes(game)
        if self._synced is not None and self._synced.shape == box.shape and np.array_equal(self._synced, box):
            return
        rules = game.config.rules
        layers = game.config.layers
        layer, mask = 1 << layers.index("wall"), 1 << layers.index("critter")
        # one Wall per wall entity: bounded by max_walls, and only on a step when the dam changed
        game.collisions.walls.replace([Wall(x0, y0, x1, y1, bounciness=rules["wall_bounciness"], layer=layer, mask=mask)
                                       for x0, y0, x1, y1 in box.tolist()])
        self._synced = box.copy()


class FlowSystem(System):
    """Each step after the collisions: critters at the drain pass and score; critters stuck too long go."""

    priority = priorities.RULES

    def __init__(self, world: Any, game: Any) -> None:
        super().__init__(world)
        self.game = game

    def process(self, dt: float) -> None:
        game, world, rules = self.game, self.world, self.game.config.rules
        dam = dam_state(world)
        rows = world.rows_of(world.ids_with(Critter))
        cols = world.columns
        age = cols.age[rows]
        passed = rows[cols.pos[rows, 1] < rules["drain_height"]]
        stuck = rows[(cols.pos[rows, 1] >= rules["drain_height"]) & (age > rules["drown_time"])]
        player = game.player
        counters = world.try_component(player, Counters) if player is not None else None
        if len(passed):
            seconds = cols.age[passed]
            points = int(np.rint(rules["points_per_second"] * seconds).sum())
            score = world.try_component(player, Score) if player is not None else None
            if score is not None:
                score.add(points)
            if counters is not None:
                counters.bump("passed", len(passed))
            dam["transit_sum"] = float(dam["transit_sum"]) + float(seconds.sum())
            dam["last_pass"] = float(world.time)
            emit(world, "passed", len(passed), cols.pos[passed])
            world.delete_rows_later(passed)
        if len(stuck):
            if counters is not None:
                counters.bump("stuck", len(stuck))
            emit(world, "stuck", len(stuck), cols.pos[stuck])
            world.delete_rows_later(stuck)
        waiting = bool((age > rules["blocked_after"]).any())
        blocked = waiting and world.time - float(dam["last_pass"]) > rules["blocked_after"]
        dam["blocked"] = blocked
        if not game.game_over:
            game.message = BLOCKED_MESSAGE if blocked else ""


def setup(game: Any) -> None:
    """Check the rules' figures and add the dam's systems (called once when the game is built)."""
    cfg, rules = game.config, game.config.rules
    for layer in ("wall", "critter"):
        if layer not in cfg.layers:
            raise ConfigError(cfg.file, "collision.layers", f"must name a {layer!r} layer: Dambuilder's walls "
                              f"stop the {layer!r}s (declared: {', '.join(cfg.layers) or '(none)'})")
    for name in ("wall", "wall_upright"):
        if name not in cfg.prefabs:
            raise ConfigError(cfg.file, f"prefabs.{name}", "is required: Dambuilder's walls are made from it")
    if rules["min_walls"] > rules["max_walls"]:
        raise ConfigError(cfg.file, "rules.min_walls",
                          f"must be at most max_walls ({rules['max_walls']}), got {rules['min_walls']}")
    b = game.world.border
    if not (b.ymin < rules["drain_height"] < b.ymax):
        raise ConfigError(cfg.file, "rules.drain_height",
                          f"must lie inside the world's height ({b.ymin:g} to {b.ymax:g}), "
                          f"got {rules['drain_height']:g}")
    game.dam = game.add_system(DamSystem(game.world, game))
    game.add_system(FlowSystem(game.world, game))


def populate(game: Any) -> None:
    """After each (re)start: a fresh dam state, and the collision walls rebuilt from the new wall entities."""
    game.world.resources.pop(DAM, None)
    dam_state(game.world)
    game.dam.sync_walls()


def mean_transit(game: Any) -> float:
    """The passed critters' mean seconds in the basin (0 before any passed)."""
    player = game.player
    counters = game.world.try_component(player, Counters) if player is not None else None
    passed = counters["passed"] if counters is not None else 0
    return round(float(dam_state(game.world)["transit_sum"]) / passed, 2) if passed else 0.0


def summary(game: Any) -> dict[str, Any]:
    """Dambuilder's extra report fields."""
    world = game.world
    player = game.player
    counters = world.try_component(player, Counters) if player is not None else None
    return {
        "passed": counters["passed"] if counters else 0,
        "stuck": counters["stuck"] if counters else 0,
        "walls": len(wall_ids(world)),
        "walls_added": counters["walls_added"] if counters else 0,
        "walls_removed": counters["walls_removed"] if counters else 0,
        "critters": len(world.ids_with(Critter)),
        "mean_transit": mean_transit(game),
        "blocked": bool(dam_state(world).get("blocked", False)),
    }
