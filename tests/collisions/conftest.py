"""Shared helpers: a real World with the physics systems and the collision system, stepped in priority order."""
from __future__ import annotations

import pytest

from popecs.collisions import CollisionSystem, collision_plugin
from popecs.ecs import World
from popecs.physics import Border, physics_systems


class Sim:
    """A World plus its systems, stepped the way the game loop does (higher priority first)."""

    def __init__(self, world: World, collisions: CollisionSystem) -> None:
        self.world = world
        self.collisions = collisions
        self.systems = sorted([*physics_systems(world), collisions], key=lambda s: -s.priority)

    def step(self, n: int = 1, dt: float = 1 / 120) -> None:
        for _ in range(n):
            for system in self.systems:
                system.process(dt)
            self.world.time += dt
            self.world.step_count += 1


@pytest.fixture
def make_sim():
    worlds: list[World] = []

    def make(border: Border | None = None, **options) -> Sim:
        world = World(border=border or Border.sized(40, 12, (-20, -6)), seed=1)
        worlds.append(world)
        return Sim(world, collision_plugin(world, **options))

    yield make
    for w in worlds:
        w.close()
