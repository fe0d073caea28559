"""Ballworld's rules: what the world configuration can't say.

- Player meets ball: if the player's lowest point is above the ball's
  centre, the player jumped it (+1 score); otherwise it bumped the player
  (-1 health, with Pop's 0.3 s safe-wait). Either way the ball goes and a
  new one comes in to the right of the player.
- Player reaches the hoop: hoop score, and back to the left end.
- ``extra_balls``: stress balls spread over the world (``--balls N``).
"""
from __future__ import annotations

from typing import Any

from popecs.collisions.handlers import Contact
from popecs.config.schema import Field
from popecs.ecs.components import Counters, Health, Player, Score, tag

Ball = tag("Ball")
Hoop = tag("Hoop")

RULES_SCHEMA = {
    "jump_score": Field("int", 1),
    "hoop_score": Field("int", 10),
    "bump_damage": Field("nonneg", 1.0),
    "replacement_offset": Field("vec2", [10.0, 20.0]),
    "start": Field("vec2", [2.0, 0.4]),
    "extra_balls": Field("int", 0),
    "game_over_message": Field("str", "Game over - press Enter to play again"),
}


def is_jump(player_bottom: float, ball_center_y: float) -> bool:
    """Pop's test: the player jumped the ball when its lowest point is above the ball's centre."""
    return player_bottom > ball_center_y


def setup(game: Any) -> None:
    """Register the collision rules (called once when the game is built)."""
    rules = game.config.rules
    if rules["extra_balls"] < 0:
        from popecs.config.errors import ConfigError
        raise ConfigError(game.config.file, "rules.extra_balls", f"must be >= 0, got {rules['extra_balls']}")

    def player_meets_ball(world, contact: Contact) -> None:
        player, ball = contact.entity_a, contact.entity_b
        counters = world.component(player, Counters)
        if is_jump(world.body(player).bottom, world.body(ball).position.y):
            world.component(player, Score).add(rules["jump_score"], world.component(player, Health))
            counters.bump("jumps")
        else:
            world.component(player, Health).damage(rules["bump_damage"], world.time)
            counters.bump("bumps")
        world.delete_later(ball)
        replace_ball(game)

    def player_reaches_hoop(world, contact: Contact) -> None:
        player = contact.entity_a
        world.component(player, Score).add(rules["hoop_score"], world.component(player, Health))
        world.component(player, Counters).bump("hoops")
        body = world.body(player)
        body.position = tuple(rules["start"])
        body.velocity = (0.0, 0.0)
        world.columns.prev_pos[body.row] = body.position  # a teleport, not a motion: no smearing when drawn

    game.collisions.on(Player, Ball, player_meets_ball)
    game.collisions.on(Player, Hoop, player_reaches_hoop)


def replace_ball(game: Any) -> None:
    """A new ball to the right of the player (at the next flush)."""
    spec = game.config.spawners["balls"]
    game.spawners.spawn_one(spec, x_range=tuple(game.config.rules["replacement_offset"]))


def populate(game: Any) -> None:
    """After (re)start: the stress balls, spread over the whole world."""
    n = game.config.rules["extra_balls"]
    if n <= 0:
        return
    spec = dict(game.config.spawners["balls"], relative_to="")
    b = game.world.border
    spec["x"] = [b.xmin + 1.0, b.xmax - 1.0]
    spec["y"] = [b.ymin + 1.0, b.ymax - 1.0]
    from popecs.loop.progress import progress

    for _ in progress(range(n), desc="spawning balls", unit="ball"):  # a bar when it takes over ~2 s
        game.spawners.spawn_one(spec, later=False)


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
