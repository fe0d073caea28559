"""The few places popecs reaches inside esper 3's module state, kept in one module.

esper 3 keeps each world in module globals and has no public API for
choosing entity ids (save files must restore them exactly) or for reading
which entities have a component as a set (the collision system pre-filters
rule events with it), nor for creating or deleting many entities at once.
These helpers do that on the *current* esper world;
tests pin the behaviour, and pyproject pins esper below version 4.
"""
from __future__ import annotations

import functools
import itertools
from collections.abc import Callable, Sequence
from typing import Any

import esper


def next_entity_id() -> int:
    """The id esper will give the next created entity (without using it up)."""
    k = next(esper._entity_count)
    esper._entity_count = itertools.count(k)
    return k


def set_next_entity_id(entity: int) -> None:
    """Make esper's next created entity get id ``entity``."""
    esper._entity_count = itertools.count(int(entity))


def entities_with(component_type: type) -> set[int] | None:
    """The ids of the entities that have ``component_type`` (a live view: don't modify), or None if unknown."""
    index = getattr(esper, "_components", None)
    if not isinstance(index, dict):
        return None
    found: set[int] = index.get(component_type, set())
    return found


#: the key under which :func:`component_index_token` keeps its token (no component type equals it)
_INDEX_TOKEN_KEY = ("popecs", "component-index-token")


def component_index_token() -> object | None:
    """An object that stays the same while the current esper world's component index does (None if unknown).

    esper empties its query cache whenever a component is added or removed
    or an entity created or deleted; the token lives in that cache, so a new
    token means "rebuild what you derived from the index" (the collision
    system's sorted entity arrays per kind).
    """
    cache = getattr(esper, "_get_component_cache", None)
    if not isinstance(cache, dict) or not hasattr(esper, "_cache_dirty") or not hasattr(esper, "_clear_cache_now"):
        return None
    if esper._cache_dirty:
        esper._clear_cache_now()  # what esper's next query would do anyway
    token = cache.get(_INDEX_TOKEN_KEY)
    if token is None:
        token = cache[_INDEX_TOKEN_KEY] = object()
    return token


def create_entities(component_lists: Sequence[Sequence[Any]]) -> range:
    """Create one entity per list of components on the current esper world, at once; returns their ids.

    The same as calling ``esper.create_entity(*components)`` for each list in
    turn (same ids, same component tables), but entities with the same
    component types are indexed together, one set update per type and
    group, and esper's query caches are cleared once.
    """
    start = next_entity_id()
    ids = range(start, start + len(component_lists))
    set_next_entity_id(start + len(component_lists))
    tables = [dict(zip(map(type, comps), comps, strict=False)) for comps in component_lists]
    esper._entities.update(zip(ids, tables, strict=False))
    groups: dict[tuple[type, ...], list[int]] = {}
    for entity, kinds in zip(ids, map(tuple, tables), strict=False):  # one dict look-up per entity, whatever it holds
        members = groups.get(kinds)
        if members is None:
            groups[kinds] = [entity]
        else:
            members.append(entity)
    index = esper._components
    for kinds, members in groups.items():
        for component_type in kinds:
            comp_set = index.get(component_type)
            if comp_set is None:
                index[component_type] = set(members)
            else:
                comp_set.update(members)
    esper.clear_cache()
    return ids


def add_entities(ids: Sequence[int], component_lists: Sequence[Sequence[Any]]) -> None:
    """Create entities with exactly these ids (none may exist yet) on the current esper world, at once.

    What a loaded save needs: the same tables and index sets as
    ``set_next_entity_id(e); esper.create_entity(*components)`` for each pair
    in turn, with one set update per component type. The next created
    entity's id is left alone (the caller sets it).
    """
    tables = [dict(zip(map(type, comps), comps, strict=False)) for comps in component_lists]
    dict.update(esper._entities, zip(ids, tables, strict=True))
    members: dict[type, list[int]] = {}
    for entity, table in zip(ids, tables, strict=True):
        for component_type in table:
            members.setdefault(component_type, []).append(entity)
    index = esper._components
    for component_type, found in members.items():
        comp_set = index.get(component_type)
        if comp_set is None:
            index[component_type] = set(found)
        else:
            set.update(comp_set, found)
    esper.clear_cache()


def delete_entities(entities: Sequence[int]) -> None:
    """Delete these existing entities from the current esper world at once (``immediate=True`` semantics)."""
    if not len(entities):
        return
    kinds: set[type] = set().union(*map(functools.partial(dict.pop, esper._entities), entities))
    index = esper._components
    for component_type in kinds:
        comp_set = index[component_type]
        comp_set.difference_update(entities)
        if not comp_set:
            del index[component_type]
    esper.clear_cache()


def existing() -> Callable[[int], bool]:
    """A test ``f(entity)``: whether it exists on the current esper world (like ``esper.entity_exists``)."""
    if esper._dead_entities:
        return esper.entity_exists
    return esper._entities.__contains__


def entity_count() -> int:
    """How many entities the current esper world holds (dead-but-not-yet-cleared ones excluded)."""
    table = esper._entities
    dead = esper._dead_entities
    return len(table) - (sum(1 for e in dead if e in table) if dead else 0)
