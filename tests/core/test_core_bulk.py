"""Bulk spawn and delete: each bulk path against its one-entity version, and the flush's row order."""
from __future__ import annotations

import dataclasses

import esper
import numpy as np
import pytest

from popecs.ecs import DeadEntityError, Health, World, esper_internals
from popecs.ecs.body import BodySpec
from popecs.ecs.columns import Columns
from popecs.ecs.components import Name, tag
from popecs.ecs.persist import dumps, loads, state_digest
from popecs.ecs.validate import ComponentValueError

Ball = tag("Ball")


def _points(n: int, seed: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(-5, 5, (n, 2)), rng.uniform(-1, 1, (n, 2)), rng.uniform(0.1, 0.9, n)


def _filled(name: str, n: int, bulk: bool) -> World:
    """A world of ``n`` bodies made by one spawn_many call, or by ``n`` spawn calls with the same values."""
    world = World(name=name, capacity=8)
    pos, vel, radii = _points(n)
    spec = BodySpec(bounciness=0.5, max_speed=9.0, density=2.0)
    if bulk:
        world.spawn_many(n, lambda: (Name("ball"), Ball(), Health(value=3)), body=spec, positions=pos,
                         velocities=vel, columns={"radius": radii})
    else:
        for p, v, r in zip(pos, vel, radii, strict=False):
            world.spawn(Name("ball"), Ball(), Health(value=3), body=dataclasses.replace(
                spec, position=tuple(p), velocity=tuple(v), radius=float(r)))
    return world


def _components(world: World) -> dict[int, list]:
    world.activate()
    return {e: [(type(c).__name__, dataclasses.asdict(c)) for c in esper.components_for_entity(e)
                if not hasattr(c, "_ref")] for e in world.entities()}


def test_spawn_many_makes_what_spawn_makes_one_at_a_time():
    one = _filled("bulk-cmp", 40, bulk=False)
    snap_one, comps_one, digest_one = one.columns.snapshot(), _components(one), state_digest(one)
    one.close()
    many = _filled("bulk-cmp", 40, bulk=True)
    snap_many = many.columns.snapshot()
    assert snap_many.keys() == snap_one.keys()
    for name in snap_one:
        assert np.array_equal(snap_many[name], snap_one[name]), name
    assert _components(many) == comps_one
    assert state_digest(many) == digest_one
    for e in many.entities():  # every entity has working handles onto its own row
        assert many.body(e).row == many.row_of(e)
        assert tuple(many.transform(e).position) == tuple(snap_many["pos"][many.row_of(e)])
    many.close()


def test_create_entities_fills_esper_like_create_entity():
    esper.switch_world("bulk-esper-a")
    esper.clear_database()
    ids_one = [esper.create_entity(Name(str(i)), Ball()) if i % 2 else esper.create_entity(Name(str(i)))
               for i in range(7)]
    tables_one = {e: {t: dataclasses.asdict(c) for t, c in d.items()} for e, d in esper._entities.items()}
    index_one = {t: set(s) for t, s in esper._components.items()}
    esper.switch_world("bulk-esper-b")
    esper.clear_database()
    ids = esper_internals.create_entities([(Name(str(i)), Ball()) if i % 2 else (Name(str(i)),) for i in range(7)])
    assert list(ids) == ids_one
    assert {e: {t: dataclasses.asdict(c) for t, c in d.items()} for e, d in esper._entities.items()} == tables_one
    assert {t: set(s) for t, s in esper._components.items()} == index_one
    assert esper_internals.next_entity_id() == ids_one[-1] + 1
    esper_internals.delete_entities([1, 3, 5])  # ids 2, 4, 6 are the ones with a Ball
    assert set(esper._entities) == {2, 4, 6, 7}
    assert esper._components[Ball] == {2, 4, 6}
    esper_internals.delete_entities([2, 4, 6])
    assert Ball not in esper._components  # like esper.delete_entity: empty index sets go
    esper.switch_world("default")
    esper.delete_world("bulk-esper-a")
    esper.delete_world("bulk-esper-b")


def test_remove_many_fills_holes_from_the_tail_in_order():
    cols = Columns(16)
    for i in range(10):
        cols.append(100 + i, {"radius": float(i)})
    moved, rows = cols.remove_many(np.array([9, 5, 2, 5]))  # order and repeats do not matter
    assert cols.entity.tolist() == [100, 101, 107, 103, 104, 108, 106]
    assert cols.radius.tolist() == [0, 1, 7, 3, 4, 8, 6]
    assert moved.tolist() == [107, 108] and rows.tolist() == [2, 5]
    with pytest.raises(IndexError, match=r"row 7 out of range 0\.\.6"):
        cols.remove_many(np.array([7]))


def test_one_row_remove_is_the_classic_swap_remove():
    cols = Columns(16)
    for i in range(5):
        cols.append(10 + i, {"radius": float(i)})
    moves = []
    cols.on_move = lambda e, old, new: moves.append((e, old, new))
    cols.remove(1)
    assert cols.entity.tolist() == [10, 14, 12, 13] and moves == [(14, 4, 1)]
    cols.remove(3)  # the last row: nothing moves
    assert cols.entity.tolist() == [10, 14, 12] and moves == [(14, 4, 1)]


def _world_of(n: int, name: str) -> World:
    world = World(name=name, capacity=n)
    pos, _, radii = _points(n, seed=7)
    world.spawn_many(n, lambda: (Name("b"),), body=BodySpec(), positions=pos, columns={"radius": radii})
    return world


def test_bulk_flush_keeps_the_same_entities_and_values_as_deleting_one_at_a_time():
    doomed = [3, 17, 18, 40, 59, 60, 1, 22]
    one = _world_of(60, "bulk-del-one")
    for e in doomed:
        one.delete(e)
    expected = {e: (tuple(one.transform(e).position), one.body(e).radius) for e in one.entities()}
    one.close()
    bulk = _world_of(60, "bulk-del-bulk")
    handles = {e: bulk.body(e) for e in bulk.entities()}
    bulk.delete_rows_later(bulk.rows_of(doomed[:4]))
    bulk.delete_many_later(doomed[4:])
    bulk.delete_later(doomed[0])  # asked twice: deleted once
    assert bulk.flush() == (len(doomed), 0)
    got = {e: (tuple(h.position), h.radius) for e, h in handles.items() if h.alive}
    assert got == expected
    assert sorted(bulk.columns.entity.tolist()) == sorted(expected)
    for e in doomed:
        with pytest.raises(DeadEntityError):
            _ = handles[e].position.x
        assert not bulk.exists(e)
    assert bulk.entity_count() == len(expected) == len(bulk.entities())
    bulk.close()


def test_flush_rows_depend_only_on_which_entities_go():
    """Deletes queued in any order leave the same entity in every row (digests stay a function of the state)."""
    doomed = [5, 9, 30, 31, 2, 44]
    worlds = []
    for i, order in enumerate((doomed, doomed[::-1], sorted(doomed))):
        w = _world_of(45, f"bulk-order-{i}")
        for e in order:
            w.delete_later(e)
        w.flush()
        worlds.append(w.columns.entity.tolist())
        w.close()
    assert worlds[0] == worlds[1] == worlds[2]


def test_spawn_many_later_runs_at_the_flush_after_the_deletes():
    world = _world_of(10, "bulk-later")
    got = []
    world.delete_later(2)
    world.spawn_many_later(3, lambda: (Name("new"),), body={"radius": 0.25},
                           positions=[(0, 0), (1, 1), (2, 2)], then=got.append)
    world.spawn_later(Name("one"), body={"position": (9, 9)}, then=got.append)
    assert len(world.columns) == 10 and world.entity_count() == 10
    assert world.flush() == (1, 4)
    ids, single = got
    assert ids.tolist() == [11, 12, 13] and single == 14
    assert [tuple(world.transform(e).position) for e in ids.tolist()] == [(0, 0), (1, 1), (2, 2)]
    assert world.columns.entity.tolist()[-4:] == [11, 12, 13, 14]
    world.close()


@pytest.mark.parametrize("kwargs, message", [
    ({"positions": np.zeros((2, 2))}, r"positions must have shape \(3, 2\), got \(2, 2\)"),
    ({"positions": [(0, 0), (0, float("nan")), (1, 1)]}, r"positions\[1\] must be finite"),
    ({"velocities": [(0, 0), (0, 0), (np.inf, 0)]}, r"velocities\[2\] must be finite"),
    ({"columns": {"radius": np.array([0.5, 0.0, 1.0])}}, r"columns\['radius'\] must be > 0; row 1"),
    ({"columns": {"bounciness": np.array([0.5, 0.2, 1.5])}}, r"must be in \[0, 1\]; row 2"),
    ({"columns": {"radius": np.ones(2)}}, r"must have shape \(3,\), got \(2,\)"),
    ({"columns": {"nonsense": np.ones(3)}}, "unknown column 'nonsense'"),
])
def test_spawn_many_checks_its_arrays_and_makes_nothing_when_they_are_wrong(kwargs, message):
    world = _world_of(4, "bulk-bad")
    before = world.columns.snapshot()
    with pytest.raises(ComponentValueError, match=message):
        world.spawn_many(3, lambda: (Name("x"),), body=BodySpec(), **kwargs)
    with pytest.raises(ComponentValueError, match=message):
        world.spawn_many_later(3, lambda: (Name("x"),), body=BodySpec(), **kwargs)
    assert world.entity_count() == 4 and not world._spawn_queue
    assert all(np.array_equal(before[k], v) for k, v in world.columns.snapshot().items())
    world.close()


def test_spawn_many_needs_one_component_list_per_entity():
    world = World(name="bulk-lists")
    with pytest.raises(ValueError, match="components has 2 entries for 3 entities"):
        world.spawn_many(3, [(Name("a"),), (Name("b"),)])
    with pytest.raises(ValueError, match="count must be a whole number >= 0"):
        world.spawn_many(-1)
    assert world.spawn_many(2, [(Name("a"),), (Name("b"),)]).tolist() == [1, 2]  # no body: no rows
    assert len(world.columns) == 0 and world.entity_count() == 2
    world.close()


def test_a_bulk_spawned_world_saves_and_loads_to_the_same_digest():
    world = _filled("bulk-save", 30, bulk=True)
    world.delete_rows_later(np.array([0, 4, 29]))
    world.flush()
    data, digest = dumps(world), state_digest(world)
    radii = {e: world.body(e).radius for e in world.entities()}
    world.close()
    other = World(name="bulk-save")
    loads(other, data)
    assert state_digest(other) == digest
    assert {e: other.body(e).radius for e in other.entities()} == radii
    other.close()


def test_queued_one_entity_spawns_flush_to_what_immediate_spawns_make():
    """A flush merges runs of spawn_later requests into one bulk append; the world is the same as spawning each."""
    worlds = []
    for later in (False, True):
        world = World(name="bulk-singles", capacity=4)
        pos, vel, radii = _points(30, seed=3)
        made = []
        for i, (p, v, r) in enumerate(zip(pos, vel, radii, strict=False)):
            body = BodySpec(position=tuple(p), velocity=tuple(v), radius=float(r), layer=1 + i % 3)
            then = made.append if i % 7 == 3 else None  # a few with a callback break the runs
            if later:
                world.spawn_later(Name(f"b{i}"), Health(value=i), body=body, then=then)
            else:
                e = world.spawn(Name(f"b{i}"), Health(value=i), body=body)
                if then is not None:
                    then(e)
        if later:
            assert world.flush() == (0, 30)
        worlds.append((world.columns.snapshot(), _components(world), state_digest(world), made))
        world.close()
    (snap_a, comps_a, digest_a, made_a), (snap_b, comps_b, digest_b, made_b) = worlds
    for name in snap_a:
        assert np.array_equal(snap_a[name], snap_b[name]), name
    assert comps_a == comps_b and digest_a == digest_b
    assert made_a == made_b == [4, 11, 18, 25]


def _by_value(world: World) -> dict:
    return {e: [(type(c).__name__, dataclasses.asdict(c)) for c in comps] for e, comps in world._components_of_all()}


def test_deferred_bulk_forms_and_one_entity_forms_agree_flush_after_flush():
    """spawn_many_later / delete_rows_later / delete_many_later against spawn_later / delete_later, step by step."""
    one, bulk = World(name="agree-one", seed=3), World(name="agree-bulk", seed=3)
    rng = np.random.default_rng(11)
    spec = BodySpec(bounciness=0.6, max_speed=7.0)
    for step in range(6):
        n = len(one.columns)
        k_spawn = int(rng.integers(1, 40))
        pos, vel = rng.uniform(-9, 9, (k_spawn, 2)), rng.uniform(-1, 1, (k_spawn, 2))
        radii = rng.uniform(0.2, 0.7, k_spawn)
        doomed_rows = rng.choice(n, min(n, int(rng.integers(0, 15))), replace=False) if n else np.zeros(0, int)
        doomed_ids = one.columns.entity[doomed_rows].tolist()
        for e in doomed_ids:
            one.delete_later(e)
        half = len(doomed_rows) // 2
        bulk.delete_rows_later(bulk.rows_of(doomed_ids[:half]))
        bulk.delete_many_later(doomed_ids[half:])
        for p, v, r in zip(pos, vel, radii, strict=True):
            one.spawn_later(Name(f"s{step}"), Ball(), body=dataclasses.replace(
                spec, position=tuple(p), velocity=tuple(v), radius=float(r)))
        bulk.spawn_many_later(k_spawn, lambda step=step: (Name(f"s{step}"), Ball()), body=spec, positions=pos,
                              velocities=vel, columns={"radius": radii})
        assert one.flush() == bulk.flush() == (len(doomed_ids), k_spawn)
        if step == 2:  # an entity changed through esper (unpacked) takes part in the later flushes too
            for w in (one, bulk):
                w.activate()
                esper.add_component(int(w.columns.entity[0]), Health(value=9))
        snap_one, snap_bulk = one.columns.snapshot(), bulk.columns.snapshot()
        for name in snap_one:
            np.testing.assert_array_equal(snap_bulk[name], snap_one[name], err_msg=f"step {step}: {name}")
        assert one.entities() == bulk.entities()
        assert _by_value(one) == _by_value(bulk)
        assert state_digest(one) == state_digest(bulk)
        for e in bulk.columns.entity[::7].tolist():
            assert bulk.row_of(e) == one.row_of(e) and bulk.body(e).radius == one.body(e).radius
    one.close()
    bulk.close()


def test_spawn_many_and_spawn_make_the_same_rows_ids_and_kinds_index():
    one, many = World(name="idx-one"), World(name="idx-many")
    for k in range(25):
        one.spawn(Name("n"), *((Ball(),) if k % 2 else ()), body=BodySpec(position=(k, 0)))
    many.spawn_many(25, [(Name("n"), *((Ball(),) if k % 2 else ())) for k in range(25)], body=BodySpec(),
                    positions=np.column_stack([np.arange(25.0), np.zeros(25)]))
    for T in (Ball, Name):
        assert one.ids_with(T).tolist() == many.ids_with(T).tolist()
        assert one.rows_with(T).tolist() == many.rows_with(T).tolist()
    assert _by_value(one) == _by_value(many) and state_digest(one) == state_digest(many)
    one.close()
    many.close()


def test_the_delete_queue_keeps_ask_order_and_answers_per_entity_questions_after_bulk_requests():
    world = _world_of(20, "queue-order")
    ids = world.columns.entity.copy()
    world.delete_later(int(ids[5]))
    world.delete_rows_later(np.array([2, 5, 9]))  # 5 again: asked twice, queued once
    world.delete_many_later([int(ids[1]), int(ids[2])])
    assert world.pending_delete_ids().tolist() == [int(ids[k]) for k in (5, 2, 9, 1)]
    assert world.pending_delete(int(ids[9])) and not world.pending_delete(int(ids[0]))
    world.delete_later(int(ids[0]))
    assert world.pending_delete_ids().tolist() == [int(ids[k]) for k in (5, 2, 9, 1, 0)]
    assert world.flush() == (5, 0)
    assert len(world.pending_delete_ids()) == 0 and sorted(world.entities()) == sorted(
        int(e) for k, e in enumerate(ids) if k not in (0, 1, 2, 5, 9))
    world.close()
