"""The few places popecs reaches inside esper 3's module state, kept in one module.

esper 3 keeps each world in module globals and has no public API for
choosing entity ids (save files must restore them exactly) or for reading
which entities have a component as a set (the collision system pre-filters
rule events with it). These helpers do both on the *current* esper world;
tests pin the behaviour, and pyproject pins esper below version 4.
"""
from __future__ import annotations

import itertools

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
