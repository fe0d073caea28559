"""Packed bodies: the esper components of body entities kept in columns until per-entity code asks for them.

Why. A body entity used to cost about ten Python objects in esper (a dict
of components, five row handles, their shared row reference, a place in
seven index sets), made at spawn and taken apart at delete, one entity at a
time: at 100k bodies one flush of 1,000 deletes and 1,000 spawns spent
~15 ms there, all of it Python, while the columns' side took a few numpy
calls. Now a body's components are *packed*: the tuple it was spawned with
sits in a private object column beside its row, and a small int column
says which combination of component types (a *signature*) it has. A flush
moves those two columns like any other (numpy), so spawning and deleting
bodies costs no per-entity Python beyond making the components themselves;
and alike bodies of one spawn do not even keep those: their rows share one
:class:`~popecs.ecs.shared.SharedComponents` template, and a row gets its
own tuple of copies when its components are first read (see
:mod:`popecs.ecs.shared`).

What still works. esper's module state is the world's: its entity table
(``esper._entities``) is an :class:`EntityTable` and the index set of every
type a packed body has is a :class:`TypeSet`, both of which count packed
bodies in. So ``esper.get_component(Ball)``, ``world.query(Ball, Body)``,
``esper.component_for_entity(e, Velocity)``, ``esper.entity_exists(e)``,
``esper.get_entities()`` and the rest answer exactly as before: reading an
entity's table gives a :class:`PackedTable`, a dict of its components whose
row handles (``Transform``, ``Velocity``, ...) are made on first access.
The first *change* through esper (``add_component``, ``remove_component``,
writing into the table) unpacks the entity for good: its table becomes an
ordinary entry of esper's and its ids join the real index sets, which is
what every entity was before. Bulk readers (:meth:`World.ids_with`, the
collision system) never unpack: they read the signature column.

Bodies spawned (or loaded) in groups of fewer than
:data:`popecs.ecs.world.PACK_MIN` sharing their component types are made
ordinary esper entities at once (see :meth:`PackedBodies.pack`).

Limits. ``set(esper._components[T])`` and other C-level set operations on a
:class:`TypeSet` see only its unpacked members (iterate it, or use
``world.ids_with(T)``); the world's own code never relies on them.
"""
from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, Any

import esper
import numpy as np

from popecs.ecs import esper_internals
from popecs.ecs.handles import HANDLE_TYPES, RowRef
from popecs.ecs.shared import SharedComponents

if TYPE_CHECKING:
    from popecs.ecs.columns import Columns
    from popecs.ecs.kinds import RowTable

#: the private column holding each packed row's component tuple, or the :class:`SharedComponents` template the
#: row shares until it is read (None: the entity is unpacked)
COMPONENTS = "packed_components"
#: the private column holding each packed row's signature id (-1: unpacked)
SIGNATURE = "packed_signature"
_HANDLES = frozenset(HANDLE_TYPES)


class PackedBodies:
    """The packed state of one world's bodies: signatures, their counts and the pack / unpack operations."""

    def __init__(self, columns: Columns, rows: RowTable) -> None:
        self.columns = columns
        self.rows = rows
        columns.add_private(COMPONENTS, object, None)
        columns.add_private(SIGNATURE, np.int32, -1)
        self.signatures: list[tuple[type, ...]] = []      # id -> distinct component types (handles not included)
        self._ids: dict[tuple[type, ...], int] = {}        # raw per-entity type tuple -> id
        self.counts = np.zeros(0, dtype=np.int64)          # id -> how many packed rows have it
        self._luts: dict[type, np.ndarray] = {}            # type -> bool per id (+ a False slot for -1)
        self.entities: EntityTable | None = None

    # -- esper's state ------------------------------------------------------------------
    def install(self) -> None:
        """Make the current esper world's entity table an :class:`EntityTable` over these bodies."""
        table = esper._entities
        if not (isinstance(table, EntityTable) and table.packed is self):
            new = EntityTable(self)
            dict.update(new, table)
            esper._entities = new
            table = new
        self.entities = table

    def _index_set(self, component_type: type) -> TypeSet:
        index = esper._components
        found = index.get(component_type)
        if type(found) is not TypeSet or found.packed is not self:
            new = TypeSet(self, component_type)
            if found is not None:
                set.update(new, set.__iter__(found))
            index[component_type] = new
            found = new
        return found

    # -- signatures ---------------------------------------------------------------------
    def signature_ids(self, type_tuples: Sequence[tuple[type, ...]]) -> np.ndarray:
        """The signature id of each entity's tuple of component types (new signatures registered)."""
        ids = self._ids
        for key in set(type_tuples).difference(ids):
            distinct = tuple(dict.fromkeys(key))
            try:
                ids[key] = self.signatures.index(distinct)
            except ValueError:
                ids[key] = len(self.signatures)
                self.signatures.append(distinct)
                self._luts.clear()
        if len(self.counts) < len(self.signatures):
            self.counts = np.concatenate([self.counts, np.zeros(len(self.signatures) - len(self.counts), np.int64)])
        return np.fromiter(map(ids.__getitem__, type_tuples), dtype=np.int32, count=len(type_tuples))

    def _signatures_of(self, tuples: np.ndarray) -> np.ndarray:
        """The signature id of each component tuple; when all have the first one's types, found in bulk."""
        n = len(tuples)
        if n == 0:
            return np.zeros(0, dtype=np.int32)
        first = _types_of(tuples[0])
        width = len(first)
        if all(map(width.__eq__, map(len, tuples))):
            flat = list(map(type, itertools.chain.from_iterable(tuples)))
            if flat == list(first) * n:  # a C-level list compare (types by identity)
                return np.full(n, self.signature_ids([first])[0], dtype=np.int32)
        return self.signature_ids(list(map(_types_of, tuples)))

    def lut(self, component_type: type) -> np.ndarray:
        """Per signature id, whether it includes ``component_type``; one more False slot (for id -1)."""
        found = self._luts.get(component_type)
        if found is None:
            found = np.zeros(len(self.signatures) + 1, dtype=bool)
            if component_type in _HANDLES:
                found[:-1] = True
            else:
                for k, types in enumerate(self.signatures):
                    found[k] = component_type in types
            self._luts[component_type] = found
        return found

    # -- pack, count, delete ------------------------------------------------------------
    def pack(self, entities: np.ndarray, rows: np.ndarray,
             component_lists: Sequence[Sequence[Any]] | SharedComponents, *, min_group: int = 1) -> None:
        """Keep these new body entities' components packed at their rows (``rows`` ascending, one per entity).

        Entities whose combination of component types fewer than
        ``min_group`` bodies share, counting the ones already packed (a lone
        player, a few hoops), are made
        ordinary esper entities instead, with their row handles in their
        tables: packing buys nothing for a handful, and a rare kind kept in
        esper's own index set is found without looking at every row.
        A :class:`SharedComponents` template stands for every entity's
        components: each row refers to it until it is read.
        """
        if isinstance(component_lists, SharedComponents):
            self._pack_shared(entities, rows, component_lists, min_group)
            return
        n = len(entities)
        tuples = np.fromiter(map(tuple, component_lists), dtype=object, count=n)
        sig = self._signatures_of(tuples)
        if n:
            used = np.bincount(sig, minlength=len(self.counts))
            # a kind already packed stays packed, however few come at once (a spawner's ball a step)
            packed = (self.counts[sig] + used[sig]) >= min_group
            if not packed.all():
                loose = np.flatnonzero(~packed)
                self._add_unpacked(entities[loose].tolist(), tuples[loose].tolist())
                entities, rows, tuples, sig = entities[packed], rows[packed], tuples[packed], sig[packed]
                used = np.bincount(sig, minlength=len(self.counts))
            if len(rows) and int(rows[-1]) - int(rows[0]) + 1 == len(rows):  # the usual case: one run of rows
                start, stop = int(rows[0]), int(rows[-1]) + 1
                self.columns.raw_private(COMPONENTS)[start:stop] = tuples
                self.columns.raw_private(SIGNATURE)[start:stop] = sig
            elif len(rows):
                self.columns.raw_private(COMPONENTS)[rows] = tuples
                self.columns.raw_private(SIGNATURE)[rows] = sig
            self.counts += used
            for k in np.flatnonzero(used).tolist():
                for component_type in (*self.signatures[k], *HANDLE_TYPES):
                    self._index_set(component_type)
        esper.clear_cache()

    def _pack_shared(self, entities: np.ndarray, rows: np.ndarray, template: SharedComponents,
                     min_group: int) -> None:
        """:meth:`pack` for entities that all share one template: one signature, one fill per private column."""
        n = len(entities)
        if n:
            sig = int(self.signature_ids([template.types])[0])
            if self.counts[sig] + n < min_group:
                self._add_unpacked(entities.tolist(), [template.own() for _ in range(n)])
            else:
                start, stop = int(rows[0]), int(rows[-1]) + 1
                where: Any = slice(start, stop) if stop - start == n else rows
                self.columns.raw_private(COMPONENTS)[where] = template
                self.columns.raw_private(SIGNATURE)[where] = sig
                self.counts[sig] += n
                for component_type in (*self.signatures[sig], *HANDLE_TYPES):
                    self._index_set(component_type)
        esper.clear_cache()

    def _add_unpacked(self, entities: list[int], component_lists: list[tuple[Any, ...]]) -> None:
        """Make these body entities ordinary esper entities: their components, then their five row handles."""
        lists = []
        for entity, comps in zip(entities, component_lists, strict=True):
            ref = RowRef(entity, self.rows, self.columns)
            lists.append((*comps, *(handle_type(ref) for handle_type in HANDLE_TYPES)))
        esper_internals.add_entities(entities, lists)

    def forget(self, signatures: np.ndarray) -> None:
        """Packed rows with these signature ids are being deleted: count them out.

        Like esper's own deletes, an index set left empty goes from esper's index.
        """
        packed = signatures[signatures >= 0]
        if len(packed):
            gone = np.bincount(packed, minlength=len(self.counts))
            self.counts -= gone
            emptied = np.flatnonzero((gone > 0) & (self.counts == 0))
            if len(emptied):
                index = esper._components
                for k in emptied.tolist():
                    for component_type in (*self.signatures[k], *HANDLE_TYPES):
                        found = index.get(component_type)
                        if type(found) is TypeSet and not len(found):
                            del index[component_type]

    def clear(self) -> None:
        """No body is packed any more (the rows are gone or their entities were cleared from esper)."""
        self.columns.private(SIGNATURE)[:] = -1
        self.columns.private(COMPONENTS)[:] = None
        self.counts[:] = 0

    def count(self, component_type: type) -> int:
        """How many packed bodies have ``component_type``."""
        return int(self.counts[self.lut(component_type)[:-1]].sum())

    def row_of(self, entity: Any) -> int:
        """The row of a packed body, else -1."""
        if not isinstance(entity, (int, np.integer)):
            return -1
        row = self.rows.row(int(entity))
        if row < 0 or self.columns.private(SIGNATURE)[row] < 0:
            return -1
        return row

    def ids(self, component_type: type | None = None) -> np.ndarray:
        """The ids of the packed bodies (with ``component_type``, if given), in row order."""
        if component_type is not None and not self.count(component_type):
            return np.empty(0, dtype=np.int64)  # no packed body has it: no scan of the rows
        sig = self.columns.private(SIGNATURE)
        mask = sig >= 0 if component_type is None else self.lut(component_type)[sig]
        return self.columns.entity[mask]

    def has(self, entity: Any, component_type: type) -> bool:
        """Whether ``entity`` is packed and has ``component_type``."""
        row = self.row_of(entity)
        return row >= 0 and bool(self.lut(component_type)[self.columns.private(SIGNATURE)[row]])

    # -- one entity -----------------------------------------------------------------------
    def components(self, row: int) -> tuple[Any, ...]:
        """The component tuple packed at ``row`` (a row sharing a template gets its own copies first)."""
        column = self.columns.raw_private(COMPONENTS)
        found = column[row]
        if type(found) is SharedComponents:
            found = column[row] = found.own()
        own: tuple[Any, ...] = found
        return own

    def component(self, entity: int, row: int, component_type: type) -> Any | None:
        """The packed entity's ``component_type`` component (a fresh handle for a handle type), or None."""
        if component_type in _HANDLES:
            return component_type(RowRef(entity, self.rows, self.columns))
        column = self.columns.raw_private(COMPONENTS)
        entry = column[row]
        if type(entry) is SharedComponents:
            if component_type not in entry.types:
                return None  # asking for a type the body lacks gives it no copies
            entry = column[row] = entry.own()
        found = None
        for comp in entry:
            if type(comp) is component_type:
                found = comp  # the last one of a type wins, as in esper's tables
        return found

    def view(self, entity: int, row: int) -> PackedTable:
        """A :class:`PackedTable` of the packed entity at ``row`` (reading it does not unpack)."""
        comps = self.components(row)
        return PackedTable(self, entity, zip(map(type, comps), comps, strict=True))

    def unpack(self, entity: int, table: PackedTable | None = None) -> dict[type, Any]:
        """Make a packed entity an ordinary esper entity (its table in esper's, its id in the index sets)."""
        row = self.row_of(entity)
        assert self.entities is not None
        if row < 0:
            found: dict[type, Any] = dict.__getitem__(self.entities, entity)
            return found
        sig = int(self.columns.private(SIGNATURE)[row])
        if table is None:
            table = self.view(entity, row)
        table.materialize()
        table.committed = True
        dict.__setitem__(self.entities, entity, table)
        self.columns.private(SIGNATURE)[row] = -1
        self.columns.private(COMPONENTS)[row] = None
        self.counts[sig] -= 1
        index = esper._components
        for component_type in table:
            comp_set = index.get(component_type)
            if comp_set is None:
                comp_set = index[component_type] = set()
            set.add(comp_set, entity)
        esper.clear_cache()
        return table


def _types_of(comps: tuple[Any, ...]) -> tuple[type, ...]:
    return tuple(map(type, comps))


class PackedTable(dict):  # type: ignore[type-arg]
    """One packed entity's esper table: its components, with its row handles made on first access.

    Reading (``table[T]``, ``T in table``, iterating) leaves the entity
    packed; changing the table (setting, deleting, popping, updating)
    unpacks the entity first, so the change lands in its real esper table.
    """

    __slots__ = ("packed", "entity", "committed")

    def __init__(self, packed: PackedBodies, entity: int, items: Iterable[tuple[type, Any]]) -> None:
        super().__init__(items)
        self.packed = packed
        self.entity = entity
        self.committed = False

    def __missing__(self, key: Any) -> Any:
        if key in _HANDLES:
            ref = RowRef(self.entity, self.packed.rows, self.packed.columns)
            handle = key(ref)
            dict.__setitem__(self, key, handle)
            return handle
        raise KeyError(key)

    def __contains__(self, key: object) -> bool:
        return dict.__contains__(self, key) or key in _HANDLES

    def get(self, key: Any, default: Any = None) -> Any:
        return self[key] if key in self else default  # noqa: SIM401 (self.get is this method)

    def materialize(self) -> None:
        """Make every row handle now, after the other components (the order esper's table had)."""
        if self.committed:
            return
        ref = RowRef(self.entity, self.packed.rows, self.packed.columns)
        made = {t: dict.pop(self, t, None) for t in HANDLE_TYPES}
        for handle_type in HANDLE_TYPES:
            dict.__setitem__(self, handle_type, made[handle_type] or handle_type(ref))

    def _real(self) -> dict[type, Any]:
        if self.committed:
            return self
        return self.packed.unpack(self.entity, self)

    def __iter__(self) -> Iterator[Any]:
        self.materialize()
        return dict.__iter__(self)

    def __len__(self) -> int:
        self.materialize()
        return dict.__len__(self)

    def keys(self) -> Any:
        self.materialize()
        return dict.keys(self)

    def values(self) -> Any:
        self.materialize()
        return dict.values(self)

    def items(self) -> Any:
        self.materialize()
        return dict.items(self)

    def copy(self) -> dict[type, Any]:
        self.materialize()
        return dict(dict.items(self))

    def __eq__(self, other: object) -> bool:
        self.materialize()
        return dict.__eq__(self, other)

    __hash__ = None

    def __setitem__(self, key: Any, value: Any) -> None:
        real = self._real()
        dict.__setitem__(real, key, value)

    def __delitem__(self, key: Any) -> None:
        real = self._real()
        dict.__delitem__(real, key)

    def pop(self, key: Any, *default: Any) -> Any:
        real = self._real()
        return dict.pop(real, key, *default)

    def popitem(self) -> tuple[Any, Any]:
        return dict.popitem(self._real())

    def setdefault(self, key: Any, default: Any = None) -> Any:
        return dict.setdefault(self._real(), key, default)

    def update(self, *args: Any, **kwargs: Any) -> None:
        dict.update(self._real(), *args, **kwargs)

    def clear(self) -> None:
        dict.clear(self._real())

    def __repr__(self) -> str:
        self.materialize()
        return dict.__repr__(self)


class EntityTable(dict):  # type: ignore[type-arg]
    """esper's entity table for a world with packed bodies: its own entries plus the packed ones.

    ``table[e]`` of a packed body is a :class:`PackedTable`; ``e in table``,
    ``len``, iteration and ``keys`` count packed bodies in; ``values`` /
    ``items`` (every table at once) unpack them all first.
    """

    __slots__ = ("packed",)

    def __init__(self, packed: PackedBodies) -> None:
        super().__init__()
        self.packed = packed

    def __missing__(self, entity: Any) -> Any:
        row = self.packed.row_of(entity)
        if row < 0:
            raise KeyError(entity)
        return self.packed.view(int(entity), row)

    def __contains__(self, entity: object) -> bool:
        return dict.__contains__(self, entity) or self.packed.row_of(entity) >= 0

    def get(self, entity: Any, default: Any = None) -> Any:
        found = dict.get(self, entity, _ABSENT)
        if found is not _ABSENT:
            return found
        row = self.packed.row_of(entity)
        return default if row < 0 else self.packed.view(int(entity), row)

    def __iter__(self) -> Iterator[Any]:
        return itertools.chain(dict.__iter__(self), self.packed.ids().tolist())

    def keys(self) -> Any:
        return [*dict.keys(self), *self.packed.ids().tolist()]

    def __len__(self) -> int:
        return dict.__len__(self) + int(self.packed.counts.sum())

    def _unpack_all(self) -> None:
        for entity in self.packed.ids().tolist():
            self.packed.unpack(entity)

    def values(self) -> Any:
        self._unpack_all()
        return dict.values(self)

    def items(self) -> Any:
        self._unpack_all()
        return dict.items(self)

    def pop(self, entity: Any, *default: Any) -> Any:
        if self.packed.row_of(entity) >= 0:
            self.packed.unpack(int(entity))
        return dict.pop(self, entity, *default)

    def __delitem__(self, entity: Any) -> None:
        if self.packed.row_of(entity) >= 0:
            self.packed.unpack(int(entity))
        dict.__delitem__(self, entity)

    def clear(self) -> None:
        dict.clear(self)
        self.packed.clear()

    def __repr__(self) -> str:
        return f"EntityTable({dict.__len__(self)} entities + {int(self.packed.counts.sum())} packed bodies)"


_ABSENT = object()


class TypeSet(set):  # type: ignore[type-arg]
    """esper's index set of one component type, counting in the packed bodies that have it.

    ``len``, ``in``, iteration and ``==`` see every member; adding or
    discarding a packed body unpacks it first (esper changes the table
    next). C-level set operations (``set(s)``, ``s | t``) see only the
    unpacked members.
    """

    __slots__ = ("packed", "component_type")

    def __init__(self, packed: PackedBodies, component_type: type) -> None:
        super().__init__()
        self.packed = packed
        self.component_type = component_type

    def __iter__(self) -> Iterator[Any]:
        return itertools.chain(set.__iter__(self), self.packed.ids(self.component_type).tolist())

    def __len__(self) -> int:
        return set.__len__(self) + self.packed.count(self.component_type)

    def __contains__(self, entity: object) -> bool:
        return set.__contains__(self, entity) or self.packed.has(entity, self.component_type)

    def _unpacked(self, entity: Any) -> None:
        if self.packed.row_of(entity) >= 0:
            self.packed.unpack(int(entity))

    def add(self, entity: Any) -> None:
        self._unpacked(entity)
        set.add(self, entity)

    def discard(self, entity: Any) -> None:
        self._unpacked(entity)
        set.discard(self, entity)

    def remove(self, entity: Any) -> None:
        self._unpacked(entity)
        set.remove(self, entity)

    def members(self) -> set[Any]:
        """Every member, as a plain set."""
        return set(iter(self))

    def copy(self) -> set[Any]:
        return self.members()

    def __eq__(self, other: object) -> bool:
        if isinstance(other, (set, frozenset)):
            return self.members() == (other.members() if isinstance(other, TypeSet) else other)
        return NotImplemented

    __hash__ = None

    def __repr__(self) -> str:
        name, packed = self.component_type.__name__, self.packed.count(self.component_type)
        return f"TypeSet({name}: {set.__len__(self)} + {packed} packed)"


def real_members(found: Iterable[int]) -> Iterable[int]:
    """The unpacked members of an index set (all of a plain set's)."""
    return set.__iter__(found) if isinstance(found, TypeSet) else found


MemberArrays = Callable[[type], np.ndarray]
