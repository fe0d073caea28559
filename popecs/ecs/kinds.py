"""Cached index arrays: which entities (and which body rows) have a component type, as numpy arrays.

A system that works on "every Ball" asks the world once a step::

    rows = world.rows_with(Ball)          # ascending column rows of the bodies that are Balls
    world.columns.vel[rows] *= 0.99

instead of looping over ``world.query(Ball)``. The answers come from a
:class:`KindIndex` the world keeps: one array per component type, built on
first use and kept until the component index changes (an entity created or
deleted, a component added or removed -- any of esper's own calls or the
world's bulk ones), then built again on the next question. Between changes
an answer costs a dictionary look-up. The entity -> row table behind
:meth:`KindIndex.rows_of` is kept up to date by the world itself (every
spawn, delete and row move writes it), so it is never rebuilt.

The arrays handed out are read-only views of the cache: copy one before
changing it.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from popecs.ecs import esper_internals

#: which entities have one component type, as an iterable of ids (the world's, or esper's sets by default)
MemberSource = Callable[[type], Iterable[int]]
#: a cheap, exact summary of everything :data:`MemberSource` reads for one type (equal summaries: equal
#: members), or None where there is none cheap enough (then that type's arrays are rebuilt after a change)
MemberFingerprint = Callable[[type], Any]


def _frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


class RowTable:
    """Entity id -> its row in the columns (-1: no row), one int32 slot per entity id ever given out.

    The world writes it on every spawn, delete and row move (bulk, a few
    numpy calls per flush), so rows of any entities are one gather. Memory:
    4 bytes per entity id issued since the world was made or reset.
    """

    def __init__(self, size: int = 1024) -> None:
        self.table = np.full(max(16, int(size)), -1, dtype=np.int32)

    def _fit(self, top: int) -> None:
        if top >= len(self.table):
            bigger = np.full(max(top + 1, 2 * len(self.table)), -1, dtype=np.int32)
            bigger[: len(self.table)] = self.table
            self.table = bigger

    def put(self, entities: np.ndarray, rows: np.ndarray) -> None:
        """Record that ``entities[k]`` now lives at ``rows[k]``."""
        if len(entities):
            self._fit(int(entities.max()))
            self.table[entities] = rows

    def drop(self, entities: np.ndarray) -> None:
        """Record that these entities have no row any more."""
        entities = entities[(entities >= 0) & (entities < len(self.table))]
        self.table[entities] = -1

    def lookup(self, entities: np.ndarray) -> np.ndarray:
        """The rows of ``entities`` (intp), -1 for an entity with no row (or an id never given out)."""
        entities = np.asarray(entities, dtype=np.int64).reshape(-1)
        inside = (entities >= 0) & (entities < len(self.table))
        rows = np.full(len(entities), -1, dtype=np.intp)
        rows[inside] = self.table[entities[inside]]
        return rows

    def row(self, entity: int) -> int:
        """The row of one entity, -1 if it has none."""
        return int(self.table[entity]) if 0 <= entity < len(self.table) else -1

    def clear(self) -> None:
        """Forget every row (a world reset)."""
        self.table[:] = -1


class KindIndex:
    """Per component type, cached arrays of the entities (and body rows) that have it.

    ``members(T)`` lists the ids of the entities with ``T`` (the world's own
    source: esper's index plus the bodies kept packed in columns); the
    arrays built from it are dropped whenever the component index changes
    (see :func:`popecs.ecs.esper_internals.component_index_token`) and built
    again on the next question -- except a type whose ``fingerprint`` (a
    small, exact summary of its members, such as the set of a few target
    ids) is the same as when its arrays were built: its id and membership
    arrays stay (a step that spawns and deletes shots leaves the Health and
    Target answers alone). Body rows are always looked up again, since rows
    move. ``rows`` is the world's
    :class:`RowTable` and ``body_count()`` the number of rows. Memory per
    type asked about: the id and row arrays, and (for :meth:`has`) one byte
    per entity id.
    """

    def __init__(self, members: MemberSource | None = None, rows: RowTable | None = None,
                 body_count: Callable[[], int] | None = None,
                 fingerprint: MemberFingerprint | None = None) -> None:
        self._members = members or _esper_members
        self._fingerprint = fingerprint
        self._prints: dict[type, Any] = {}  # type -> its fingerprint when its cached arrays were built
        self._row_table = rows
        self._body_count = body_count
        self._token: object | None = None
        self._ids: dict[tuple[type, ...], np.ndarray] = {}
        self._body_rows: dict[tuple[type, ...], np.ndarray] = {}
        self._member: dict[type, np.ndarray] = {}
        self._other: dict[Any, Any] = {}
        self.builds = 0  # how many arrays were built (tests check that answers are cached)

    def use_rows(self, rows: RowTable) -> None:
        """Answer :meth:`rows_of` from this table from now on (the world made a fresh one) and drop the cache."""
        self._row_table = rows
        self._token = None
        self._prints = {}

    def _check(self) -> bool:
        """Drop the cache if the component index changed since it was built; whether answers may be cached.

        Types whose fingerprint is unchanged keep their id and membership
        arrays (and keys made only of such types theirs).
        """
        token = esper_internals.component_index_token()
        if token is None or token is not self._token:
            kept = self._unchanged() if token is not None and self._token is not None else set()
            self._ids = {key: ids for key, ids in self._ids.items() if kept.issuperset(key)} if kept else {}
            self._member = {t: m for t, m in self._member.items() if t in kept} if kept else {}
            self._prints = {t: p for t, p in self._prints.items() if t in kept} if kept else {}
            self._body_rows, self._other, self._token = {}, {}, token
        return token is not None

    def _unchanged(self) -> set[type]:
        """The fingerprinted types whose members are the same as when their arrays were built."""
        fingerprint = self._fingerprint
        if fingerprint is None or not self._prints:
            return set()
        return {t for t, was in self._prints.items() if was == fingerprint(t)}

    def cached(self, key: Any, build: Callable[[], Any]) -> Any:
        """``build()``, kept under ``key`` until the component index changes (for answers derived from it)."""
        cacheable = self._check()
        found = self._other.get(key)
        if found is None:
            found = build()
            if cacheable:
                self._other[key] = found
        return found

    # -- ids --------------------------------------------------------------------
    def ids_with(self, *component_types: type) -> np.ndarray:
        """The ids of the entities that have every one of ``component_types``, ascending (int64, read-only)."""
        if not component_types:
            raise TypeError("ids_with needs at least one component type")
        key = tuple(component_types)
        cacheable = self._check()
        found = self._ids.get(key)
        if found is None:
            self.builds += 1
            if len(key) == 1 and self._fingerprint is not None and cacheable:
                summary = self._fingerprint(key[0])  # what this build reads (none: rebuilt after any change)
                if summary is not None:
                    self._prints[key[0]] = summary
            first = self._members(key[0])
            ids = np.sort(first if isinstance(first, np.ndarray) else np.fromiter(first, dtype=np.int64),
                          kind="stable")
            for other in key[1:]:
                ids = ids[self.has(other, ids)]
            found = _frozen(ids)
            if cacheable:
                self._ids[key] = found
        return found

    def member(self, component_type: type) -> np.ndarray:
        """``member[e]``: whether entity ``e`` has ``component_type`` (the last slot is False: for larger ids)."""
        cacheable = self._check()
        found = self._member.get(component_type)
        if found is None:
            ids = self.ids_with(component_type)
            found = np.zeros(int(ids[-1]) + 2 if len(ids) else 1, dtype=bool)
            found[ids] = True
            found = _frozen(found)
            if cacheable:
                self._member[component_type] = found
        return found

    def has(self, component_type: type, entities: Any) -> np.ndarray:
        """Which of ``entities`` have ``component_type`` (a bool array; ids never given out: False)."""
        entities = np.asarray(entities, dtype=np.int64).reshape(-1)
        member = self.member(component_type)
        inside = np.clip(entities, 0, len(member) - 1)
        found: np.ndarray = member[inside]
        return found

    # -- rows -------------------------------------------------------------------
    def rows_with(self, *component_types: type) -> np.ndarray:
        """The column rows of the bodies that have every one of ``component_types``, ascending (intp, read-only).

        Entities with the types but no body are left out.
        """
        key = tuple(component_types)
        cacheable = self._check()
        found = self._body_rows.get(key)
        if found is None:
            rows = self.rows_of(self.ids_with(*key))
            found = _frozen(np.sort(rows[rows >= 0]))
            if cacheable:
                self._body_rows[key] = found
        return found

    def every_body(self, component_type: type) -> bool:
        """Whether every body (every row) has ``component_type`` (then a body's membership needs no look-up)."""
        if self._body_count is None:
            return False
        return len(self.rows_with(component_type)) == self._body_count()

    def rows_of(self, entities: Any) -> np.ndarray:
        """The rows of ``entities`` (intp), -1 for one with no row."""
        if self._row_table is None:
            raise TypeError("this KindIndex has no row table (make it with the world's rows)")
        return self._row_table.lookup(np.asarray(entities, dtype=np.int64))


def _esper_members(component_type: type) -> Iterable[int]:
    found = esper_internals.entities_with(component_type)
    return found if found is not None else ()
