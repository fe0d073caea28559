"""Shared fixtures for the input tests: a small Pop world with gravity 25, a floor, and a hopper player."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import pytest

from popecs.ecs import Player, World
from popecs.input import Hopper, input_plugin
from popecs.loop.game import Game
from popecs.physics import Border, Gravity

GROUND = 0.0
RADIUS = 0.5
DT = 1.0 / 120.0


@dataclass
class HopperRig:
    """A game, its player entity and the input system driving it."""

    game: Game
    player: int
    input: Any

    @property
    def world(self) -> World:
        return self.game.world

    @property
    def body(self):
        return self.world.body(self.player)

    @property
    def height(self) -> float:
        """Height of the player's lowest point above the floor."""
        return self.body.bottom - GROUND

    def run(self, steps: int) -> list[float]:
        """Step ``steps`` times; the player's heights after each step."""
        heights = []
        for _ in range(steps):
            self.game.step()
            heights.append(self.height)
        return heights


def make_rig(source: Any = None, *, seed: int = 0, edge: Any = "clamp", hopper: Hopper | None = None,
             x: float = 5.0, record: str | None = None) -> HopperRig:
    """A 40 x 12 world (floor at y = 0), gravity 25 down, a hopper player standing on the floor."""
    world = World(seed=seed, border=Border(0.0, GROUND, 40.0, 12.0))
    world.add_force("gravity", Gravity(25.0))
    player = world.spawn(Player(), hopper or Hopper(),
                         body=dict(position=(x, GROUND + RADIUS), radius=RADIUS, max_speed=100.0,
                                   edge=edge, bounciness=0.0, forces=("gravity",)))
    game = Game(world, step=DT)
    system = input_plugin(game, source, record=record)
    return HopperRig(game, player, system)


@pytest.fixture
def rig_factory():
    """make_rig, closing every world it made at the end of the test."""
    made: list[HopperRig] = []

    def factory(*args, **kwargs) -> HopperRig:
        rig = make_rig(*args, **kwargs)
        made.append(rig)
        return rig

    yield factory
    for rig in made:
        rig.world.close()
