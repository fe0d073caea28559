"""The world axis: one World's columns holding K independent worlds (batched stepping, issue 16).

A batched World keeps a world index per row (the ``world`` column) and a
per-world id (``local_id``: the entity id the body would have in a world of
its own), and its per-world state as arrays indexed by world
(:class:`WorldBatch`): clock, step count, seed and RNG stream, game over, the
player of each world, and the rules' and spawners' numbers (ball budget,
difficulty factors, round start ...).

Systems that keep per-world state ask :func:`worlds_of` for the axis and
work on arrays of length K. A World that is not batched answers with a
:class:`OneWorld`: the same interface over a one-element axis, its numbers
kept where they always were (``world.resources``, ``world.time``,
``world.rng``), so a single game's state and digests are what they were.
"""
from __future__ import annotations

from collections.abc import Sequence
from operator import attrgetter
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from popecs.ecs.world import World

#: column: the world index of each row (batched worlds only)
WORLD = "world"
#: column: each body's entity id within its own world (1, 2, ... in spawn order since the world's reset)
LOCAL = "local_id"

#: a per-world number's path in ``world.resources`` (a single world keeps it there, nested)
Path = tuple[str, ...]


class OneWorld:
    """The world axis of an ordinary World: K = 1, every number where the World always kept it."""

    count = 1

    def __init__(self, world: World) -> None:
        self.world = world

    # -- clocks and random streams ------------------------------------------------
    @property
    def time(self) -> np.ndarray:
        """Each world's game time (one element)."""
        return np.array([self.world.time])

    def rng(self, k: int) -> np.random.Generator:
        """World ``k``'s random stream."""
        return self.world.rng

    # -- rows -----------------------------------------------------------------------
    def of_rows(self, rows: np.ndarray) -> np.ndarray:
        """The world index of each of these column rows (all 0)."""
        return np.zeros(len(rows), dtype=np.intp)

    def time_of_rows(self, rows: np.ndarray) -> float | np.ndarray:
        """The game time of each row's world (a scalar here: every row shares it)."""
        return self.world.time

    def rows_of(self, rows: np.ndarray, k: int) -> np.ndarray:
        """The rows among ``rows`` that belong to world ``k``."""
        return rows

    def spawn_columns(self, k: int, count: int) -> dict[str, Any]:
        """The extra column values a spawn into world ``k`` needs (none here)."""
        return {}

    # -- per-world numbers ----------------------------------------------------------
    def get(self, path: Path, default: float | int | bool) -> np.ndarray:
        """The number at ``path`` for every world (``default`` where it was never set)."""
        node: Any = self.world.resources
        for key in path:
            if not isinstance(node, dict) or key not in node:
                return np.array([default])
            node = node[key]
        return np.array([node])

    def put(self, path: Path, values: np.ndarray, kind: type = float) -> None:
        """Set the number at ``path`` for every world (kept as a plain ``kind`` in resources)."""
        node = self.world.resources
        for key in path[:-1]:
            node = node.setdefault(key, {})
        node[path[-1]] = kind(np.asarray(values).reshape(-1)[0])

    def put_one(self, path: Path, k: int, value: float | int | bool, kind: type = float) -> None:
        """Set the number at ``path`` for world ``k`` only."""
        self.put(path, np.array([value]), kind)

    def player_components(self, component_type: type) -> list[Any]:
        """Each world's player's ``component_type`` component (None: no player, or none of that type)."""
        from popecs.ecs.components import Player

        player = self.world.first(Player)
        return [None if player is None else self.world.try_component(player, component_type)]

    def player_values(self, component_type: type, field: str, default: float = 0.0) -> np.ndarray:
        """One number field of each world's player's ``component_type`` (``default`` where there is none)."""
        return _values(self.player_components(component_type), field, default)

    def players_changed(self, worlds: np.ndarray) -> None:
        """Say that code changed the players' components of ``worlds`` (score, health ...); nothing to do here."""

    def player_rows(self, player_type: type) -> np.ndarray:
        """Each world's player row (-1: none), from the cached index: the lowest id with ``player_type``."""
        first = self.world.first(player_type)
        return np.array([-1 if first is None else self.world.row_of(first)], dtype=np.intp)


class WorldBatch(OneWorld):
    """The world axis of a batched World: K worlds, each with its own clock, seed, RNG and numbers.

    Made by :func:`make_batched` (which adds the ``world`` and ``local_id``
    columns). Per-world numbers live in :attr:`numbers` (one array per
    resource path), never in ``world.resources``.
    """

    def __init__(self, world: World, seeds: Sequence[int]) -> None:
        super().__init__(world)
        self.count = len(seeds)
        self.seeds = np.array([int(s) for s in seeds], dtype=np.int64)
        self.clock = np.zeros(self.count)
        self.steps = np.zeros(self.count, dtype=np.int64)
        self.next_local = np.ones(self.count, dtype=np.int64)
        self.rngs = [np.random.default_rng(int(s)) for s in self.seeds]
        self.numbers: dict[Path, np.ndarray] = {}
        self.kinds: dict[Path, type] = {}
        #: the actions held in each world this step (a BatchInput, set by the game that owns the batch)
        self.input: Any = None
        #: the player entity of each world (-1: none), kept by the game that owns the batch; ``version``
        #: counts its changes (what is derived from the players is kept until it changes)
        self.player_ids = np.full(self.count, -1, dtype=np.int64)
        self.version = 0
        self._derived: dict[Any, tuple[int, Any]] = {}
        self._values: dict[Any, tuple[int, np.ndarray]] = {}
        #: the players' hoppers' state as arrays between steps (a popecs.input.listeners.HopperStates), or None
        self.hoppers: Any = None

    @property
    def time(self) -> np.ndarray:
        """Each world's game time (the array itself: write through it)."""
        return self.clock

    def rng(self, k: int) -> np.random.Generator:
        """World ``k``'s random stream."""
        return self.rngs[k]

    def of_rows(self, rows: np.ndarray) -> np.ndarray:
        """The world index of each of these column rows."""
        index: np.ndarray = self.world.columns.column(WORLD)[rows].astype(np.intp)
        return index

    def time_of_rows(self, rows: np.ndarray) -> float | np.ndarray:
        """The game time of each row's world."""
        times: np.ndarray = self.clock[self.of_rows(rows)]
        return times

    def rows_of(self, rows: np.ndarray, k: int) -> np.ndarray:
        """The rows among ``rows`` that belong to world ``k``."""
        found: np.ndarray = rows[self.of_rows(rows) == k]
        return found

    def spawn_columns(self, k: int, count: int) -> dict[str, Any]:
        """``{"world": k}`` for ``count`` rows."""
        return {WORLD: np.full(count, k, dtype=np.int32)}

    def get(self, path: Path, default: float | int | bool) -> np.ndarray:
        """The number at ``path`` for every world (``default`` where it was never set); a copy."""
        found = self.numbers.get(path)
        if found is None:
            return np.full(self.count, default)
        return found.copy()

    def put(self, path: Path, values: np.ndarray, kind: type = float) -> None:
        """Set the number at ``path`` for every world."""
        dtype = {float: np.float64, int: np.int64, bool: np.bool_}[kind]
        self.numbers[path] = np.array(np.broadcast_to(values, (self.count,)), dtype=dtype)
        self.kinds[path] = kind

    def put_one(self, path: Path, k: int, value: float | int | bool, kind: type = float) -> None:
        """Set the number at ``path`` for world ``k`` only (the others keep theirs, or 0 if never set)."""
        if path not in self.numbers:
            self.put(path, np.zeros(self.count), kind)
        self.numbers[path][k] = value

    def derived(self, key: Any, build: Any) -> Any:
        """``build()``, kept under ``key`` until the players change (:attr:`version`)."""
        found = self._derived.get(key)
        if found is None or found[0] != self.version:
            found = self._derived[key] = (self.version, build())
        return found[1]

    def player_rows_now(self) -> np.ndarray:
        """Each world's player row now (-1: none), one gather from the entity -> row table."""
        has = self.player_ids >= 0
        rows = np.full(self.count, -1, dtype=np.intp)
        rows[has] = self.world.rows_of(self.player_ids[has], missing=-1)
        return rows

    def player_values(self, component_type: type, field: str, default: float = 0.0) -> np.ndarray:
        """One number field of each world's player's ``component_type`` (``default`` where there is none).

        Read from a copy kept as an array (made again when the players
        change): code that changes players' components must say so with
        :meth:`players_changed` (the rules' handlers do, for the worlds of their events).
        """
        key = (component_type, field, default)
        found = self._values.get(key)
        if found is None or found[0] != self.version:
            found = self._values[key] = (self.version, _values(self.player_components(component_type), field, default))
        return found[1]

    def players_changed(self, worlds: np.ndarray) -> None:
        """Code changed the players' components of ``worlds``: read their kept numbers again (bounded by them)."""
        worlds = np.asarray(worlds, dtype=np.intp).reshape(-1)
        if not len(worlds):
            return
        for (component_type, field, default), (version, values) in self._values.items():
            if version == self.version:
                comps = self.player_components(component_type)
                values[worlds] = [default if comps[k] is None else getattr(comps[k], field) for k in worlds.tolist()]

    def players_replaced(self, worlds: np.ndarray) -> None:
        """The players of ``worlds`` are new (:attr:`player_ids` set): what is kept for them is read again.

        Work bounded by those worlds: the kept component lists, numbers and
        hopper arrays of the other worlds stay as they are.
        """
        worlds = np.asarray(worlds, dtype=np.intp).reshape(-1)
        world = self.world
        ids = self.player_ids[worlds].tolist()
        for key, (version, comps) in self._derived.items():
            if version == self.version and key[0] == "components":
                for k, e in zip(worlds.tolist(), ids, strict=True):  # bounded by the worlds replaced
                    comps[k] = None if e < 0 else world.try_component(e, key[1])
        self.players_changed(worlds)

    def player_components(self, component_type: type) -> list[Any]:
        """Each world's player's ``component_type`` component (None: no player, or none of that type)."""
        def build() -> list[Any]:
            world = self.world
            return [None if e < 0 else world.try_component(e, component_type) for e in self.player_ids.tolist()]

        found: list[Any] = self.derived(("components", component_type), build)
        return found

    def player_rows(self, player_type: type) -> np.ndarray:
        """Each world's player row (-1: none): the lowest id with ``player_type`` in each world."""
        from popecs.ecs.components import Player

        if player_type is Player:
            return self.player_rows_now()

        def build() -> np.ndarray:
            rows = self.world.rows_with(player_type)
            ids = self.world.columns.entity[rows]
            order = np.argsort(ids, kind="stable")[::-1]  # highest id first: the lowest is written last
            out = np.full(self.count, -1, dtype=np.intp)
            out[self.of_rows(rows[order])] = rows[order]
            return out

        found: np.ndarray = self.world.cached(("batch.player_rows", player_type), build)
        return found

    # -- lifecycle ------------------------------------------------------------------
    def created(self, rows: np.ndarray) -> None:
        """Give new rows their per-world ids, in row order within each world (called by the World)."""
        if not len(rows):
            return
        w = self.of_rows(rows)
        if len(w) and (w.min() < 0 or w.max() >= self.count):
            bad = int(w[(w < 0) | (w >= self.count)][0])
            raise ValueError(f"a body was spawned into world {bad}; a batch of {self.count} worlds has "
                             f"0..{self.count - 1} (give the spawn columns={{'world': k}}: see popecs.ecs.worlds)")
        order = np.argsort(w, kind="stable")
        ws = w[order]
        counts = np.bincount(ws, minlength=self.count)
        starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
        rank = np.arange(len(ws)) - starts[ws]
        local = np.empty(len(rows), dtype=np.int64)
        local[order] = self.next_local[ws] + rank
        self.world.columns.column(LOCAL)[rows] = local
        self.next_local += counts

    def restart_worlds(self, worlds: np.ndarray, seeds: np.ndarray) -> None:
        """Clocks, per-world ids, RNGs and numbers of ``worlds`` as a fresh world's (their bodies are gone)."""
        self.clock[worlds] = 0.0
        self.steps[worlds] = 0
        self.next_local[worlds] = 1
        self.seeds[worlds] = seeds
        for k, s in zip(worlds.tolist(), seeds.tolist(), strict=True):  # bounded by the worlds restarting
            self.rngs[k] = np.random.default_rng(int(s))
        for values in self.numbers.values():
            values[worlds] = 0
        for path in [p for p in self.numbers if p[0] == "spawner_tuning"]:
            self.numbers[path][worlds] = 1.0


def _values(comps: list[Any], field: str, default: float) -> np.ndarray:
    """``field`` of each component as float64 (``default`` for None), one pass over them."""
    if all(c is not None for c in comps):  # one C-level pass over the components (bounded by them)
        return np.fromiter(map(attrgetter(field), comps), dtype=np.float64, count=len(comps))
    return np.array([default if c is None else getattr(c, field) for c in comps], dtype=np.float64)


def worlds_of(world: World) -> OneWorld:
    """The world axis of ``world``: its :class:`WorldBatch`, or a :class:`OneWorld` view of an ordinary World."""
    batch: OneWorld | None = world.batch
    if batch is None:
        batch = OneWorld(world)
    return batch


def make_batched(world: World, seeds: Sequence[int]) -> WorldBatch:
    """Turn an empty World into a batch of ``len(seeds)`` worlds (adds the ``world`` and ``local_id`` columns)."""
    from popecs.ecs.columns import ColumnSpec

    if len(world.columns):
        raise ValueError("make_batched needs an empty World (batch it before spawning anything)")
    if len(seeds) < 1:
        raise ValueError("a batch needs at least one world")
    world.add_column(WORLD, ColumnSpec(np.int32, (), -1))
    world.add_column(LOCAL, ColumnSpec(np.int64, (), 0))
    batch = WorldBatch(world, seeds)
    world.batch = batch
    return batch
