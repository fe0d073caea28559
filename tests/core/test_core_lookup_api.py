"""World.ids_with / first / rows_of / cached as the game systems use them: cached, rebuilt on index changes."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.ecs import Player, World
from popecs.ecs.components import tag

Red = tag("Red")
Big = tag("Big")


def test_ids_rows_and_first_follow_spawns_deletes_and_added_components():
    world = World()
    try:
        ids = [world.spawn(Red(), body=dict(position=(float(k), 0.0))) for k in range(6)]
        world.spawn(Red())  # no body
        assert world.ids_with(Red).tolist() == [*ids, ids[-1] + 1]
        assert world.first(Player) is None
        rows = world.rows_of(world.ids_with(Red), missing=-1)
        assert rows[-1] == -1 and (world.columns.entity[rows[:-1]] == ids).all()
        world.delete(ids[1])
        rows = world.rows_of(world.ids_with(Red), missing=-1)
        assert world.ids_with(Red).tolist() == [ids[0], *ids[2:], ids[-1] + 1]
        assert (world.columns.entity[rows[:-1]] == world.ids_with(Red)[:-1]).all()
        world.activate()
        import esper
        esper.add_component(ids[3], Big())
        esper.add_component(ids[4], Player())
        assert world.ids_with(Red, Big).tolist() == [ids[3]]
        assert world.first(Player) == ids[4]
    finally:
        world.close()


def test_answers_are_cached_until_the_index_changes(monkeypatch):
    world = World()
    try:
        world.spawn_many(50, lambda: (Red(),), body={})
        first = world.ids_with(Red)
        assert world.ids_with(Red) is first  # no rebuild
        with pytest.raises(ValueError):
            first[0] = 1  # read-only
        built = []
        assert world.cached("k", lambda: built.append(1) or "v") == "v"
        assert world.cached("k", lambda: built.append(1) or "w") == "v"
        world.spawn(Red())
        assert world.ids_with(Red) is not first and len(world.ids_with(Red)) == 51
        assert world.cached("k", lambda: built.append(1) or "w") == "w"
        assert built == [1, 1]
    finally:
        world.close()


def test_two_worlds_keep_their_own_answers():
    a, b = World(), World()
    try:
        a.spawn_many(3, lambda: (Red(),))
        b.spawn_many(5, lambda: (Red(),))
        assert len(a.ids_with(Red)) == 3 and len(b.ids_with(Red)) == 5
        assert len(a.ids_with(Red)) == 3
        assert np.array_equal(a.rows_of(a.ids_with(Red), missing=-1), [-1, -1, -1])
    finally:
        a.close()
        b.close()
