"""Ballworld's rules: what the world configuration can't say.

- Player meets ball: if the player's lowest point is above the ball's
  centre, the player jumped it (+1 score); otherwise it bumped the player
  (-1 health, with Pop's 0.3 s safe-wait). Either way the ball goes and a
  new one comes in to the right of the player.
- Player reaches the hoop: hoop score, and back to the left end.
- A grace period: for ``grace`` s after each (re)start no new balls come,
  and the ``first_balls`` start ``first_balls_x`` to the right of the
  player, too far for any ball to reach a player standing at the start
  before the grace period ends (checked at start-up).
- Difficulty rises with the score: the ball spawner's rate, max_alive and
  ball speed are scaled by ``1 + k * score`` (``k``: ``rate_per_point``,
  ``alive_per_point``, ``speed_per_point``) up to the score
  ``difficulty_cap``; see :func:`difficulty`.
- ``extra_balls``: stress balls spread over the world (``--balls N``).
"""
from __future__ import annotations

from typing import Any

import numpy as np

from popecs.collisions.handlers import ContactEvents
from popecs.config.errors import ConfigError
from popecs.config.schema import Field
from popecs.ecs import priorities
from popecs.ecs.components import Counters, Health, Player, Score, tag
from popecs.ecs.system import System
from popecs.ecs.world import World
from popecs.ecs.worlds import worlds_of

Ball = tag("Ball")
Hoop = tag("Hoop")

RULES_SCHEMA = {
    "jump_score": Field("int", 1, doc="points for clearing a ball (your lowest point above its centre when you meet)"),
    "hoop_score": Field("int", 10, doc="points for hopping into the hoop"),
    "bump_damage": Field("nonneg", 1.0, doc="health lost when a ball bumps the player"),
    "replacement_offset": Field("vec2", [10.0, 20.0],
                                 doc="a consumed ball comes back this far (min, max) to the right of the player"),
    "start": Field("vec2", [2.0, 0.4], doc="where the hoop and a restart put the player back"),
    "extra_balls": Field("int", 0, doc="extra stress balls spread over the whole world (--balls N)"),
    "game_over_message": Field("str", "Game over - press Enter to play again", doc="the HUD line at game over"),
    "grace": Field("nonneg", 4.0, doc="seconds after each (re)start before new balls come in"),
    "first_balls": Field("int", 3, low=0, high=1000, doc="balls placed at each (re)start"),
    "first_balls_x": Field("vec2", [32.0, 44.0], low=0.0,
                           doc="how far right of the player the first balls start (must outrun the grace period)"),
    "rate_per_point": Field("nonneg", 0.03, doc="ball rate x (1 + this * score)"),
    "alive_per_point": Field("nonneg", 0.03, doc="most balls alive x (1 + this * score)"),
    "speed_per_point": Field("nonneg", 0.01, doc="ball speed x (1 + this * score)"),
    "difficulty_cap": Field("nonneg", 40.0, doc="the score beyond which difficulty rises no more"),
}

#: the rules keep every number per world and spawn per world: a batch of worlds can run them (popecs.config.batch)
BATCH_READY = True
#: where the game time of the latest (re)start is kept in world.resources
ROUND_START = "round_start"
#: how many stress balls populate() spawns per bulk call (the progress bar moves once per chunk)
POPULATE_CHUNK = 20_000


def difficulty(rules: dict[str, Any], score: float) -> dict[str, float]:
    """The ball spawner's factors at ``score``: rate, max_alive and speed, each ``1 + k * min(score, cap)``."""
    level = min(max(float(score), 0.0), rules["difficulty_cap"])
    return {"rate": 1.0 + rules["rate_per_point"] * level,
            "max_alive": 1.0 + rules["alive_per_point"] * level,
            "speed": 1.0 + rules["speed_per_point"] * level}


class BallworldPaceSystem(System):
    """Each step, before the spawner: no new balls during the grace period, then balls as hard as the score says."""

    priority = priorities.RULES - 5  # after the collision rules have scored, before the SpawnerSystem (RULES - 10)

    def __init__(self, world: Any, game: Any) -> None:
        super().__init__(world)
        self.game = game

    def process(self, dt: float) -> None:
        game, world = self.game, self.world
        rules = game.config.rules
        axis = worlds_of(world)
        factors = difficulty_many(rules, player_scores(game))
        grace = axis.time - axis.get((ROUND_START,), 0.0) < rules["grace"] - 1e-9
        factors["rate"] = np.where(grace, 0.0, factors["rate"])
        game.spawners.tune("balls", **factors)


def player_scores(game: Any) -> np.ndarray:
    """Each world's player's score (0 where a world has no player), one element per world."""
    return worlds_of(game.world).player_values(Score, "value")


def difficulty_many(rules: dict[str, Any], scores: np.ndarray) -> dict[str, np.ndarray]:
    """:func:`difficulty` for one score per world, as arrays (the same numbers, element by element)."""
    level = np.minimum(np.maximum(np.asarray(scores, dtype=np.float64), 0.0), rules["difficulty_cap"])
    return {"rate": 1.0 + rules["rate_per_point"] * level,
            "max_alive": 1.0 + rules["alive_per_point"] * level,
            "speed": 1.0 + rules["speed_per_point"] * level}


def is_jump(player_bottom: float, ball_center_y: float) -> bool:
    """Pop's test: the player jumped the ball when its lowest point is above the ball's centre."""
    return player_bottom > ball_center_y


def setup(game: Any) -> None:
    """Register the collision rules (called once when the game is built)."""
    rules = game.config.rules
    if rules["extra_balls"] < 0:
        raise ConfigError(game.config.file, "rules.extra_balls", f"must be >= 0, got {rules['extra_balls']}")
    if "balls" not in game.config.spawners:
        raise ConfigError(game.config.file, "spawners.balls",
                          "is required: Ballworld's rules send in the balls from it")
    _check_grace(game)
    game.add_system(BallworldPaceSystem(game.world, game))

    def player_meets_balls(world: World, events: ContactEvents) -> None:
        """Every ball the player met this step: jumped (score) or bumped (damage); each goes and is replaced."""
        cols = world.columns
        bottom = cols.pos[events.row_a, 1] - cols.radius[events.row_a]
        jumped = np.asarray(bottom > cols.pos[events.row_b, 1])  # is_jump, for all the balls at once
        # one event per ball touching a player this step (bounded by the balls around the players' bodies):
        # score and damage in event order, as Pop's safe-wait and health-for-points depend on it; the tests,
        # the deletes and the replacements are in bulk
        now = np.broadcast_to(worlds_of(world).time_of_rows(events.row_a), (len(events),)).tolist()
        for player, was_jump, at in zip(events.entity_a.tolist(), jumped.tolist(), now, strict=True):
            counters = world.component(player, Counters)
            if was_jump:
                world.component(player, Score).add(rules["jump_score"], world.component(player, Health))
                counters.bump("jumps")
            else:
                world.component(player, Health).damage(rules["bump_damage"], at)
                counters.bump("bumps")
        world.delete_rows_later(events.row_b)
        axis = worlds_of(world)
        axis.players_changed(axis.of_rows(events.row_a))  # their score and health changed
        per_world = np.bincount(axis.of_rows(events.row_b), minlength=axis.count)
        for k in np.flatnonzero(per_world).tolist():  # bounded by the worlds where a ball met the player
            replace_balls(game, int(per_world[k]), world=k)

    def player_reaches_hoop(world: World, events: ContactEvents) -> None:
        """Hoop score, and back to the start (one event per player in a hoop: bounded by the players)."""
        for player in events.entity_a.tolist():  # bounded by the players
            if world.pending_delete(player):
                continue
            world.component(player, Score).add(rules["hoop_score"], world.component(player, Health))
            world.component(player, Counters).bump("hoops")
            body = world.body(player)
            body.position = tuple(rules["start"])
            body.velocity = (0.0, 0.0)
            world.columns.prev_pos[body.row] = body.position  # a teleport, not a motion: no smearing when drawn
        axis = worlds_of(world)
        axis.players_changed(axis.of_rows(events.row_a))  # their score changed

    game.collisions.on(Player, Ball, player_meets_balls, bulk=True)
    game.collisions.on(Player, Hoop, player_reaches_hoop, bulk=True)


def replace_balls(game: Any, count: int, world: int = 0) -> None:
    """``count`` new balls to the right of the player (at the next flush), in one bulk spawn.

    The same balls as ``count`` calls of :func:`replace_ball` (the spawner
    draws each ball's numbers from one row of the world's RNG).
    """
    if count > 0:
        spec = game.config.spawners["balls"]
        game.spawners.spawn_many(spec, count, x_range=tuple(game.config.rules["replacement_offset"]), world=world)


def replace_ball(game: Any) -> None:
    """A new ball to the right of the player (at the next flush): :func:`replace_balls` of one."""
    replace_balls(game, 1)


def _check_grace(game: Any) -> None:
    """Refuse first balls that could reach a player standing at the start before the grace period ends."""
    cfg, rules = game.config, game.config.rules
    lo, hi = rules["first_balls_x"]
    if lo > hi:
        raise ConfigError(cfg.file, "rules.first_balls_x", f"must be [min, max] with min <= max, got {[lo, hi]!r}")
    spec = cfg.spawners["balls"]
    ball = cfg.prefabs[spec["prefab"]]
    player_radius = max((p["radius"] for p in cfg.prefabs.values() if "Player" in p["tags"]), default=0.0)
    radius = max(spec["radius"][1], ball["radius"]) + player_radius
    reach = ball["max_speed"] * rules["grace"] + radius
    if rules["first_balls"] and lo < reach:
        raise ConfigError(cfg.file, "rules.first_balls_x",
                          f"starts at {lo:g}, but a ball at {ball['max_speed']:g}/s covers {reach:g} "
                          f"(touching included) in the {rules['grace']:g} s grace period: start at {reach:g} or more")


def populate(game: Any, worlds: Any = (0,)) -> None:
    """After (re)start of each of ``worlds``: the grace period's clock, the first balls far right, the stress balls."""
    rules = game.config.rules
    axis = worlds_of(game.world)
    for k in worlds:  # bounded by the worlds (re)starting
        axis.put_one((ROUND_START,), int(k), float(axis.time[int(k)]))
        if rules["first_balls"]:
            game.spawners.spawn_many(game.config.spawners["balls"], rules["first_balls"], later=False,
                                     x_range=tuple(rules["first_balls_x"]), world=int(k))
    n = rules["extra_balls"]
    if n <= 0:
        return
    if game.world.batch is not None:
        raise ConfigError(game.config.file, "rules.extra_balls", "stress balls are for one world, not a batch")
    spec = dict(game.config.spawners["balls"], relative_to="")
    b = game.world.border
    spec["x"] = [b.xmin + 1.0, b.xmax - 1.0]
    spec["y"] = [b.ymin + 1.0, b.ymax - 1.0]
    from popecs.loop.progress import progress

    # in bulk, a chunk at a time (the same balls as one call), with a bar when it takes over ~2 s
    with progress(total=n, desc="spawning balls", unit="ball") as bar:
        for start in range(0, n, POPULATE_CHUNK):
            count = min(POPULATE_CHUNK, n - start)
            game.spawners.spawn_many(spec, count, later=False)
            bar.update(count)


def summary(game: Any) -> dict[str, Any]:
    """Ballworld's extra report fields."""
    player = game.player
    counters = game.world.try_component(player, Counters) if player is not None else None
    return {
        "jumps": counters["jumps"] if counters else 0,
        "bumps": counters["bumps"] if counters else 0,
        "hoops": counters["hoops"] if counters else 0,
        "balls_spawned": int(game.world.resources.get("spawned", {}).get("ball", 0)),
    }
