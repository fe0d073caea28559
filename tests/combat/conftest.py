"""Worlds with armed shooters, built from Python (no configuration) for the combat tests."""
from __future__ import annotations

import math

import pytest

from popecs.collisions import collision_plugin
from popecs.combat import Armed, ArmedSystem, Weapon, body_spawner
from popecs.ecs import BodySpec, World
from popecs.input.plugin import input_plugin
from popecs.input.sources import ScriptedInput
from popecs.loop import Game
from popecs.physics import Border

DT = 1.0 / 120.0


class Range:
    """A world, its game, its collision and armed systems; ``shooter()`` / ``body()`` add bodies."""

    def __init__(self, loadouts: list[Armed], bullets: dict[str, BodySpec] | None = None, *, size: float = 200.0,
                 source: object = None) -> None:
        self.world = World(seed=3, border=Border.sized(size, size))
        self.game = Game(self.world, step=DT)
        self.collisions = self.game.add_system(collision_plugin(self.world))
        input_plugin(self.game, source if source is not None else ScriptedInput())
        bullets = bullets or {"b": BodySpec(radius=0.125, max_speed=math.inf)}
        spawn, radius = body_spawner(self.world, bullets)
        self.armed = self.game.add_system(ArmedSystem(self.world, loadouts, spawn, radius, self.collisions))

    def shooter(self, position: tuple[float, float], *, loadout: int = 1, team: int = 0, heading: float = 0.0,
                velocity: tuple[float, float] = (0.0, 0.0), radius: float = 0.4, components: tuple = (),
                **body: object) -> int:
        spec = BodySpec(position=position, velocity=velocity, heading=heading, radius=radius, max_speed=math.inf,
                        extra={"armed": loadout, "team": team}, **body)  # type: ignore[arg-type]
        return self.world.spawn(*components, body=spec)

    def body(self, position: tuple[float, float], *components: object, team: int = 0, **body: object) -> int:
        spec = BodySpec(position=position, max_speed=math.inf, extra={"team": team}, **body)  # type: ignore[arg-type]
        return self.world.spawn(*components, body=spec)

    def shots(self, kind: int | None = None):
        cols = self.world.columns
        import numpy as np
        shot = cols.column("shot")
        return np.flatnonzero(shot > 0 if kind is None else shot == kind)


def held(action: str, steps: int) -> ScriptedInput:
    """A source holding ``action`` for the first ``steps`` steps."""
    return ScriptedInput.steps([(0, action, steps)])


@pytest.fixture
def make_range():
    def make(weapons: list[Weapon] | Weapon, *, team: int = 1, **kwargs: object) -> Range:
        ws = tuple(weapons) if isinstance(weapons, list) else (weapons,)
        return Range([Armed(ws, team)], **kwargs)  # type: ignore[arg-type]
    return make
