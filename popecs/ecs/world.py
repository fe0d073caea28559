"""The World: one game's esper world, its body columns, forces, border, clock, seed and deferred lifecycle.

Pop's cBiota applied adds and deletes as deferred service requests once a
step (deletes first); so does the World: systems and rule handlers call
:meth:`World.spawn_later` / :meth:`World.delete_later`, and the lifecycle
system calls :meth:`World.flush` at its fixed point of the step. Setup code
may use the immediate :meth:`World.spawn` / :meth:`World.delete`.

Bulk first: :meth:`World.spawn_many` (and ``spawn_many_later``) make many
entities from one body spec and arrays of positions, velocities and column
values; the one-entity forms are thin conveniences over it. A flush
removes all of a step's deletes in one pass (:meth:`Columns.remove_many`),
so its cost follows the number of deletes, and the rows it leaves depend
only on which entities went.

Bodies made in bulk keep their esper components *packed* beside their
rows (see :mod:`popecs.ecs.packed`: no esper objects per body until esper
code changes one), so spawning and deleting them costs no Python per body;
every esper and World call answers as it did. Systems find bodies by kind
with the cached index arrays :meth:`World.rows_with` / :meth:`World.ids_with`
(see :mod:`popecs.ecs.kinds`) instead of looping over :meth:`World.query`.

esper 3 keeps its world in module globals; every World has its own esper
world name and :meth:`World.activate` switches to it, so two games (or two
tests) never see each other's entities.
"""
from __future__ import annotations

import contextlib
import gc
import itertools
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeAlias

import esper
import numpy as np

from popecs.ecs import esper_internals
from popecs.ecs import validate as v
from popecs.ecs.body import BodySpec
from popecs.ecs.border import Border, WorldShape
from popecs.ecs.columns import Columns, ColumnSpec, sorted_unique
from popecs.ecs.kinds import KindIndex, RowTable
from popecs.ecs.packed import COMPONENTS, SIGNATURE, PackedBodies, real_members
from popecs.ecs.shared import SharedComponents, share_made
from popecs.ecs.handles import (
    HANDLE_TYPES,
    Acceleration,
    Body,
    Lifetime,
    RowRef,
    Transform,
    Velocity,
)

if TYPE_CHECKING:
    from popecs.physics.forces import Force

_world_ids = itertools.count(1)

#: bodies are packed (see :mod:`popecs.ecs.packed`) when at least this many of one spawn (or of a loaded
#: save) share their component types; fewer are made ordinary esper entities with their handles
PACK_MIN = 8

#: a kind with at most this many esper entities (and no packed body) keeps its cached index arrays across
#: spawns and deletes of other kinds: checking its id set costs less than building them again
FINGERPRINT_MAX = 64

#: what :meth:`World.spawn_many` accepts as components: a per-entity factory, one sequence per entity,
#: a :class:`~popecs.ecs.shared.SharedComponents` template, or None
ComponentSource: TypeAlias = "Callable[[], Sequence[Any]] | Sequence[Sequence[Any]] | SharedComponents | None"

#: what a spawn's components are held as until they are packed: one sequence per entity, or one shared template
ComponentLists: TypeAlias = "list[Any] | SharedComponents"


@dataclass
class SpawnRequest:
    """One queued :meth:`World.spawn_later` / :meth:`World.spawn_many_later` request."""

    count: int
    components: ComponentLists
    values: dict[str, Any] | None   # column values, one or one per row (None: no body)
    then: Any = None
    single: bool = False             # spawn_later: ``then`` gets one id, not an array


@contextlib.contextmanager
def paused_gc(count: int, at_least: int = 10_000) -> Iterator[None]:
    """Pause Python's cyclic garbage collector while ``count`` entities' worth of objects are made at once.

    Making 100k entities allocates about a million objects that all stay
    alive; with the collector on, each of its generational passes walks them
    again, which costs more than making them. Batches of fewer than
    ``at_least`` leave it alone.
    """
    if count < at_least or not gc.isenabled():
        yield
        return
    gc.disable()
    try:
        yield
    finally:
        gc.enable()


def _merge_singles(queue: list[SpawnRequest]) -> Iterator[SpawnRequest]:
    """The queue with each run of one-entity ``spawn_later`` requests (no ``then``, same columns) made one request.

    The merged request makes the same entities, ids and rows as the run
    would one at a time, with one column write per column instead of one
    per entity and column.
    """
    run: list[SpawnRequest] = []

    def merged() -> SpawnRequest:
        keys = run[0].values or {}
        values = {k: np.array([r.values[k] for r in run]) for k in keys}  # type: ignore[index]
        return SpawnRequest(len(run), [r.components[0] for r in run], values)  # type: ignore[index]

    for request in queue:
        mergeable = request.single and request.then is None and request.values is not None
        if run and not (mergeable and request.values.keys() == run[0].values.keys()):  # type: ignore[union-attr]
            yield merged() if len(run) > 1 else run[0]
            run = []
        if mergeable:
            run.append(request)
        else:
            yield request
    if run:
        yield merged() if len(run) > 1 else run[0]


def _first(item: tuple[int, Any]) -> int:
    return item[0]


def _values_of(packed: tuple[Any, ...] | SharedComponents) -> tuple[Any, ...]:
    """A packed row's components to read values from (a shared template as it is: for save files and digests)."""
    return packed.components if isinstance(packed, SharedComponents) else packed


def _distinct(comps: tuple[Any, ...]) -> tuple[Any, ...]:
    """A packed tuple's components as esper's table would hold them (the last of a repeated type wins)."""
    if len(comps) < 2 or len({type(c) for c in comps}) == len(comps):
        return comps
    return tuple(dict(zip(map(type, comps), comps, strict=True)).values())


def _count(count: Any) -> int:
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
        raise ValueError(f"count must be a whole number >= 0, got {count!r}")
    return int(count)


def _component_lists(count: int, components: Any, *, share: bool) -> ComponentLists:
    """One sequence of components per entity, from a factory, a sequence of sequences or None; or one template.

    With ``share`` (the entities get bodies, so they are packed) a
    factory's results that are interchangeable with copies of the first
    become one :class:`SharedComponents` (see :mod:`popecs.ecs.shared`);
    the rest are dropped at once, while they are still in the cache.
    """
    if components is None:
        return [()] * count
    if isinstance(components, SharedComponents):
        return components if share else [components.own() for _ in range(count)]
    if callable(components):
        if not share or count < PACK_MIN:
            return [components() for _ in range(count)]
        # the collector's passes over objects that are about to be dropped (or kept for good) are wasted work
        with paused_gc(count, at_least=PACK_MIN):
            made = [components() for _ in range(count)]
            template = share_made(made)
            if template is not None:
                del made  # dropped while still in the cache (the template holds the first entity's)
                return template
        return made
    lists = list(components)
    if len(lists) != count:
        raise ValueError(f"components has {len(lists)} entries for {count} entities")
    return lists


def _vec2_rows(what: str, value: Any, count: int) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise v.ComponentValueError(f"{what} must be numbers, got {type(value).__name__}") from None
    if arr.shape != (count, 2):
        raise v.ComponentValueError(f"{what} must have shape ({count}, 2), got {arr.shape}")
    finite = np.isfinite(arr).all(axis=1)
    if not finite.all():
        row = _first_bad(finite)
        raise v.ComponentValueError(f"{what}[{row}] must be finite, got {arr[row].tolist()!r}")
    return arr


def _first_bad(ok: Any) -> int:
    return int(np.flatnonzero(~np.asarray(ok).reshape(len(ok), -1).all(axis=1))[0])


_MAY_BE_INF = frozenset({"max_speed", "lifetime"})
_COLUMN_CHECKS: dict[str, Callable[[np.ndarray], tuple[np.ndarray, str]]] = {
    "radius": lambda a: (a > 0, "> 0"),
    "mass": lambda a: (a > 0, "> 0"),
    "bounciness": lambda a: ((a >= 0) & (a <= 1), "in [0, 1]"),
    "max_speed": lambda a: (~np.isnan(a) & (a >= 0), ">= 0 (inf for none)"),
    "lifetime": lambda a: (~np.isnan(a) & (a >= 0), ">= 0 (inf for forever)"),
    "age": lambda a: (a >= 0, ">= 0"),
}


class World:
    """One simulation: entities (esper), hot columns, forces, border, time and a seeded RNG."""

    def __init__(self, *, name: str | None = None, seed: int = 0, border: Border | None = None,
                 shape: WorldShape | str = WorldShape.RECT, capacity: int = 1024) -> None:
        self.name = name or f"popecs-world-{next(_world_ids)}"
        if self.name in esper.list_worlds() and esper.current_world != self.name:
            esper.delete_world(self.name)  # a fresh world under a reused name
        self.seed = int(seed)
        self.border = border or Border()
        self.shape = WorldShape.parse(shape) if not isinstance(shape, WorldShape) else shape
        self.columns = Columns(capacity)
        self.columns.on_move = self._row_moved
        self._row_table = RowTable(capacity)
        self._packed = PackedBodies(self.columns, self._row_table)
        #: cached "which entities / rows have component T" arrays (see :meth:`ids_with`, :meth:`rows_with`)
        self.kinds = KindIndex(self._members, self._row_table, self.columns.__len__, self._members_fingerprint)
        self.rng = np.random.default_rng(self.seed)
        self.time = 0.0
        self.step_count = 0
        self.forces: dict[str, Force] = {}
        self.resources: dict[str, Any] = {}
        self._spawn_queue: list[SpawnRequest] = []
        self._delete_queue: dict[int, None] = {}       # one-entity requests (and folded bulk ones)
        self._delete_chunks: list[np.ndarray] = []      # bulk requests not yet folded, in order after the dict's
        self._state_hooks: dict[str, tuple[Any, Any]] = {}
        #: the per-world state when this World's columns hold a batch of worlds (see popecs.ecs.worlds)
        self.batch: Any = None
        self.activate()
        esper.clear_database()
        self._packed.install()

    # -- esper ----------------------------------------------------------------
    def activate(self) -> None:
        """Make this world esper's current world (call before using esper's functions directly)."""
        if esper.current_world != self.name:
            esper.switch_world(self.name)

    def close(self) -> None:
        """Forget this world's esper data."""
        if self.name in esper.list_worlds():
            if esper.current_world == self.name:
                esper.switch_world("default")
            esper.delete_world(self.name)

    def reset(self, seed: int | None = None) -> None:
        """Start the world afresh: no entities, requests or resources, clock at 0, RNG reseeded.

        Forces, border, the columns' schema and registered systems stay;
        state hooks are told to forget their state (``put(None)``).
        """
        self.activate()
        self._spawn_queue.clear()
        self._delete_queue.clear()
        self._delete_chunks.clear()
        self.columns.clear()
        self._fresh_row_table()
        esper.clear_database()
        self._packed.install()
        if seed is not None:
            self.seed = int(seed)
        self.rng = np.random.default_rng(self.seed)
        self.time = 0.0
        self.step_count = 0
        self.resources.clear()
        for _, put in self._state_hooks.values():
            put(None)

    def add_state_hook(self, name: str, get: Any, put: Any) -> None:
        """Let a system keep part of the simulation state outside the columns and components.

        ``get()`` returns that state as plain JSON data; ``put(data)`` restores
        it. Save files and :func:`~popecs.ecs.persist.state_digest` include it,
        so a loaded game continues exactly (e.g. which pairs are touching).
        """
        self._state_hooks[name] = (get, put)

    # -- forces ---------------------------------------------------------------
    def add_force(self, name: str, force: Force) -> int:
        """Register a force under ``name``; bodies opt in through ``BodySpec.forces``. Returns its bit."""
        from popecs.physics.forces import Force

        if not isinstance(force, Force):
            raise TypeError(f"force {name!r} must be a popecs Force, got {type(force).__name__}")
        if name in self.forces:
            raise ValueError(f"force {name!r} is already registered")
        if len(self.forces) >= 32:
            raise ValueError("a world holds at most 32 forces")
        force.attach(self)  # the columns it keeps per body, if any
        self.forces[name] = force
        return len(self.forces) - 1

    @property
    def force_bits(self) -> dict[str, int]:
        """Force name -> its bit index in the ``forces`` column."""
        return {name: i for i, name in enumerate(self.forces)}

    # -- entities -------------------------------------------------------------
    def spawn(self, *components: Any, body: BodySpec | dict[str, Any] | None = None) -> int:
        """Create an entity now with ``components`` and, if ``body`` is given, a row of hot state.

        A one-entity :meth:`spawn_many`.
        """
        return int(self.spawn_many(1, [components], body=body)[0])

    def spawn_many(self, count: int, components: ComponentSource = None, *,
                   body: BodySpec | dict[str, Any] | None = None,
                   positions: Any = None, velocities: Any = None, columns: dict[str, Any] | None = None) -> np.ndarray:
        """Create ``count`` entities now, in bulk; returns their ids (ascending, consecutive).

        ``components`` gives each entity its own components: a callable called
        once per entity (``lambda: (Name("ball"), Ball())``), or a sequence of
        ``count`` sequences, or a :class:`~popecs.ecs.shared.SharedComponents`
        template (each entity gets its own copies), or None. Bodies whose
        factory results are all alike share one template until one of
        them is read (see :mod:`popecs.ecs.shared`): reading gives each its
        own objects, as if each had kept its own from the start.

        ``body`` is one spec shared by all (checked
        once); ``positions`` and ``velocities`` are ``(count, 2)`` arrays and
        ``columns`` maps column names to one value per entity (``radius``,
        ``color``, ...), each checked as a whole. When ``radius`` varies and
        the spec has no ``mass``, each mass is ``density * radius**3``. The
        rows are appended in order, exactly as ``count`` calls of :meth:`spawn`
        with the matching specs would make them.
        """
        count = _count(count)
        values = self._bulk_values(count, self._as_spec(body), positions, velocities, columns)
        with paused_gc(count):
            return self._create(count, _component_lists(count, components, share=values is not None), values)

    def spawn_later(self, *components: Any, body: BodySpec | dict[str, Any] | None = None, then: Any = None) -> None:
        """Ask for an entity to be created at the next flush. ``then(entity)`` runs after it exists.

        The body is validated now, so a bad request fails where it was made.
        """
        values = self._bulk_values(1, self._as_spec(body), None, None, None)
        self._spawn_queue.append(SpawnRequest(1, [components], values, then, single=True))

    def spawn_many_later(self, count: int, components: ComponentSource = None, *,
                         body: BodySpec | dict[str, Any] | None = None, positions: Any = None, velocities: Any = None,
                         columns: dict[str, Any] | None = None, then: Any = None) -> None:
        """:meth:`spawn_many` at the next flush; ``then(entities)`` gets the id array after they exist.

        Everything is validated and the components are made now, so a bad
        request fails where it was made.
        """
        count = _count(count)
        values = self._bulk_values(count, self._as_spec(body), positions, velocities, columns)
        with paused_gc(count):
            lists = _component_lists(count, components, share=values is not None)
            self._spawn_queue.append(SpawnRequest(count, lists, values, then))

    def delete(self, entity: int) -> None:
        """Delete an entity now (its handles go dead; the last row moves into its place)."""
        self.activate()
        if not esper.entity_exists(entity):
            raise KeyError(f"entity {entity} does not exist")
        self._delete_entities(np.array([entity], dtype=np.int64))
        self._fold_deletes().pop(entity, None)

    def delete_later(self, entity: int) -> None:
        """Ask for ``entity`` to be deleted at the next flush (asking twice is harmless)."""
        queue = self._fold_deletes() if self._delete_chunks else self._delete_queue
        queue[int(entity)] = None

    def delete_many_later(self, entities: Any) -> None:
        """Ask for all of ``entities`` to be deleted at the next flush (kept as one array until the flush)."""
        self._delete_chunks.append(np.array(entities, dtype=np.int64).reshape(-1))

    def delete_rows_later(self, rows: np.ndarray) -> None:
        """Ask for the entities at these column rows to be deleted at the next flush (one array, no Python per row)."""
        self._delete_chunks.append(self.columns.entity[rows].astype(np.int64))

    def _fold_deletes(self) -> dict[int, None]:
        """The whole delete queue as one ordered dict (bulk requests folded in: a per-entity question needs it)."""
        if self._delete_chunks:
            for chunk in self._delete_chunks:
                self._delete_queue.update(dict.fromkeys(chunk.tolist()))
            self._delete_chunks.clear()
        return self._delete_queue

    def pending_delete(self, entity: int) -> bool:
        """Whether ``entity`` is queued for deletion."""
        return entity in self._fold_deletes()

    def pending_delete_ids(self) -> np.ndarray:
        """The ids of every entity queued for deletion, as an int64 array (each once, in the order they were queued)."""
        queue = self._delete_queue
        if not self._delete_chunks:
            return np.fromiter(queue, dtype=np.int64, count=len(queue))
        every = np.concatenate([np.fromiter(queue, dtype=np.int64, count=len(queue)), *self._delete_chunks])
        _, first = np.unique(every, return_index=True)
        return every[np.sort(first)]

    def flush(self) -> tuple[int, int]:
        """Apply queued deletes, then queued spawns (Pop's order). Returns (deleted, spawned).

        All of a step's deletes are compacted out of the columns at once (see
        :meth:`Columns.remove_many`: the rows after a flush depend only on
        which entities went), then each spawn request is appended in the
        order it was made, its ``then`` called right after it exists.
        """
        self.activate()
        deleted = 0
        if self._delete_queue or self._delete_chunks:
            singles = self._delete_queue
            # each entity once; the order deletes were asked in does not matter here
            parts = [np.fromiter(singles, dtype=np.int64, count=len(singles))] if singles else []
            parts.extend(self._delete_chunks)
            queued = sorted_unique(parts[0] if len(parts) == 1 else np.concatenate(parts))
            self._delete_queue.clear()
            self._delete_chunks.clear()
            live = queued[self._existing(queued)]
            self._delete_entities(live)
            deleted = len(live)
        spawned = 0
        queue, self._spawn_queue = self._spawn_queue, []
        for request in _merge_singles(queue):
            with paused_gc(request.count):
                entities = self._create(request.count, request.components, request.values)
            spawned += request.count
            if request.then is not None:
                request.then(int(entities[0]) if request.single else entities)
        return deleted, spawned

    def exists(self, entity: int) -> bool:
        """Whether ``entity`` is alive in this world."""
        self.activate()
        return esper.entity_exists(entity)

    def entities(self) -> list[int]:
        """All live entity ids, ascending (a sort of every entity: use :meth:`entity_count` for the number)."""
        self.activate()
        return sorted(esper.get_entities())

    def entity_count(self) -> int:
        """How many entities are alive (no per-entity work)."""
        self.activate()
        return esper_internals.entity_count()

    # -- handles --------------------------------------------------------------
    def _ref(self, entity: int) -> RowRef:
        self.row_of(entity)
        return RowRef(int(entity), self._row_table, self.columns)

    def body(self, entity: int) -> Body:
        """The Body handle of ``entity``."""
        return Body(self._ref(entity))

    def transform(self, entity: int) -> Transform:
        """The Transform handle of ``entity``."""
        return Transform(self._ref(entity))

    def velocity(self, entity: int) -> Velocity:
        """The Velocity handle of ``entity``."""
        return Velocity(self._ref(entity))

    def acceleration(self, entity: int) -> Acceleration:
        """The Acceleration handle of ``entity``."""
        return Acceleration(self._ref(entity))

    def lifetime(self, entity: int) -> Lifetime:
        """The Lifetime handle of ``entity``."""
        return Lifetime(self._ref(entity))

    def row_of(self, entity: int) -> int:
        """The current column row of ``entity`` (DeadEntityError if it has none)."""
        row = self._row_table.row(int(entity))
        if row < 0:
            raise v.DeadEntityError(f"entity {entity} has no body (deleted, or spawned without one)")
        return row

    def rows_of(self, entities: Any, *, missing: int | None = None) -> np.ndarray:
        """The column rows of several entities, as an intp array (one gather from the world's entity -> row table).

        An entity without a row (deleted, or spawned without a body) raises
        DeadEntityError naming it, unless ``missing`` is given: then its row
        is ``missing`` (e.g. -1).
        """
        ids = np.asarray(entities, dtype=np.int64).reshape(-1) if not isinstance(entities, np.ndarray) \
            else entities.astype(np.int64, copy=False).reshape(-1)
        rows = self._row_table.lookup(ids)
        absent = rows < 0
        if absent.any():
            if missing is None:
                raise v.DeadEntityError(f"entity {int(ids[absent][0])} has no body (deleted, or spawned without "
                                        f"one); {int(absent.sum())} of the {len(ids)} entities have none")
            rows[absent] = missing
        return rows

    # -- cached index arrays ----------------------------------------------------
    def ids_with(self, *component_types: type) -> np.ndarray:
        """The ids of every entity that has all of ``component_types`` (tags too), ascending int64.

        From a cache rebuilt only when the component index changes (an
        entity spawned or deleted, a component added or removed): between
        changes a call costs a dictionary look-up, so systems may ask every
        step. The array is read-only (copy it to change it).
        """
        self.activate()
        return self.kinds.ids_with(*component_types)

    def rows_with(self, *component_types: type) -> np.ndarray:
        """The column rows of every body that has all of ``component_types``, ascending intp (read-only).

        ``world.columns.pos[world.rows_with(Ball)]`` are the Balls' positions.
        Cached like :meth:`ids_with`; entities without a body are left out.
        Rows move when entities are deleted, so ask again after a flush
        rather than keeping the array.
        """
        self.activate()
        return self.kinds.rows_with(*component_types)

    def cached(self, key: Any, build: Callable[[], Any]) -> Any:
        """``build()``, kept under ``key`` until the component index changes (answers derived from the index).

        For a system's own derived lookups (e.g. "the listener components of
        each kind, in id order"): built again on the first call after an
        entity is spawned or deleted or a component added or removed.
        """
        self.activate()
        return self.kinds.cached(key, build)

    def has(self, component_type: type, entities: Any) -> np.ndarray:
        """Which of ``entities`` have ``component_type``, as a bool array (one gather from the cached index)."""
        self.activate()
        return self.kinds.has(component_type, entities)

    def component(self, entity: int, component_type: type) -> Any:
        """The ``component_type`` component of ``entity`` (KeyError naming both if absent)."""
        comp = self.try_component(entity, component_type)
        if comp is None:
            raise KeyError(f"entity {entity} has no {component_type.__name__} component")
        return comp

    def try_component(self, entity: int, component_type: type) -> Any | None:
        """The component, or None (a packed body's is read from its row without unpacking it)."""
        self.activate()
        row = self._packed.row_of(entity)
        if row >= 0:
            return self._packed.component(int(entity), row, component_type)
        return esper.try_component(entity, component_type)

    def query(self, *component_types: type) -> Iterator[tuple[int, Any]]:
        """The entities that have every one of ``component_types``, with those components.

        One type gives ``(entity, component)`` pairs, several give
        ``(entity, (component_a, component_b, ...))``::

            for entity, (arrow, _player) in world.query(Arrow, Player): ...

        Tags work too (``world.query(tag("Enemy"))``). It is a Python loop over
        matching entities (made once, then kept until the component index
        changes): fine for a few, slow for thousands; bulk systems use
        :meth:`rows_with` and the columns instead (``world.columns.pos[rows]``).
        Packed bodies are read where they are, not unpacked.
        """
        self.activate()
        if not component_types:
            return iter(())
        if not any(map(self._packed.count, component_types)):  # no packed body has them: esper's own (cached) query
            if len(component_types) == 1:
                return iter(esper.get_component(component_types[0]))
            return iter(esper.get_components(*component_types))
        return iter(self.kinds.cached(("query", component_types), lambda: self._query_now(component_types)))

    def _query_now(self, component_types: tuple[type, ...]) -> list[tuple[int, Any]]:
        """:meth:`query` over esper's own entities and the packed bodies, reading packed ones where they are."""
        table = esper._entities
        found: list[tuple[int, Any]] = []
        first = esper._components.get(component_types[0])
        for entity in real_members(first) if first is not None else ():
            comps = dict.__getitem__(table, entity)
            if all(t in comps for t in component_types):
                picked = tuple(comps[t] for t in component_types)
                found.append((entity, picked[0] if len(picked) == 1 else picked))
        packed = self._packed
        sig = self.columns.private(SIGNATURE)
        match = np.ones(len(sig), dtype=bool)
        for component_type in component_types:
            match &= packed.lut(component_type)[sig]
        rows = np.flatnonzero(match)
        entities = self.columns.entity[rows].tolist()
        for entity, row in zip(entities, rows.tolist(), strict=True):
            picked = tuple(packed.component(entity, row, t) for t in component_types)
            found.append((entity, picked[0] if len(picked) == 1 else picked))
        return found

    def first(self, component_type: type) -> int | None:
        """The lowest entity id that has ``component_type`` (e.g. the player), or None (from the cached index)."""
        found = self.ids_with(component_type)
        return int(found[0]) if len(found) else None

    def add_column(self, name: str, spec: ColumnSpec) -> None:
        """Add a hot column (for a concern's own per-body numbers)."""
        self.columns.add_column(name, spec)

    # -- internals ------------------------------------------------------------
    def _row_moved(self, entity: int, old_row: int, new_row: int) -> None:
        self._row_table.put(np.array([entity], dtype=np.int64), np.array([new_row]))

    def _members(self, component_type: type) -> np.ndarray:
        """The ids of the entities with ``component_type``: esper's index set and the packed bodies."""
        found = esper_internals.entities_with(component_type)
        real = np.fromiter(real_members(found), dtype=np.int64) if found else np.empty(0, np.int64)
        return np.concatenate([real, self._packed.ids(component_type)])

    def _members_fingerprint(self, component_type: type) -> frozenset[int] | None:
        """What :meth:`_members` reads for a type, where that is a few esper entities and no packed body, else None.

        The set of those ids: equal sets mean equal members, so the cached
        arrays of a rare kind (the targets, the player) outlive the spawns
        and deletes of other kinds.
        """
        found = esper_internals.entities_with(component_type)
        if found is None or set.__len__(found) > FINGERPRINT_MAX or self._packed.count(component_type):
            return None
        return frozenset(real_members(found))

    def _fresh_row_table(self) -> None:
        """A new, empty entity -> row table; handles made before read -1 from the old one (they are dead)."""
        self._row_table.clear()
        self._row_table = RowTable(self.columns.raw("pos").shape[0])
        self._packed.rows = self._row_table
        self.kinds.use_rows(self._row_table)

    def _index_rows(self) -> None:
        """Make the entity -> row table match the columns again (after the columns were replaced wholesale)."""
        self._fresh_row_table()
        self._row_table.put(self.columns.entity, np.arange(len(self.columns), dtype=np.int32))

    def _replace_entities(self, snapshot: dict[str, np.ndarray], components: list[tuple[int, list[Any]]]) -> None:
        """Make the world hold exactly these rows and entities (a save being loaded), in bulk.

        The columns become ``snapshot``; each body's components are packed
        at its row (as :meth:`spawn_many` packs them) and the other entities
        go to esper in one call. ``components`` pairs each entity id with
        its components; every id in ``snapshot["entity"]`` must be among them.
        """
        self.activate()
        self._spawn_queue.clear()
        self._delete_queue.clear()
        self._delete_chunks.clear()
        self.columns.clear()
        esper.clear_database()
        self.columns.restore(snapshot)
        self._index_rows()
        self._packed.install()
        by_id = dict(components)
        bodies = self.columns.entity.copy()
        body_comps = list(map(by_id.pop, bodies.tolist()))
        if len(bodies):
            self._packed.pack(bodies, np.arange(len(bodies), dtype=np.intp), body_comps, min_group=PACK_MIN)
        others = sorted(by_id.items(), key=_first)
        esper_internals.add_entities([e for e, _ in others], [c for _, c in others])

    def _existing(self, entities: np.ndarray) -> np.ndarray:
        """Which of ``entities`` exist (like ``esper.entity_exists``), packed bodies decided in bulk."""
        rows = self._row_table.lookup(entities)
        has_row = rows >= 0
        packed = np.zeros(len(entities), dtype=bool)
        packed[has_row] = self.columns.private(SIGNATURE)[rows[has_row]] >= 0
        if esper._dead_entities:
            packed &= ~np.isin(entities, np.fromiter(esper._dead_entities, dtype=np.int64))
        rest = np.flatnonzero(~packed)
        if len(rest):  # entities without a body, or unpacked ones: esper's own look-up, bounded by them
            exists = esper.entity_exists
            packed[rest] = np.fromiter(map(exists, entities[rest].tolist()), dtype=bool, count=len(rest))
        return packed

    def _components_of_all(self) -> list[tuple[int, tuple[Any, ...]]]:
        """Every live entity's components (handles left out), by ascending id, without unpacking any body.

        For reading values only (save files, digests): bodies that share a
        template (see :mod:`popecs.ecs.shared`) give the template itself.
        """
        self.activate()
        table = esper._entities
        handles = set(HANDLE_TYPES)
        found = [(e, tuple(c for t, c in dict.items(comps) if t not in handles)) for e, comps in dict.items(table)]
        sig = self.columns.private(SIGNATURE)
        rows = np.flatnonzero(sig >= 0)
        comps = map(_values_of, self.columns.private(COMPONENTS)[rows].tolist())  # templates read, not copied
        found.extend(zip(self.columns.entity[rows].tolist(), map(_distinct, comps), strict=True))
        found.sort(key=_first)
        return found

    def _create(self, count: int, component_lists: ComponentLists, values: dict[str, Any] | None) -> np.ndarray:
        """Make ``count`` entities with these components and (unless ``values`` is None) rows."""
        self.activate()
        start = esper_internals.next_entity_id()
        entities = np.arange(start, start + count, dtype=np.int64)
        if values is None:
            if isinstance(component_lists, SharedComponents):
                component_lists = [component_lists.own() for _ in range(count)]
            esper_internals.create_entities(component_lists)
            return entities
        rows = self.columns.append_many(entities, values)
        self._row_table.put(entities, rows)
        if self.batch is not None:  # a batch of worlds: each new row's id within its own world
            self.batch.created(rows)
        self._packed.install()
        # no esper objects per body (see popecs.ecs.packed); a handful spawned alone stay ordinary esper entities
        self._packed.pack(entities, rows, component_lists, min_group=PACK_MIN)
        esper_internals.set_next_entity_id(start + count)
        return entities

    def _delete_entities(self, entities: np.ndarray) -> None:
        """Delete these live entities at once: their rows compacted away (their handles dead), esper told in bulk."""
        rows = self._row_table.lookup(entities)
        with_row = rows >= 0
        body_rows = rows[with_row]
        signature = self.columns.private(SIGNATURE)[body_rows]
        self._packed.forget(signature)
        unpacked = np.ones(len(entities), dtype=bool)
        unpacked[np.flatnonzero(with_row)[signature >= 0]] = False
        if len(body_rows):
            moved, new_rows = self.columns.remove_many(body_rows)
            self._row_table.drop(entities[with_row])
            self._row_table.put(moved, new_rows)
        esper_internals.delete_entities(entities[unpacked].tolist())  # bounded by the entities esper holds itself
        esper.clear_cache()

    def _bulk_values(self, count: int, spec: BodySpec | None, positions: Any, velocities: Any,
                     columns: dict[str, Any] | None) -> dict[str, Any] | None:
        """The column values of ``count`` new rows (one value, or one per row), all validated."""
        if spec is None:
            if positions is not None or velocities is not None or columns:
                raise v.ComponentValueError("positions, velocities and columns need a body spec")
            return None
        values = spec.row_values(self.force_bits)
        self._check_extra(spec.extra)
        if positions is not None:
            values["pos"] = values["prev_pos"] = _vec2_rows("positions", positions, count)
        if velocities is not None:
            values["vel"] = _vec2_rows("velocities", velocities, count)
        for name, value in (columns or {}).items():
            if not self.columns.has_column(name) or name == "entity":
                raise v.ComponentValueError(
                    f"columns names unknown column {name!r}; known: {', '.join(self.columns.names)}")
            col_spec = self.columns.spec(name)
            arr = np.asarray(value)
            want = (count, *col_spec.shape)
            if arr.shape != want:
                raise v.ComponentValueError(f"columns[{name!r}] must have shape {want}, got {arr.shape}")
            if arr.dtype.kind == "f" and name not in _MAY_BE_INF and not np.isfinite(arr).all():
                raise v.ComponentValueError(
                    f"columns[{name!r}] must be finite; row {_first_bad(np.isfinite(arr))} is not")
            check = _COLUMN_CHECKS.get(name)
            if check is not None:
                ok, expected = check(arr)
                if not ok.all():
                    row = _first_bad(ok)
                    raise v.ComponentValueError(f"columns[{name!r}] must be {expected}; row {row} is {arr[row]!r}")
            values[name] = arr
        if columns and "radius" in columns and "mass" not in columns and spec.mass is None:
            r = values["radius"]
            values["mass"] = float(spec.density) * r * r * r
            if not (np.isfinite(values["mass"]) & (values["mass"] > 0)).all():
                raise v.ComponentValueError("mass = density * radius**3 is not finite and positive for every row; "
                                            "give smaller radii or a mass")
        return values

    @staticmethod
    def _as_spec(body: BodySpec | dict[str, Any] | None) -> BodySpec | None:
        if body is None or isinstance(body, BodySpec):
            return body
        if isinstance(body, dict):
            try:
                return BodySpec(**body)
            except TypeError as exc:
                raise v.ComponentValueError(f"bad body fields: {exc}") from None
        raise TypeError(f"body must be a BodySpec or a dict, got {type(body).__name__}")

    def _check_extra(self, values: dict[str, Any]) -> None:
        for key, value in values.items():
            if not self.columns.has_column(key):
                raise v.ComponentValueError(
                    f"body.extra names unknown column {key!r}; known: {', '.join(self.columns.names)}")
            arr = np.asarray(value)
            if arr.dtype.kind == "f" and not np.isfinite(arr).all():
                raise v.ComponentValueError(f"body.{key} must be finite, got {value!r}")
