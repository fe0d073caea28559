"""SpawnerSystem: keeps prefabs arriving at a configured rate (Ballworld's incoming balls)."""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from popecs.ecs import priorities
from popecs.ecs.components import Player
from popecs.ecs.system import System

if TYPE_CHECKING:
    from popecs.config.prefabs import Prefabs
    from popecs.ecs.world import World

#: column holding each body's prefab index (-1: not from a prefab)
PREFAB_COLUMN = "prefab"


class SpawnerSystem(System):
    """Spawns each ``[spawners.NAME]`` prefab at ``rate`` per second while fewer than ``max_alive`` live.

    Positions and velocities are drawn uniformly from the configured ranges
    with the world's seeded RNG; with ``relative_to = "player"`` the x range
    is measured from the player. The fractional spawn budget lives in
    ``world.resources`` so save files carry it.
    """

    priority = priorities.RULES - 10

    def __init__(self, world: World, spawners: dict[str, dict], prefabs: "Prefabs") -> None:
        super().__init__(world)
        self.spawners = spawners
        self.prefabs = prefabs

    def alive(self, prefab: str) -> int:
        """How many live bodies came from ``prefab`` (a column count, no per-entity Python)."""
        index = self.prefabs.names.index(prefab)
        return int(np.count_nonzero(self.world.columns.column(PREFAB_COLUMN) == index))

    def spawn_one(self, spec: dict, *, later: bool = True, x_range: tuple[float, float] | None = None) -> None:
        """Spawn one entity of spawner ``spec`` at a random place in its ranges (``x_range`` overrides x)."""
        rng = self.world.rng
        x = rng.uniform(*(x_range or spec["x"]))
        if spec["relative_to"] == "player":
            player = self.world.first(Player)
            if player is not None:
                x += self.world.body(player).position.x
        b = self.world.border
        overrides = {}
        r = self.prefabs.config.prefabs[spec["prefab"]]["radius"]
        if tuple(spec["radius"]) != (0.0, 0.0):
            r = overrides["radius"] = float(rng.uniform(*spec["radius"]))
        x = float(np.clip(x, b.xmin + r, b.xmax - r))
        y = float(np.clip(rng.uniform(*spec["y"]), b.ymin + r, b.ymax - r))
        velocity = (float(rng.uniform(*spec["vx"])), float(rng.uniform(*spec["vy"])))
        comps, body = self.prefabs.build(spec["prefab"], (x, y), velocity, **overrides)
        if spec["colors"]:
            color = spec["colors"][int(rng.integers(len(spec["colors"])))]
            body.extra["color"] = tuple(color) + ((1.0,) if len(color) == 3 else ())
        spawned = self.world.resources.setdefault("spawned", {})
        spawned[spec["prefab"]] = int(spawned.get(spec["prefab"], 0)) + 1
        if later:
            self.world.spawn_later(*comps, body=body)
        else:
            self.world.spawn(*comps, body=body)

    def populate(self) -> None:
        """Spawn every spawner's ``start_count`` now (game start and restart)."""
        for spec in self.spawners.values():
            for _ in range(spec["start_count"]):
                self.spawn_one(spec, later=False)

    def process(self, dt: float) -> None:
        budget = self.world.resources.setdefault("spawners", {})
        for name, spec in self.spawners.items():
            credit = float(budget.get(name, 0.0)) + spec["rate"] * dt
            due = int(credit)
            budget[name] = credit - due
            if due <= 0:
                continue
            room = spec["max_alive"] - self.alive(spec["prefab"]) - self._queued(spec["prefab"])
            for _ in range(max(0, min(due, room))):
                self.spawn_one(spec)

    def _queued(self, prefab: str) -> int:
        index = self.prefabs.names.index(prefab)
        return sum(1 for _, spec, _ in self.world._spawn_queue
                   if spec is not None and spec.extra.get(PREFAB_COLUMN) == index)
