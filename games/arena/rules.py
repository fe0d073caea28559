"""Arena's rules: a gem touched scores and reappears elsewhere; a rock that hits the ship hurts it.

Everything else (wrapping edges, drag, scooter controls, rocks bouncing off
each other and off the ship) is the world configuration.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from popecs.collisions.handlers import ContactEvents
from popecs.config.schema import Field
from popecs.ecs.components import Counters, Health, Player, Score, tag
from popecs.ecs.world import World

Gem = tag("Gem")
Rock = tag("Rock")

RULES_SCHEMA = {
    "gem_score": Field("int", 1, doc="points for picking up a gem"),
    "rock_damage": Field("nonneg", 1.0, doc="health a rock takes from the player when they meet"),
}


def setup(game: Any) -> None:
    """Register the two collision rules."""
    rules = game.config.rules

    def take_gems(world: World, events: ContactEvents) -> None:
        """Every gem a ship touched this step scores, goes, and comes back elsewhere."""
        ships, gems = np.unique(events.entity_a, return_counts=True)
        for ship, count in zip(ships.tolist(), gems.tolist(), strict=True):  # bounded by the ships (players)
            world.component(ship, Score).add(rules["gem_score"] * count)
            world.component(ship, Counters).bump("gems", count)
        world.delete_rows_later(events.row_b)
        if len(events):
            game.spawners.spawn_many(game.config.spawners["gems"], len(events))  # as len(events) spawn_one calls

    def rocks_hit_ship(world: World, events: ContactEvents) -> None:
        """Each rock that hit a ship this step hurts it (Pop's safe-wait keeps one hit in 0.3 s)."""
        # one event per rock on a ship this step (bounded by the rocks around the ships' bodies), in order:
        # Pop's safe-wait keeps only the first hit of a step
        for ship in events.entity_a.tolist():
            world.component(ship, Health).damage(rules["rock_damage"], world.time)

    game.collisions.on(Player, Gem, take_gems, bulk=True)
    game.collisions.on(Player, Rock, rocks_hit_ship, bulk=True)


def summary(game: Any) -> dict[str, Any]:
    """Arena's report fields."""
    player = game.player
    counters = game.world.try_component(player, Counters) if player is not None else None
    return {"gems": counters["gems"] if counters else 0}
