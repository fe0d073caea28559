"""Shared helpers: a World with the physics systems, stepped in priority order, closed afterwards."""
from __future__ import annotations

import pytest

from popecs.ecs import World
from popecs.physics import Border, physics_systems


class Sim:
    """A World plus its physics systems, stepped the way the game loop does (higher priority first)."""

    def __init__(self, world: World) -> None:
        self.world = world
        self.systems = sorted(physics_systems(world), key=lambda s: -s.priority)

    def step(self, n: int = 1, dt: float = 1 / 120) -> None:
        for _ in range(n):
            for system in self.systems:
                system.process(dt)
            self.world.time += dt
            self.world.step_count += 1


@pytest.fixture
def make_sim():
    worlds: list[World] = []

    def make(size: float = 200.0, **kwargs) -> Sim:
        world = World(border=Border.sized(size, size, (-size / 2, -size / 2)), **kwargs)
        worlds.append(world)
        return Sim(world)

    yield make
    for world in worlds:
        world.close()
