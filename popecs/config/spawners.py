"""SpawnerSystem: keeps prefabs arriving at a configured rate (Ballworld's incoming balls)."""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from popecs.ecs import priorities
from popecs.ecs.components import Player
from popecs.ecs.system import System

if TYPE_CHECKING:
    from popecs.config.prefabs import Prefabs
    from popecs.ecs.world import World

#: column holding each body's prefab index (-1: not from a prefab)
PREFAB_COLUMN = "prefab"
#: the key in ``world.resources`` of the rules' spawner factors (see SpawnerSystem.tune)
TUNING = "spawner_tuning"
_UNTUNED = {"rate": 1.0, "max_alive": 1.0, "speed": 1.0}


class SpawnerSystem(System):
    """Spawns each ``[spawners.NAME]`` prefab at ``rate`` per second while fewer than ``max_alive`` live.

    Positions and velocities are drawn uniformly from the configured ranges
    with the world's seeded RNG; with ``relative_to = "player"`` the x range
    is measured from the player. The fractional spawn budget lives in
    ``world.resources`` so save files carry it.

    A game's rules can tune a spawner while it runs (difficulty, a grace
    period) without touching its configuration: :meth:`tune` stores factors
    in ``world.resources`` (saved, and part of the digest) that scale its
    ``rate``, its ``max_alive`` and the speed of what it spawns (velocity
    and the prefab's ``max_speed``).
    """

    priority = priorities.RULES - 10

    def __init__(self, world: World, spawners: dict[str, dict[str, Any]], prefabs: Prefabs) -> None:
        super().__init__(world)
        self.spawners = spawners
        self.prefabs = prefabs

    def tune(self, name: str, *, rate: float = 1.0, max_alive: float = 1.0, speed: float = 1.0) -> None:
        """Scale spawner ``name``'s rate, its max_alive (rounded down) and its spawns' speed from now on."""
        if name not in self.spawners:
            raise KeyError(f"no spawner {name!r}; spawners: {', '.join(self.spawners) or 'none'}")
        for what, factor in (("rate", rate), ("max_alive", max_alive), ("speed", speed)):
            if not factor >= 0:
                raise ValueError(f"spawner {name!r}: the {what} factor must be >= 0, got {factor!r}")
        tuning = self.world.resources.setdefault(TUNING, {})
        tuning[name] = {"rate": float(rate), "max_alive": float(max_alive), "speed": float(speed)}

    def tuning(self, name: str) -> dict[str, float]:
        """The factors :meth:`tune` set for spawner ``name`` (all 1.0 when untuned)."""
        return dict(self.world.resources.get(TUNING, {}).get(name, _UNTUNED))

    def alive(self, prefab: str) -> int:
        """How many live bodies came from ``prefab`` (a column count, no per-entity Python)."""
        index = self.prefabs.names.index(prefab)
        return int(np.count_nonzero(self.world.columns.column(PREFAB_COLUMN) == index))

    def spawn_one(self, spec: dict[str, Any], *, later: bool = True,
                  x_range: tuple[float, float] | None = None) -> None:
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
        speed = self._spec_tuning(spec)["speed"]
        velocity = (speed * float(rng.uniform(*spec["vx"])), speed * float(rng.uniform(*spec["vy"])))
        if speed != 1.0:
            overrides["max_speed"] = self.prefabs.config.prefabs[spec["prefab"]]["max_speed"] * speed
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
            factors = self.tuning(name)
            credit = float(budget.get(name, 0.0)) + spec["rate"] * factors["rate"] * dt
            due = int(credit)
            budget[name] = credit - due
            if due <= 0:
                continue
            cap = int(spec["max_alive"] * factors["max_alive"] + 1e-9)
            room = cap - self.alive(spec["prefab"]) - self._queued(spec["prefab"])
            for _ in range(max(0, min(due, room))):
                self.spawn_one(spec)

    def _spec_tuning(self, spec: dict[str, Any]) -> dict[str, float]:
        for name, known in self.spawners.items():
            if known is spec or known == spec:
                return self.tuning(name)
        return dict(_UNTUNED)  # a one-off spec (the rules' own variants): as configured

    def _queued(self, prefab: str) -> int:
        index = self.prefabs.names.index(prefab)
        return sum(1 for _, spec, _ in self.world._spawn_queue
                   if spec is not None and spec.extra.get(PREFAB_COLUMN) == index)
