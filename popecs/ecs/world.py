"""The World: one game's esper world, its body columns, forces, border, clock, seed and deferred lifecycle.

Pop's cBiota applied adds and deletes as deferred service requests once a
step (deletes first); so does the World: systems and rule handlers call
:meth:`World.spawn_later` / :meth:`World.delete_later`, and the lifecycle
system calls :meth:`World.flush` at its fixed point of the step. Setup code
may use the immediate :meth:`World.spawn` / :meth:`World.delete`.

esper 3 keeps its world in module globals; every World has its own esper
world name and :meth:`World.activate` switches to it, so two games (or two
tests) never see each other's entities.
"""
from __future__ import annotations

import itertools
from typing import TYPE_CHECKING, Any
from collections.abc import Iterator

import esper
import numpy as np

from popecs.ecs import validate as v
from popecs.ecs.body import BodySpec
from popecs.ecs.columns import Columns, ColumnSpec
from popecs.ecs.handles import HANDLE_TYPES, Acceleration, Body, Lifetime, RowRef, Transform, Velocity
from popecs.ecs.border import Border, WorldShape

if TYPE_CHECKING:
    from popecs.physics.forces import Force

_world_ids = itertools.count(1)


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
        self.rng = np.random.default_rng(self.seed)
        self.time = 0.0
        self.step_count = 0
        self.forces: dict[str, Force] = {}
        self.resources: dict[str, Any] = {}
        self._refs: dict[int, RowRef] = {}
        self._spawn_queue: list[tuple[tuple[Any, ...], BodySpec | None, Any]] = []
        self._delete_queue: dict[int, None] = {}
        self._state_hooks: dict[str, tuple[Any, Any]] = {}
        self.activate()
        esper.clear_database()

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
        for ref in self._refs.values():
            ref.row = -1
        self._refs.clear()
        self._spawn_queue.clear()
        self._delete_queue.clear()
        self.columns.clear()
        esper.clear_database()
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
        self.forces[name] = force
        return len(self.forces) - 1

    @property
    def force_bits(self) -> dict[str, int]:
        """Force name -> its bit index in the ``forces`` column."""
        return {name: i for i, name in enumerate(self.forces)}

    # -- entities -------------------------------------------------------------
    def spawn(self, *components: Any, body: BodySpec | dict[str, Any] | None = None) -> int:
        """Create an entity now with ``components`` and, if ``body`` is given, a row of hot state."""
        spec = self._as_spec(body)
        values = None
        if spec is not None:
            values = spec.row_values(self.force_bits)
            self._check_extra(spec.extra)
        self.activate()
        entity = esper.create_entity(*components)
        if values is not None:
            row = self.columns.append(entity, values)
            ref = RowRef(entity, row, self.columns)
            self._refs[entity] = ref
            for handle_type in HANDLE_TYPES:
                esper.add_component(entity, handle_type(ref))
        return entity

    def spawn_later(self, *components: Any, body: BodySpec | dict[str, Any] | None = None, then: Any = None) -> None:
        """Ask for an entity to be created at the next flush. ``then(entity)`` runs after it exists.

        The body is validated now, so a bad request fails where it was made.
        """
        spec = self._as_spec(body)
        if spec is not None:
            spec.row_values(self.force_bits)
            self._check_extra(spec.extra)
        self._spawn_queue.append((components, spec, then))

    def delete(self, entity: int) -> None:
        """Delete an entity now (its handles go dead; the last row moves into its place)."""
        self.activate()
        if not esper.entity_exists(entity):
            raise KeyError(f"entity {entity} does not exist")
        ref = self._refs.pop(entity, None)
        if ref is not None:
            row = ref.row
            ref.row = -1
            self.columns.remove(row)
        esper.delete_entity(entity, immediate=True)
        self._delete_queue.pop(entity, None)

    def delete_later(self, entity: int) -> None:
        """Ask for ``entity`` to be deleted at the next flush (asking twice is harmless)."""
        self._delete_queue[int(entity)] = None

    def delete_rows_later(self, rows: np.ndarray) -> None:
        """Ask for the entities at these column rows to be deleted at the next flush."""
        for e in self.columns.entity[rows].tolist():
            self._delete_queue[e] = None

    def pending_delete(self, entity: int) -> bool:
        """Whether ``entity`` is queued for deletion."""
        return entity in self._delete_queue

    def flush(self) -> tuple[int, int]:
        """Apply queued deletes, then queued spawns (Pop's order). Returns (deleted, spawned)."""
        self.activate()
        deleted = 0
        while self._delete_queue:
            entity = next(iter(self._delete_queue))
            del self._delete_queue[entity]
            if esper.entity_exists(entity):
                self.delete(entity)
                deleted += 1
        spawned = 0
        queue, self._spawn_queue = self._spawn_queue, []
        for components, spec, then in queue:
            entity = self.spawn(*components, body=spec)
            spawned += 1
            if then is not None:
                then(entity)
        return deleted, spawned

    def exists(self, entity: int) -> bool:
        """Whether ``entity`` is alive in this world."""
        self.activate()
        return esper.entity_exists(entity)

    def entities(self) -> list[int]:
        """All live entity ids, ascending."""
        self.activate()
        return sorted(esper.get_entities())

    # -- handles --------------------------------------------------------------
    def _ref(self, entity: int) -> RowRef:
        ref = self._refs.get(entity)
        if ref is None:
            raise v.DeadEntityError(f"entity {entity} has no body (deleted, or spawned without one)")
        return ref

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
        """The current column row of ``entity``."""
        return self._ref(entity).live_row()

    def rows_of(self, entities: Any) -> np.ndarray:
        """Rows of several entities, as an index array."""
        return np.fromiter((self._ref(int(e)).live_row() for e in entities), dtype=np.intp)

    def component(self, entity: int, component_type: type) -> Any:
        """The ``component_type`` component of ``entity`` (KeyError naming both if absent)."""
        self.activate()
        comp = esper.try_component(entity, component_type)
        if comp is None:
            raise KeyError(f"entity {entity} has no {component_type.__name__} component")
        return comp

    def try_component(self, entity: int, component_type: type) -> Any | None:
        """The component, or None."""
        self.activate()
        return esper.try_component(entity, component_type)

    def query(self, *component_types: type) -> Iterator[tuple[int, Any]]:
        """The entities that have every one of ``component_types``, with those components.

        One type gives ``(entity, component)`` pairs, several give
        ``(entity, (component_a, component_b, ...))``::

            for entity, (arrow, _player) in world.query(Arrow, Player): ...

        Tags work too (``world.query(tag("Enemy"))``). It is a Python loop over
        matching entities: fine for a few, slow for thousands; bulk systems use
        the columns instead (``world.columns.pos[rows]``).
        """
        self.activate()
        if len(component_types) == 1:
            return iter(esper.get_component(component_types[0]))
        return iter(esper.get_components(*component_types))

    def first(self, component_type: type) -> int | None:
        """The lowest entity id that has ``component_type`` (e.g. the player), or None."""
        self.activate()
        found = [e for e, _ in esper.get_component(component_type)]
        return min(found) if found else None

    def add_column(self, name: str, spec: ColumnSpec) -> None:
        """Add a hot column (for a concern's own per-body numbers)."""
        self.columns.add_column(name, spec)

    # -- internals ------------------------------------------------------------
    def _row_moved(self, entity: int, old_row: int, new_row: int) -> None:
        self._refs[entity].row = new_row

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
            if key not in self.columns.names:
                raise v.ComponentValueError(
                    f"body.extra names unknown column {key!r}; known: {', '.join(self.columns.names)}")
            arr = np.asarray(value)
            if arr.dtype.kind == "f" and not np.isfinite(arr).all():
                raise v.ComponentValueError(f"body.{key} must be finite, got {value!r}")
