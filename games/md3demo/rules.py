"""md3demo's rules: a target shot to zero health leaves a corpse that plays the MD3 death animation.

The armed system (popecs.combat) fires the player's gun, deals the damage, deletes a killed target
and scores the kill; this module's one system, running after it in the same step, puts a ``corpse``
(health 0: the MD3 animation system plays BOTH_DEATH1 and holds it) where each killed target stood,
facing the same way, in the same tint. The spawner brings new targets.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from popecs.ecs import priorities
from popecs.ecs.components import Counters, Health, Player, tag
from popecs.ecs.system import System
from popecs.ecs.world import World

Target = tag("Target")


class CorpseSystem(System):
    """Each step: every target whose health reached zero goes, and a corpse takes its place (bounded by the targets)."""

    priority = priorities.RULES - 5  # after the armed system (RULES + 10), before the step's deletes

    def __init__(self, world: World, game: Any) -> None:
        super().__init__(world)
        self.game = game

    def process(self, dt: float) -> None:
        world = self.world
        dead = [e for e, (h, _) in world.query(Health, Target) if h.dead]  # bounded by the live targets
        if not dead:
            return
        world.delete_many_later(dead)  # the armed system deletes its kills too: the queue keeps each once
        rows = np.array([world.row_of(e) for e in dead], dtype=np.intp)
        cols = world.columns
        self.game.prefabs.spawn_many("corpse", cols.pos[rows], np.zeros((len(rows), 2)), later=True,
                                     columns={"heading": cols.heading[rows], "color": cols.color[rows]})
        player = self.game.player
        counters = world.try_component(player, Counters) if player is not None else None
        if counters is not None:
            counters.bump("targets", len(dead))


def setup(game: Any) -> None:
    """Add the corpse system."""
    game.add_system(CorpseSystem(game.world, game))


def summary(game: Any) -> dict[str, Any]:
    """md3demo's report: targets downed."""
    player = game.player
    counters = game.world.try_component(player, Counters) if player is not None else None
    return {"targets": counters["targets"] if counters else 0}


__all__ = ["CorpseSystem", "Player", "Target", "setup", "summary"]
