"""popecs.loop.lookup: cached index arrays of the entities (and rows) with a component, rebuilt on index changes."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.ecs import Player, World
from popecs.ecs.components import tag
from popecs.loop import lookup

Red = tag("Red")
Big = tag("Big")


def test_ids_rows_and_first_follow_spawns_deletes_and_added_components():
    world = World()
    try:
        ids = [world.spawn(Red(), body=dict(position=(float(k), 0.0))) for k in range(6)]
        world.spawn(Red())  # no body
        assert lookup.ids_with(world, Red).tolist() == [*ids, ids[-1] + 1]
        assert lookup.first_with(world, Player) is None
        rows = lookup.rows_of(world, lookup.ids_with(world, Red))
        assert rows[-1] == -1 and (world.columns.entity[rows[:-1]] == ids).all()
        world.delete(ids[1])
        rows = lookup.rows_of(world, lookup.ids_with(world, Red))
        assert lookup.ids_with(world, Red).tolist() == [ids[0], *ids[2:], ids[-1] + 1]
        assert (world.columns.entity[rows[:-1]] == lookup.ids_with(world, Red)[:-1]).all()
        world.activate()
        import esper
        esper.add_component(ids[3], Big())
        esper.add_component(ids[4], Player())
        assert lookup.ids_with(world, Red, Big).tolist() == [ids[3]]
        assert lookup.first_with(world, Player) == ids[4]
    finally:
        world.close()


def test_answers_are_cached_until_the_index_changes(monkeypatch):
    world = World()
    try:
        world.spawn_many(50, lambda: (Red(),), body={})
        first = lookup.ids_with(world, Red)
        assert lookup.ids_with(world, Red) is first  # no rebuild
        with pytest.raises(ValueError):
            first[0] = 1  # read-only
        built = []
        assert lookup.cached(world, "k", lambda: built.append(1) or "v") == "v"
        assert lookup.cached(world, "k", lambda: built.append(1) or "w") == "v"
        world.spawn(Red())
        assert lookup.ids_with(world, Red) is not first and len(lookup.ids_with(world, Red)) == 51
        assert lookup.cached(world, "k", lambda: built.append(1) or "w") == "w"
        assert built == [1, 1]
    finally:
        world.close()


def test_two_worlds_keep_their_own_answers():
    a, b = World(), World()
    try:
        a.spawn_many(3, lambda: (Red(),))
        b.spawn_many(5, lambda: (Red(),))
        assert len(lookup.ids_with(a, Red)) == 3 and len(lookup.ids_with(b, Red)) == 5
        assert len(lookup.ids_with(a, Red)) == 3
        assert np.array_equal(lookup.rows_of(a, lookup.ids_with(a, Red)), [-1, -1, -1])
    finally:
        a.close()
        b.close()
