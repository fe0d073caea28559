"""Arena's rules: a gem touched scores and reappears elsewhere; a rock that hits the ship hurts it.

Everything else (wrapping edges, drag, scooter controls, rocks bouncing off
each other and off the ship) is the world configuration.
"""
from __future__ import annotations

from typing import Any

from popecs.collisions.handlers import Contact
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

    def take_gem(world: World, contact: Contact) -> None:
        ship, gem = contact.entity_a, contact.entity_b
        world.component(ship, Score).add(rules["gem_score"])
        world.component(ship, Counters).bump("gems")
        world.delete_later(gem)
        game.spawners.spawn_one(game.config.spawners["gems"])

    def rock_hits_ship(world: World, contact: Contact) -> None:
        world.component(contact.entity_a, Health).damage(rules["rock_damage"], world.time)

    game.collisions.on(Player, Gem, take_gem)
    game.collisions.on(Player, Rock, rock_hits_ship)


def summary(game: Any) -> dict[str, Any]:
    """Arena's report fields."""
    player = game.player
    counters = game.world.try_component(player, Counters) if player is not None else None
    return {"gems": counters["gems"] if counters else 0}
