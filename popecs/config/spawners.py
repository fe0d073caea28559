"""SpawnerSystem: keeps prefabs arriving at a configured rate (Ballworld's incoming balls)."""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from popecs.ecs import priorities
from popecs.ecs.components import Player
from popecs.ecs.system import System
from popecs.ecs.worlds import WORLD, worlds_of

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

    def tune(self, name: str, *, rate: Any = 1.0, max_alive: Any = 1.0, speed: Any = 1.0) -> None:
        """Scale spawner ``name``'s rate, its max_alive (rounded down) and its spawns' speed from now on.

        Each factor is one number, or one per world of a batch (see :mod:`popecs.ecs.worlds`).
        """
        if name not in self.spawners:
            raise KeyError(f"no spawner {name!r}; spawners: {', '.join(self.spawners) or 'none'}")
        axis = worlds_of(self.world)
        for what, factor in (("rate", rate), ("max_alive", max_alive), ("speed", speed)):
            values = np.asarray(factor, dtype=np.float64)
            if not (values >= 0).all():
                raise ValueError(f"spawner {name!r}: the {what} factor must be >= 0, got {factor!r}")
            axis.put((TUNING, name, what), values)

    def tuning(self, name: str, k: int = 0) -> dict[str, float]:
        """The factors :meth:`tune` set for spawner ``name`` in world ``k`` (all 1.0 when untuned)."""
        factors = self._factors(name)
        return {what: float(values[k]) for what, values in factors.items()}

    def _factors(self, name: str) -> dict[str, np.ndarray]:
        """Spawner ``name``'s factors, one per world."""
        axis = worlds_of(self.world)
        return {what: axis.get((TUNING, name, what), 1.0).astype(np.float64) for what in _UNTUNED}

    def alive(self, prefab: str) -> int:
        """How many live bodies came from ``prefab`` (a column count, no per-entity Python)."""
        return int(self.alive_per_world(prefab).sum())

    def alive_per_world(self, prefab: str) -> np.ndarray:
        """How many live bodies came from ``prefab`` in each world (a column count)."""
        index = self.prefabs.names.index(prefab)
        axis = worlds_of(self.world)
        rows = np.flatnonzero(self.world.columns.column(PREFAB_COLUMN) == index)
        counts: np.ndarray = np.bincount(axis.of_rows(rows), minlength=axis.count)
        return counts

    def spawn_one(self, spec: dict[str, Any], *, later: bool = True,
                  x_range: tuple[float, float] | None = None, world: int = 0) -> None:
        """Spawn one entity of spawner ``spec`` at a random place in its ranges (``x_range`` overrides x).

        A one-entity :meth:`spawn_many`: ``count`` calls of it make exactly
        what one ``spawn_many(spec, count)`` makes.
        """
        self.spawn_many(spec, 1, later=later, x_range=x_range, world=world)

    def spawn_many(self, spec: dict[str, Any], count: int, *, later: bool = True,
                   x_range: tuple[float, float] | None = None, world: int = 0) -> np.ndarray | None:
        """Spawn ``count`` entities of spawner ``spec`` in bulk; returns their ids when not ``later``.

        Each entity draws its numbers from the world's RNG in one row of
        ``rng.random((count, k))``, in the order x, radius (when the spawner
        has a radius range), y, vx, vy, colour (when it has colours), so
        the result does not depend on how the entities are split into calls.
        In a batch of worlds (:mod:`popecs.ecs.worlds`) they go into world
        ``world``, drawn from its RNG, relative to its player.
        """
        k = world
        w = self.world
        axis = worlds_of(w)
        prefab = self.prefabs.config.prefabs[spec["prefab"]]
        has_radius = tuple(spec["radius"]) != (0.0, 0.0)
        colors = spec["colors"]
        width = 4 + has_radius + bool(colors)
        u = axis.rng(k).random((count, width))
        cols = iter(range(width))

        def draw(lo_hi: Any) -> np.ndarray:
            lo, hi = float(lo_hi[0]), float(lo_hi[1])
            return lo + (hi - lo) * u[:, next(cols)]

        x = draw(x_range or spec["x"])
        if spec["relative_to"] == "player":
            player = int(axis.player_rows(Player)[k])
            if player >= 0:
                x = x + float(w.columns.pos[player, 0])
        r = draw(spec["radius"]) if has_radius else np.full(count, float(prefab["radius"]))
        y = draw(spec["y"])
        speed = self._spec_tuning(spec, k)["speed"]
        vx, vy = speed * draw(spec["vx"]), speed * draw(spec["vy"])
        b = w.border
        positions = np.column_stack([np.clip(x, b.xmin + r, b.xmax - r), np.clip(y, b.ymin + r, b.ymax - r)])
        overrides: dict[str, Any] = {}
        if speed != 1.0:
            overrides["max_speed"] = prefab["max_speed"] * speed
        body = self.prefabs.body_spec(spec["prefab"], **overrides)
        columns: dict[str, np.ndarray] = dict(axis.spawn_columns(k, count))
        if has_radius:
            columns["radius"] = r
        if colors:
            palette = np.array([tuple(c) + ((1.0,) if len(c) == 3 else ()) for c in colors], dtype=np.float32)
            pick = np.minimum((u[:, next(cols)] * len(colors)).astype(np.intp), len(colors) - 1)
            columns["color"] = palette[pick]
        spawned = ("spawned", spec["prefab"])
        axis.put_one(spawned, k, int(axis.get(spawned, 0)[k]) + count, int)
        make = self.prefabs.component_factory(spec["prefab"])
        velocities = np.column_stack([vx, vy])
        if later:
            w.spawn_many_later(count, make, body=body, positions=positions, velocities=velocities,
                                   columns=columns)
            return None
        return w.spawn_many(count, make, body=body, positions=positions, velocities=velocities, columns=columns)

    def populate(self, worlds: Any = (0,)) -> None:
        """Spawn every spawner's ``start_count`` now in each of ``worlds`` (game start and restart)."""
        for spec in self.spawners.values():
            if spec["start_count"]:
                for k in worlds:  # bounded by the worlds (re)starting
                    self.spawn_many(spec, spec["start_count"], later=False, world=int(k))

    def process(self, dt: float) -> None:
        axis = worlds_of(self.world)
        if self.world.batch is None:
            self.world.resources.setdefault("spawners", {})  # a single world has always had this table
        for name, spec in self.spawners.items():  # bounded by the configured spawners
            factors = self._factors(name)
            credit = axis.get(("spawners", name), 0.0).astype(np.float64) + spec["rate"] * factors["rate"] * dt
            due = credit.astype(np.int64)  # int(): toward zero, as credit >= 0
            axis.put(("spawners", name), credit - due)
            if not due.any():
                continue
            cap = (spec["max_alive"] * factors["max_alive"] + 1e-9).astype(np.int64)
            room = cap - self.alive_per_world(spec["prefab"]) - self._queued(spec["prefab"])
            make = np.minimum(due, room)
            for k in np.flatnonzero(make > 0).tolist():  # bounded by the worlds whose spawner is due this step
                self.spawn_many(spec, int(make[k]), world=k)

    def _spec_tuning(self, spec: dict[str, Any], k: int = 0) -> dict[str, float]:
        for name, known in self.spawners.items():
            if known is spec or known == spec:
                return self.tuning(name, k)
        return dict(_UNTUNED)  # a one-off spec (the rules' own variants): as configured

    def _queued(self, prefab: str) -> np.ndarray:
        """How many ``prefab`` bodies wait in the world's spawn queue, per world (one numpy count per request)."""
        index = self.prefabs.names.index(prefab)
        axis = worlds_of(self.world)
        queued = np.zeros(axis.count, dtype=np.int64)
        for request in self.world._spawn_queue:  # bounded by this step's spawn requests (bulk ones count once)
            values = request.values
            if values is not None and PREFAB_COLUMN in values:
                mine = np.broadcast_to(values[PREFAB_COLUMN], (request.count,)) == index
                if WORLD in values:
                    queued += np.bincount(np.broadcast_to(values[WORLD], (request.count,))[mine],
                                          minlength=axis.count)
                else:
                    queued[0] += int(np.count_nonzero(mine))
        return queued
