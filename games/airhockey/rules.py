"""Airhockey's rules: what the world configuration can't say.

- The table: the end walls (static boxes with a gap for each goal mouth)
  are added here; the side walls and the backs of the goal pockets are the
  world's border, off which the puck bounces.
- Halves: every striker (tag ``Striker``) stays on its own half, the
  player's (tag ``Player``) left of the centre line, the robot's right of
  it, its whole disc inside, in bulk (:func:`clamp_to_halves`), after the
  motion and again after the collisions.
- The robot: a seek force (``[forces.robot_seek]``) pulls it toward the
  ``robot_aim`` marker, which :class:`RobotAimSystem` puts each step where
  the robot should go: through the puck from behind when the puck is on
  its half and it is behind it, round the puck when it is in front, and in
  front of its own goal while the puck is on the other half
  (:func:`aim_points`, one numpy pass for any number of strikers; the
  autopilot uses it for the player).
- Goals: a puck whose centre passes an end wall's face inside a goal mouth
  is in that goal; the goal's ``target_entity`` (Pop's target field, set
  from ``[rules].goal_scorers``) names who scores. The puck then waits at
  rest ``faceoff_x`` into the conceding side. First to ``win_score`` ends
  the game (Enter restarts it with 0 - 0).
- Events: ``strike`` (a striker meets the puck: the configuration's
  contacts), ``bump`` (the puck off a wall), ``score`` (you scored, raised
  by popecs), ``concede`` (the robot scored) and ``game_over``.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from popecs.collisions.handlers import ContactEvents
from popecs.collisions.walls import Wall
from popecs.config.errors import ConfigError
from popecs.config.schema import Field
from popecs.ecs import priorities
from popecs.ecs.components import Counters, Player, Score, tag
from popecs.ecs.system import System
from popecs.ecs.world import World
from popecs.events import emit
from popecs.physics.targets import TARGET_COLUMN, TARGET_COLUMN_SPEC

Puck = tag("Puck")
Robot = tag("Robot")
Striker = tag("Striker")
Goal = tag("Goal")

RULES_SCHEMA = {
    "win_score": Field("int", 7, low=1, high=1000, doc="goals that win the game"),
    "end_wall_x": Field("positive", 12.0, doc="the end walls' inner faces are at x = -end_wall_x and +end_wall_x "
                                                "(the centre line is x = 0)"),
    "goal_half_width": Field("positive", 2.0, doc="each goal mouth is |y| < goal_half_width in its end wall"),
    "corner_radius": Field("nonneg", 1.5, doc="the table's corners are rounded to this radius (0: square)"),
    "wall_bounciness": Field("unit", 0.9, doc="restitution of the end walls"),
    "faceoff_x": Field("nonneg", 5.0, doc="after a goal the puck waits at rest this far into the conceding half"),
    "goal_scorers": Field("any", {"goal_left": "robot", "goal_right": "striker"},
                          doc="goal prefab = the prefab that scores by putting the puck in it (the goal's target)"),
    "game_over_message": Field("str", "", doc="the HUD line at game over (empty: who won, and press Enter)"),
}

#: how far (world units) behind the puck a striker lines up before it drives through it
LINE_UP = 0.6
#: the robot shoots at this share of the goal's half-width off its centre (the autopilot: autopilot.SHOT, in units)
ROBOT_SHOT = 0.7
#: where a defending striker waits: this far out from its own end wall, and this share of the puck's y
DEFEND_X, DEFEND_Y_SHARE, DEFEND_Y_MAX = 2.5, 0.5, 2.0


def _rows(world: World, kind: type) -> np.ndarray:
    rows: np.ndarray = np.asarray(world.rows_with(kind), dtype=np.intp)
    return np.sort(rows)


def half_bounds(side: np.ndarray, radius: np.ndarray, end_wall_x: float) -> tuple[np.ndarray, np.ndarray]:
    """Per striker, the lowest and highest x its centre may have: its whole disc on its half of the table.

    ``side`` is -1 for the left half (the player's), +1 for the right (the robot's).
    """
    lo = np.where(side < 0, -end_wall_x + radius, radius)
    hi = np.where(side < 0, -radius, end_wall_x - radius)
    return lo, hi


def clamp_to_halves(world: World, end_wall_x: float) -> None:
    """Keep every striker on its own half, all at once: clip x, and stop the x motion that pushed it out."""
    rows = _rows(world, Striker)
    if not len(rows):
        return
    cols = world.columns
    side = np.where(world.has(Player, cols.entity[rows]), -1.0, 1.0)
    lo, hi = half_bounds(side, cols.radius[rows], end_wall_x)
    x = cols.pos[rows, 0]
    vx = cols.vel[rows, 0]
    below, above = x < lo, x > hi
    cols.pos[rows, 0] = np.clip(x, lo, hi)
    cols.vel[rows, 0] = np.where((below & (vx < 0)) | (above & (vx > 0)), 0.0, vx)


class HalfClampSystem(System):
    """Neither striker crosses the centre line (nor enters a goal pocket): :func:`clamp_to_halves` each step."""

    def __init__(self, world: World, end_wall_x: float, priority: int, name: str) -> None:
        self.name = name
        super().__init__(world)
        self.end_wall_x = end_wall_x
        self.priority = priority

    def process(self, dt: float) -> None:
        clamp_to_halves(self.world, self.end_wall_x)


def round_corners(pos: np.ndarray, vel: np.ndarray, radius: np.ndarray, bounciness: np.ndarray,
                  end_wall_x: float, half_height: float, corner_radius: float) -> tuple[np.ndarray, np.ndarray]:
    """The table's four corners rounded: pucks past a corner's arc go back onto it, bouncing off it.

    Returns the new ``(pos, vel)`` of the ``(n, 2)`` pucks. A corner's arc has
    radius ``corner_radius`` inside the corner of the end wall (x = +-end_wall_x)
    and the side wall (y = +-half_height); the puck's centre keeps
    ``corner_radius - radius`` from the arc's centre. Square corners would
    trap a puck where no (bigger) striker can get behind it.
    """
    pos, vel = pos.copy(), vel.copy()
    cx = np.sign(pos[:, 0]) * (end_wall_x - corner_radius)
    cy = np.sign(pos[:, 1]) * (half_height - corner_radius)
    in_corner = (np.abs(pos[:, 0]) > np.abs(cx)) & (np.abs(pos[:, 1]) > np.abs(cy)) & (np.abs(pos[:, 0]) < end_wall_x)
    dx, dy = pos[:, 0] - cx, pos[:, 1] - cy
    dist = np.hypot(dx, dy)
    room = corner_radius - radius
    out = in_corner & (dist > room)
    if not out.any():
        return pos, vel
    nx, ny = dx[out] / dist[out], dy[out] / dist[out]         # outward normal of the arc
    pos[out, 0], pos[out, 1] = cx[out] + nx * room[out], cy[out] + ny * room[out]
    vn = vel[out, 0] * nx + vel[out, 1] * ny
    push = np.where(vn > 0, (1.0 + bounciness[out]) * vn, 0.0)  # moving out: reflect, less the bounce's loss
    vel[out, 0] -= push * nx
    vel[out, 1] -= push * ny
    return pos, vel


class CornerSystem(System):
    """After the motion: the pucks bounce off the table's rounded corners (:func:`round_corners`)."""

    priority = priorities.INTEGRATE - 6

    def __init__(self, world: World, end_wall_x: float, corner_radius: float) -> None:
        super().__init__(world)
        self.end_wall_x, self.corner_radius = end_wall_x, corner_radius

    def process(self, dt: float) -> None:
        world = self.world
        rows = _rows(world, Puck)
        if not len(rows) or self.corner_radius <= 0:
            return
        cols = world.columns
        pos, vel = round_corners(cols.pos[rows], cols.vel[rows], cols.radius[rows], cols.bounciness[rows],
                                 self.end_wall_x, float(world.border.ymax), self.corner_radius)
        cols.pos[rows], cols.vel[rows] = pos, vel


def aim_points(striker: np.ndarray, side: np.ndarray, puck: np.ndarray, striker_radius: np.ndarray,
               puck_radius: float, end_wall_x: float, goal_y: np.ndarray | None = None,
               half_height: float = np.inf) -> np.ndarray:
    """Where each striker should go now, ``(n, 2)``, for strikers at ``striker`` on halves ``side`` (-1, +1).

    With the puck on its half: from behind the puck (its own goal's side of
    it) it drives through the puck toward the point ``goal_y`` (default 0)
    across the other goal's mouth; in front of it, it
    goes round the puck to a point ``LINE_UP`` behind it (sideways first, so
    it does not knock the puck into its own goal). With the puck on the
    other half it waits in front of its own goal, following the puck's y.
    """
    n = len(striker)
    out = np.empty((n, 2))
    own_goal = np.stack([side * end_wall_x, np.zeros(n)], axis=1)
    other_goal = -own_goal
    if goal_y is not None:
        other_goal[:, 1] = goal_y
    edge = half_height - striker_radius
    to_goal = other_goal - puck                       # from the puck toward the goal to shoot at
    u = to_goal / np.maximum(np.hypot(to_goal[:, 0], to_goal[:, 1]), 1e-9)[:, None]
    reach = striker_radius + puck_radius
    behind_point = puck - u * (reach + LINE_UP)[:, None]      # lined up behind the puck
    lo, hi = half_bounds(side, striker_radius, end_wall_x)
    reachable = ((behind_point[:, 0] >= lo) & (behind_point[:, 0] <= hi) & (np.abs(behind_point[:, 1]) <= edge))
    rel = striker - puck
    along = rel[:, 0] * u[:, 0] + rel[:, 1] * u[:, 1]  # < 0: behind the puck (on its own goal's side)
    lined_up = along < -0.25 * reach
    to_puck = -rel / np.maximum(np.hypot(rel[:, 0], rel[:, 1]), 1e-9)[:, None]
    # through the puck toward the goal; where no striker can line up (a corner, a rail), straight through it
    strike = np.where(reachable[:, None], puck + u * 0.8, puck + to_puck * 0.8)
    perp = np.stack([-u[:, 1], u[:, 0]], axis=1)
    across = rel[:, 0] * perp[:, 0] + rel[:, 1] * perp[:, 1]
    go_side = np.where(across >= 0, 1.0, -1.0)
    around = puck + perp * (go_side * (reach + LINE_UP))[:, None] - u * (0.5 * reach)[:, None]
    off_table = np.abs(around[:, 1]) > edge           # no room on that side: go round the other way
    around = np.where(off_table[:, None],
                      puck - perp * (go_side * (reach + LINE_UP))[:, None] - u * (0.5 * reach)[:, None], around)
    close_side = np.abs(across) > 0.9 * reach        # already clear to one side: now line up behind
    attack = np.where((lined_up | ~reachable)[:, None], strike,
                      np.where(close_side[:, None], behind_point, around))
    defend = np.stack([side * (end_wall_x - DEFEND_X),
                       np.clip(puck[:, 1] * DEFEND_Y_SHARE, -DEFEND_Y_MAX, DEFEND_Y_MAX)], axis=1)
    on_my_half = puck[:, 0] * side >= 0   # a puck on the line is fair game for both
    out[:] = np.where(on_my_half[:, None], attack, defend)
    out[:, 1] = np.clip(out[:, 1], -edge, edge)      # an aim beyond a side wall: the nearest reachable point
    return out


def robot_shot(puck_y: np.ndarray, goal_half_width: float) -> np.ndarray:
    """Where across your goal mouth the robot shoots: across the table, to the side away from the puck."""
    shot: np.ndarray = np.where(puck_y >= 0, -ROBOT_SHOT, ROBOT_SHOT) * goal_half_width
    return shot


class RobotAimSystem(System):
    """Before the forces: put the ``robot_aim`` marker where the robot should go (:func:`aim_points`)."""

    priority = priorities.FORCES + 10

    def __init__(self, world: World, game: Any) -> None:
        super().__init__(world)
        self.game = game

    def process(self, dt: float) -> None:
        game, world = self.game, self.world
        robots, pucks = _rows(world, Robot), _rows(world, Puck)
        aims = game.prefab_rows("robot_aim")
        if not (len(robots) and len(pucks) and len(aims)):
            return
        cols = world.columns
        robot = robots[:1]  # the marker is one entity: the first robot's (Pop's game has one)
        puck = cols.pos[pucks[:1]]
        aim = aim_points(cols.pos[robot], np.ones(1), puck, cols.radius[robot], float(cols.radius[pucks[0]]),
                         game.config.rules["end_wall_x"], robot_shot(puck[:, 1], game.config.rules["goal_half_width"]),
                         float(world.border.ymax))
        cols.pos[aims[0]] = aim[0]


def goals_scored(puck: np.ndarray, goal: np.ndarray, end_wall_x: float, half_width: float) -> np.ndarray:
    """For each puck, the index of the goal it is in (-1: none): centre past that end wall's face, in the mouth.

    A goal is on the end of the table its x lies on; ``goal`` is ``(m, 2)``.
    """
    if not len(goal) or not len(puck):
        return np.full(len(puck), -1, np.intp)
    goal_side = np.sign(goal[:, 0])                                  # (m,)
    past = puck[:, None, 0] * goal_side[None, :] > end_wall_x        # (n, m)
    mouth = np.abs(puck[:, None, 1] - goal[None, :, 1]) < half_width
    inside = past & mouth
    found: np.ndarray = np.where(inside.any(axis=1), np.argmax(inside, axis=1), -1)
    return found


class GoalSystem(System):
    """After the collisions: goals score for their targets, the puck faces off again, and first to the win ends it."""

    priority = priorities.RULES

    def __init__(self, world: World, game: Any) -> None:
        super().__init__(world)
        self.game = game

    def process(self, dt: float) -> None:
        game, world = self.game, self.world
        if game.game_over:
            return
        rules = game.config.rules
        cols = world.columns
        pucks, goals = _rows(world, Puck), _rows(world, Goal)
        if not len(pucks):
            return
        _bumps(world, pucks, rules["end_wall_x"])
        which = goals_scored(cols.pos[pucks], cols.pos[goals], rules["end_wall_x"], rules["goal_half_width"])
        scored = np.flatnonzero(which >= 0)
        # one entry per puck in a goal this step (Pop's game has one puck): bounded by the pucks
        for k in scored.tolist():
            goal_row = goals[which[k]]
            scorer = int(cols.column(TARGET_COLUMN)[goal_row])
            if scorer < 0 or not world.exists(scorer):
                continue
            world.component(scorer, Score).add(1)
            world.component(scorer, Counters).bump("goals")
            if world.has(Robot, [scorer])[0]:
                emit(world, "concede")
            row = pucks[k]
            conceding_side = float(np.sign(cols.pos[goal_row, 0]))
            cols.pos[row] = (conceding_side * rules["faceoff_x"], 0.0)
            cols.prev_pos[row] = cols.pos[row]  # a teleport, not a motion
            cols.vel[row] = 0.0
            if world.component(scorer, Score).value >= rules["win_score"]:
                game.game_over = True
                won = bool(world.has(Player, [scorer])[0])
                game.message = rules["game_over_message"] or (
                    ("You win" if won else "The robot wins") + " - press Enter to play again")


def _bumps(world: World, pucks: np.ndarray, end_wall_x: float) -> None:
    """Raise ``bump`` for pucks that just came off a side wall or the back of a pocket (the border's edges)."""
    cols, b = world.columns, world.border
    pos, vel, r = cols.pos[pucks], cols.vel[pucks], cols.radius[pucks] + 0.02
    off = (((pos[:, 1] <= b.ymin + r) & (vel[:, 1] > 0)) | ((pos[:, 1] >= b.ymax - r) & (vel[:, 1] < 0))
           | ((pos[:, 0] <= b.xmin + r) & (vel[:, 0] > 0)) | ((pos[:, 0] >= b.xmax - r) & (vel[:, 0] < 0)))
    count = int(off.sum())
    if count:
        emit(world, "bump", count)


def end_walls(end_wall_x: float, half_width: float, border: Any) -> list[tuple[float, float, float, float]]:
    """The four end-wall boxes (xmin, ymin, xmax, ymax): each end from the wall's face to the border, less the mouth."""
    boxes = []
    for sign in (-1.0, 1.0):
        x0, x1 = sorted((sign * end_wall_x, border.xmax if sign > 0 else border.xmin))
        boxes.append((x0, border.ymin, x1, -half_width))
        boxes.append((x0, half_width, x1, border.ymax))
    return boxes


def _check(game: Any) -> None:
    """Refuse a table whose walls, goals or scorers do not fit together (ConfigError naming the key)."""
    cfg, rules, b = game.config, game.config.rules, game.world.border
    if not (0 < rules["end_wall_x"] < min(-b.xmin, b.xmax)):
        raise ConfigError(cfg.file, "rules.end_wall_x",
                          f"must be inside the world's x range ({b.xmin:g}, {b.xmax:g}) on both sides of 0, "
                          f"got {rules['end_wall_x']:g}")
    if not rules["goal_half_width"] < min(-b.ymin, b.ymax):
        raise ConfigError(cfg.file, "rules.goal_half_width",
                          f"must be less than the table's half-height, got {rules['goal_half_width']:g}")
    scorers = rules["goal_scorers"]
    if not isinstance(scorers, dict) or not scorers:
        raise ConfigError(cfg.file, "rules.goal_scorers",
                          f"must be a table of goal prefab = scoring prefab, got {scorers!r}")
    for goal, scorer in scorers.items():
        for key, name in ((goal, goal), (goal, scorer)):
            if not isinstance(name, str) or name not in cfg.prefabs:
                raise ConfigError(cfg.file, f"rules.goal_scorers.{key}",
                                  f"names {name!r}, which is not a prefab; expected one of {', '.join(cfg.prefabs)}")
        if "Goal" not in cfg.prefabs[goal]["tags"]:
            raise ConfigError(cfg.file, f"rules.goal_scorers.{goal}", f"prefab {goal!r} must have the tag \"Goal\"")
        if not cfg.prefabs[scorer]["score"]:
            raise ConfigError(cfg.file, f"rules.goal_scorers.{goal}",
                              f"prefab {scorer!r} scores but has no score: give it score = true")
    if "robot_aim" not in cfg.prefabs:
        raise ConfigError(cfg.file, "prefabs.robot_aim", "is required: the robot's seek force aims at it")


def setup(game: Any) -> None:
    """Check the table, add its end walls, and the systems: halves, robot aim, goals; count the strikes."""
    _check(game)
    rules = game.config.rules
    game.world.add_column(TARGET_COLUMN, TARGET_COLUMN_SPEC)  # the goals' target field
    for box in end_walls(rules["end_wall_x"], rules["goal_half_width"], game.world.border):
        game.collisions.add_wall(*box, bounciness=rules["wall_bounciness"])
    game.add_system(HalfClampSystem(game.world, rules["end_wall_x"], priorities.INTEGRATE - 5, "HalvesAfterMotion"))
    game.add_system(HalfClampSystem(game.world, rules["end_wall_x"], priorities.RULES + 5, "HalvesAfterCollisions"))
    game.add_system(CornerSystem(game.world, rules["end_wall_x"], rules["corner_radius"]))
    game.add_system(RobotAimSystem(game.world, game))
    game.add_system(GoalSystem(game.world, game))

    def strikes(world: World, events: ContactEvents) -> None:
        """Count each striker's hits of the puck (one per striker and step: bounded by the strikers)."""
        for striker in np.unique(events.entity_a).tolist():
            world.component(striker, Counters).bump("hits")

    def wall_bumps(world: World, events: ContactEvents) -> None:
        """The puck came off an end wall."""
        emit(world, "bump", len(events))

    game.collisions.on(Striker, Puck, strikes, bulk=True)
    game.collisions.on(Puck, Wall, wall_bumps, bulk=True)


def populate(game: Any) -> None:
    """After (re)start: each goal's target field names the entity that scores in it."""
    world = game.world
    cols = world.columns
    for goal, scorer in game.config.rules["goal_scorers"].items():  # bounded by the goals (two)
        goal_rows, scorer_rows = game.prefab_rows(goal), game.prefab_rows(scorer)
        if len(scorer_rows):
            cols.column(TARGET_COLUMN)[goal_rows] = cols.entity[scorer_rows[0]]


def robot(game: Any) -> int | None:
    """The robot entity, or None."""
    found: int | None = game.world.first(Robot)
    return found


def summary(game: Any) -> dict[str, Any]:
    """Airhockey's report fields: the robot's score and both sides' hits."""
    world = game.world
    bot = robot(game)
    score = world.try_component(bot, Score) if bot is not None else None
    counters = world.try_component(bot, Counters) if bot is not None else None
    return {"robot_score": score.value if score else 0,
            "robot_hits": counters["hits"] if counters else 0}
