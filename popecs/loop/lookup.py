"""Cached index arrays for the systems of popecs' own concerns: which entities (and body rows) have a component.

A system that finds its entities every step asks::

    ids = ids_with(world, Hopper)          # ascending ids of the entities with a Hopper
    rows = rows_of(world, ids)             # their body rows (-1: no body)

instead of looping over ``world.query(...)``. Where the world keeps its own
cached index (``World.ids_with`` / ``World.rows_of``), these ask it; otherwise
they keep one here, per world: an array per component type, built from
esper's component index and kept until that index changes (an entity
created or deleted, a component added or removed; see
:func:`popecs.ecs.esper_internals.component_index_token`). Between changes
an answer costs a dictionary look-up; a rebuild costs one pass over the
holders of that type only, never over every entity.
"""
from __future__ import annotations

import weakref
from typing import Any

import esper
import numpy as np

from popecs.ecs import esper_internals


class _Cache:
    """One world's arrays, dropped whenever the component index changes."""

    def __init__(self) -> None:
        self.token: object | None = None
        self.ids: dict[tuple[type, ...], np.ndarray] = {}
        self.derived: dict[Any, Any] = {}

    def check(self) -> bool:
        token = esper_internals.component_index_token()
        if token is None or token is not self.token:
            self.ids, self.derived, self.token = {}, {}, token
        return token is not None


_CACHES: weakref.WeakKeyDictionary[Any, _Cache] = weakref.WeakKeyDictionary()


def _cache(world: Any) -> _Cache:
    cache = _CACHES.get(world)
    if cache is None:
        cache = _CACHES[world] = _Cache()
    return cache


def _holders(component_type: type) -> np.ndarray:
    members = esper_internals.entities_with(component_type)
    if members is None:  # an esper without the index popecs reads: ask esper itself
        members = {e for e, _ in esper.get_component(component_type)}
    return np.sort(np.fromiter(members, dtype=np.int64, count=len(members)))


def ids_with(world: Any, *component_types: type) -> np.ndarray:
    """Ascending ids (int64, read-only) of the entities that have every one of ``component_types``."""
    if not component_types:
        raise TypeError("ids_with needs at least one component type")
    own = getattr(world, "ids_with", None)
    if own is not None:
        found: np.ndarray = own(*component_types)
        return found
    world.activate()
    cache = _cache(world)
    cacheable = cache.check()
    key = tuple(component_types)
    ids = cache.ids.get(key)
    if ids is None:
        ids = _holders(key[0])
        for other in key[1:]:  # one set look-up per holder of the first type (bounded by them)
            ids = ids[np.isin(ids, _holders(other))]
        ids.flags.writeable = False
        if cacheable:
            cache.ids[key] = ids
    return ids


def first_with(world: Any, component_type: type) -> int | None:
    """The lowest id that has ``component_type`` (e.g. the player), or None."""
    ids = ids_with(world, component_type)
    return int(ids[0]) if len(ids) else None


def rows_of(world: Any, entities: np.ndarray) -> np.ndarray:
    """The body rows (intp) of ``entities``, -1 for an entity without a body (deleted, or never given one)."""
    ids = np.asarray(entities, dtype=np.int64).reshape(-1)
    try:
        rows: np.ndarray = world.rows_of(ids, missing=-1)
        return rows
    except TypeError:  # a World without ``missing``: one handle look-up per entity asked about
        refs = world._refs
        return np.fromiter((refs[e].row if e in refs else -1 for e in ids.tolist()), dtype=np.intp, count=len(ids))


def cached(world: Any, key: Any, build: Any) -> Any:
    """``build()``, kept for ``world`` under ``key`` until the component index changes (then built again)."""
    cache = _cache(world)
    world.activate()
    cacheable = cache.check()
    if key in cache.derived:
        return cache.derived[key]
    value = build()
    if cacheable:
        cache.derived[key] = value
    return value
