"""Packed bodies: no per-entity esper objects at spawn or delete, and every esper / World API answers as before."""
from __future__ import annotations

import dataclasses

import esper
import numpy as np
import pytest

from popecs.ecs import Body, BodySpec, DeadEntityError, Health, Name, Transform, Velocity, World, tag
from popecs.ecs.handles import HANDLE_TYPES
from popecs.ecs.persist import dumps, loads, state_digest
from popecs.ecs.world import PACK_MIN

Ball = tag("Ball")
Mark = tag("Mark")


@pytest.fixture()
def world():
    w = World(seed=5)
    yield w
    w.close()


def _bulk(world: World, n: int = 30) -> np.ndarray:
    pos = np.column_stack([np.arange(n, dtype=float), np.zeros(n)])
    return world.spawn_many(n, lambda: (Name("b"), Ball(), Health(value=2)), body=BodySpec(), positions=pos)


def _reference(n: int = 30) -> dict:
    """What esper held for the same entities before bodies were packed: built by esper.create_entity."""
    esper.switch_world("packed-reference")
    esper.clear_database()
    for _ in range(n):
        esper.create_entity(Name("b"), Ball(), Health(value=2), *(t(None) for t in HANDLE_TYPES))
    ref = {
        "entities": sorted(esper.get_entities()),
        "balls": sorted(e for e, _ in esper.get_component(Ball)),
        "bodies": sorted(e for e, _ in esper.get_component(Body)),
        "pairs": sorted(e for e, _ in esper.get_components(Ball, Transform)),
        "types": [type(c).__name__ for c in esper.components_for_entity(1)],
    }
    esper.switch_world("default")
    esper.delete_world("packed-reference")
    return ref


def test_a_packed_kind_spawned_a_few_at_a_time_stays_packed(world):
    """A spawner's few balls a step join their packed kind: no esper table per ball however small the batch."""
    _bulk(world, 100)
    world.activate()
    assert dict.__len__(esper._entities) == 0
    for step in range(5):
        world.spawn_many_later(3, lambda: (Name("b"), Ball(), Health(value=2)), body=BodySpec())
        world.spawn_later(Name("b"), Ball(), Health(value=2), body=BodySpec())
        world.delete_rows_later(np.array([step]))
        world.flush()
    assert dict.__len__(esper._entities) == 0  # every one packed
    assert world.entity_count() == 100 + 5 * 4 - 5
    assert len(world.ids_with(Ball)) == 115 and len(list(world.query(Health))) == 115
    lone = world.spawn(Mark(), body=BodySpec())  # a kind nobody packed: an ordinary esper entity
    world.activate()
    assert dict.__len__(esper._entities) == 1 and esper.has_component(lone, Mark)


def test_a_packed_bodys_handles_compare_equal_however_they_are_looked_up(world):
    """Handles are made on demand for packed bodies: two look-ups compare and hash alike, other entities' do not."""
    ids = _bulk(world, 20)
    world.activate()
    e = int(ids[3])
    a, b = esper.component_for_entity(e, Transform), esper.component_for_entity(e, Transform)
    assert a == b and hash(a) == hash(b) and len({a, b}) == 1
    from_query = dict(world.query(Ball, Transform))[e][1]
    assert from_query == a
    assert a != esper.component_for_entity(int(ids[4]), Transform)
    assert a != esper.component_for_entity(e, Velocity)  # another kind of handle onto the same entity
    esper.add_component(e, Mark())  # unpacks the body: its handle still compares equal to the earlier ones
    assert esper.component_for_entity(e, Transform) == a


def test_spawned_bodies_hold_no_per_entity_esper_objects(world):
    ids = _bulk(world, 1000)
    world.activate()
    assert dict.__len__(esper._entities) == 0  # no table per body ...
    assert set.__len__(esper._components[Ball]) == 0  # ... and no id in a real index set
    assert len(esper._entities) == 1000 and len(esper._components[Ball]) == 1000
    world.delete_rows_later(np.arange(0, 1000, 2))
    world.spawn_many_later(100, lambda: (Name("c"), Ball()), body=BodySpec())
    world.flush()
    assert dict.__len__(esper._entities) == 0 and world.entity_count() == 600
    assert world.ids_with(Ball).tolist() == [*ids[1::2].tolist(), *range(1001, 1101)]


def test_esper_answers_as_it_did_with_one_table_per_body(world):
    ref = _reference()
    ids = _bulk(world)
    world.activate()
    assert sorted(esper.get_entities()) == ref["entities"] == ids.tolist()
    assert sorted(e for e, _ in esper.get_component(Ball)) == ref["balls"]
    assert sorted(e for e, _ in esper.get_component(Body)) == ref["bodies"]
    assert sorted(e for e, _ in esper.get_components(Ball, Transform)) == ref["pairs"]
    assert [type(c).__name__ for c in esper.components_for_entity(1)] == ref["types"]
    e = int(ids[3])
    assert esper.entity_exists(e) and esper.has_component(e, Velocity) and esper.has_component(e, Ball)
    assert not esper.has_component(e, Mark) and esper.try_component(e, Mark) is None
    assert esper.component_for_entity(e, Transform).position == (3.0, 0.0)
    esper.component_for_entity(e, Velocity).x = 2.5  # a handle made on demand writes the row
    assert world.columns.vel[world.row_of(e), 0] == 2.5
    assert world.component(e, Health).value == 2 and world.component(e, Health) is esper.component_for_entity(e, Health)
    assert dict.__len__(esper._entities) == 0  # reading never unpacked anything
    assert sorted(e for e, _ in world.query(Ball, Body)) == ids.tolist()


def test_changing_a_packed_entity_through_esper_unpacks_it_for_good(world):
    ids = _bulk(world)
    world.activate()
    a, b, c = (int(ids[k]) for k in (2, 5, 9))
    esper.add_component(a, Mark())
    health = esper.remove_component(b, Health)
    esper.component_for_entity(c, Name).value = "renamed"  # a component's own field: stays packed
    assert dict.__len__(esper._entities) == 2
    assert esper.has_component(a, Mark) and world.ids_with(Mark).tolist() == [a]
    assert health.value == 2 and not esper.has_component(b, Health)
    assert b not in world.ids_with(Health).tolist() and len(world.ids_with(Health)) == len(ids) - 1
    assert world.component(c, Name).value == "renamed"
    assert sorted(e for e, _ in esper.get_component(Ball)) == ids.tolist()
    assert [type(x).__name__ for x in esper.components_for_entity(a)][-1] == "Mark"
    world.delete_many_later([a, b, int(ids[0])])  # unpacked and packed ones in one flush
    world.flush()
    assert not any(map(esper.entity_exists, (a, b, int(ids[0]))))
    assert len(world.ids_with(Ball)) == len(ids) - 3 and dict.__len__(esper._entities) == 0
    assert Mark not in esper._components  # like esper: an emptied index set goes
    world.delete_many_later(world.ids_with(Ball))
    world.flush()
    assert Ball not in esper._components and Health not in esper._components and Body not in esper._components
    assert world.entity_count() == 0 and list(esper.get_component(Name)) == []


def test_handles_follow_rows_and_die_with_their_entity_or_a_reset(world):
    ids = _bulk(world)
    handles = {int(e): world.body(e) for e in ids}
    world.delete_rows_later(np.array([0, 1, 2, 28]))
    world.flush()
    for e, h in handles.items():
        if world.exists(e):
            assert h.row == world.row_of(e) and h.position == tuple(world.columns.pos[h.row])
        else:
            assert not h.alive
            with pytest.raises(DeadEntityError):
                _ = h.radius
    world.reset()
    fresh = _bulk(world)  # the same ids again: the old handles stay dead
    assert fresh.tolist() == ids.tolist() and not any(h.alive for h in handles.values())


def test_save_and_load_of_packed_and_unpacked_entities(world):
    ids = _bulk(world, 50)
    world.spawn(Name("no body"))
    world.activate()
    esper.add_component(int(ids[7]), Mark())  # one unpacked body
    data, digest = dumps(world), state_digest(world)
    other = World(name="packed-load")
    try:
        loads(other, data)
        assert state_digest(other) == digest
        other.activate()
        assert other.ids_with(Mark).tolist() == [int(ids[7])]
        assert sorted(other.entities()) == sorted(world.entities())
        other.activate()
        # the body-less entity and the one body with a Mark (its own kind: too few to pack); the rest packed
        assert dict.__len__(esper._entities) == 2 and int(ids[7]) in dict.keys(esper._entities)
        for name, column in world.columns.snapshot().items():
            np.testing.assert_array_equal(other.columns.snapshot()[name], column)
    finally:
        other.close()


def test_a_few_bodies_spawned_alone_are_ordinary_esper_entities(world):
    player = world.spawn(Name("me"), Health(), body=BodySpec(position=(1, 2)))
    _bulk(world, PACK_MIN)
    world.activate()
    assert list(dict.keys(esper._entities)) == [player]  # the lone one is esper's; the group of PACK_MIN packed
    assert type(esper._components[Ball]) is not set and type(esper._components[Health]) is not set
    table = dict.__getitem__(esper._entities, player)
    assert [type(c).__name__ for c in table.values()] == ["Name", "Health", *(t.__name__ for t in HANDLE_TYPES)]
    assert esper.component_for_entity(player, Transform).position == (1.0, 2.0)
    assert world.first(Name) == player and world.rows_of([player]).tolist() == [0]
    world.delete_rows_later(np.array([0, 3]))
    world.flush()
    assert not esper.entity_exists(player) and world.entity_count() == PACK_MIN - 1
    assert not table[Body].alive


def test_spawn_many_with_mixed_component_types_per_entity(world):
    kinds = [(Name("a"),), (Name("b"), Ball()), (), (Ball(), Name("c"), Ball())] * PACK_MIN
    ids = world.spawn_many(len(kinds), [list(k) for k in kinds], body=BodySpec())
    world.activate()
    assert world.ids_with(Ball).tolist() == [int(e) for k, e in enumerate(ids) if k % 4 in (1, 3)]
    assert world.ids_with(Name).tolist() == [int(e) for k, e in enumerate(ids) if k % 4 != 2]
    assert dict.__len__(esper._entities) == 0
    assert [type(c).__name__ for c in esper.components_for_entity(int(ids[3]))][:2] == ["Ball", "Name"]
    assert esper.component_for_entity(int(ids[3]), Ball) is kinds[3][2]  # the last of a type wins, as in esper
    assert dataclasses.asdict(world.component(int(ids[1]), Name)) == {"value": "b"}


def test_world_query_reads_packed_bodies_where_they_are(world, monkeypatch):
    ids = _bulk(world, 40)
    loner = world.spawn(Health(value=7), Mark(), body=BodySpec(position=(5, 5)))  # an ordinary esper entity
    world.activate()
    esper.add_component(int(ids[3]), Mark())  # and one unpacked body
    expected = {e: h for e, h in esper.get_component(Health)}
    expected_pairs = sorted(e for e, _ in esper.get_components(Mark, Health))
    monkeypatch.setattr(type(world._packed), "view", lambda *a: (_ for _ in ()).throw(AssertionError("unpacked")))
    got = dict(world.query(Health))
    assert got.keys() == expected.keys() and all(got[e] is expected[e] for e in got)
    assert sorted(e for e, _ in world.query(Mark, Health)) == expected_pairs == sorted([int(ids[3]), loner])
    bodies = dict(world.query(Ball, Body))
    assert sorted(bodies) == sorted(int(e) for e in ids)
    assert all(b.row == world.row_of(e) for e, (_, b) in bodies.items())
    first = world.query(Health)
    assert list(world.query(Health)) == list(first)  # cached until the index changes
    world.delete_many_later(ids[:5])
    world.flush()
    assert sorted(e for e, _ in world.query(Health)) == sorted([*ids[5:].tolist(), loner])
