"""The toolkit demo's rules: coins score and come back elsewhere; a chaser that reaches the ship hurts it.

Everything else (steering forces, guns, kills scoring, sprites, sounds) is the world configuration.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from popecs.collisions.handlers import ContactEvents
from popecs.config.schema import Field
from popecs.ecs.components import Counters, Health, Player, Score, tag
from popecs.ecs.world import World

Coin = tag("Coin")
Enemy = tag("Enemy")

RULES_SCHEMA = {
    "coin_score": Field("int", 1, doc="points for picking up a coin"),
    "touch_damage": Field("nonneg", 1.0, doc="health an enemy's touch takes from the ship"),
}


def setup(game: Any) -> None:
    """Register the two collision rules."""
    rules = game.config.rules

    def take_coins(world: World, events: ContactEvents) -> None:
        """Every coin the ship touched this step scores, goes, and comes back elsewhere."""
        ships, coins = np.unique(events.entity_a, return_counts=True)
        for ship, count in zip(ships.tolist(), coins.tolist(), strict=True):  # bounded by the players
            world.component(ship, Score).add(rules["coin_score"] * count)
            world.component(ship, Counters).bump("coins", count)
        world.delete_rows_later(events.row_b)
        if len(events):
            game.spawners.spawn_many(game.config.spawners["coins"], len(events))

    def enemies_hit_ship(world: World, events: ContactEvents) -> None:
        """Each enemy touching the ship this step hurts it (Pop's safe-wait keeps one hit in 0.3 s)."""
        for ship in events.entity_a.tolist():  # one event per enemy on a player: bounded by the enemies near it
            world.component(ship, Health).damage(rules["touch_damage"], world.time)

    game.collisions.on(Player, Coin, take_coins, bulk=True)
    game.collisions.on(Player, Enemy, enemies_hit_ship, bulk=True)


def summary(game: Any) -> dict[str, Any]:
    """The demo's report fields."""
    player = game.player
    counters = game.world.try_component(player, Counters) if player is not None else None
    return {"coins": counters["coins"] if counters else 0}
