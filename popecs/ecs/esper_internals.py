"""The few places popecs reaches inside esper 3's module state, kept in one module.

esper 3 keeps each world in module globals and has no public API for
choosing entity ids (save files must restore them exactly) or for reading
which entities have a component as a set (the collision system pre-filters
rule events with it), nor for creating or deleting many entities at once.
These helpers do that on the *current* esper world;
tests pin the behaviour, and pyproject pins esper below version 4.
"""
from __future__ import annotations

import itertools
from typing import Any, Iterable, Sequence

import esper


def next_entity_id() -> int:
    """The id esper will give the next created entity (without using it up)."""
    k = next(esper._entity_count)
    esper._entity_count = itertools.count(k)
    return k


def set_next_entity_id(entity: int) -> None:
    """Make esper's next created entity get id ``entity``."""
    esper._entity_count = itertools.count(int(entity))


def entities_with(component_type: type) -> "set[int] | None":
    """The ids of the entities that have ``component_type`` (a live view: don't modify), or None if unknown."""
    index = getattr(esper, "_components", None)
    if not isinstance(index, dict):
        return None
    return index.get(component_type, set())


def create_entities(component_lists: "Sequence[Sequence[Any]]") -> range:
    """Create one entity per list of components on the current esper world, at once; returns their ids.

    The same as calling ``esper.create_entity(*components)`` for each list in
    turn (same ids, same component tables), but the component index is
    updated once per component type instead of once per component, and
    esper's query caches are cleared once.
    """
    start = next_entity_id()
    ids = range(start, start + len(component_lists))
    set_next_entity_id(start + len(component_lists))
    entities = esper._entities
    by_type: dict[type, list[int]] = {}
    for entity, comps in zip(ids, component_lists):
        table = {type(c): c for c in comps}
        entities[entity] = table
        for component_type in table:
            members = by_type.get(component_type)
            if members is None:
                by_type[component_type] = [entity]
            else:
                members.append(entity)
    index = esper._components
    for component_type, members in by_type.items():
        index.setdefault(component_type, set()).update(members)
    esper.clear_cache()
    return ids


def add_components(entities: "Sequence[int]", components: "Sequence[Any]") -> None:
    """Give ``entities[i]`` the component ``components[i]`` (all of one type), at once."""
    if not len(entities):
        return
    component_type = type(components[0])
    table = esper._entities
    for entity, comp in zip(entities, components):
        table[entity][component_type] = comp
    esper._components.setdefault(component_type, set()).update(entities)
    esper.clear_cache()


def delete_entities(entities: "Iterable[int]") -> None:
    """Delete these existing entities from the current esper world at once (``immediate=True`` semantics)."""
    table = esper._entities
    by_type: dict[type, list[int]] = {}
    for entity in entities:
        for component_type in table.pop(entity):
            members = by_type.get(component_type)
            if members is None:
                by_type[component_type] = [entity]
            else:
                members.append(entity)
    index = esper._components
    for component_type, members in by_type.items():
        comp_set = index[component_type]
        comp_set.difference_update(members)
        if not comp_set:
            del index[component_type]
    esper.clear_cache()


def entity_count() -> int:
    """How many entities the current esper world holds (dead-but-not-yet-cleared ones excluded)."""
    return len(esper._entities) - len(esper._dead_entities & esper._entities.keys())
