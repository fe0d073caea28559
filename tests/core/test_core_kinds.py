"""World.ids_with / rows_with / has / rows_of: cached index arrays, checked against per-entity esper loops."""
from __future__ import annotations

import esper
import numpy as np
import pytest

from popecs.ecs import BodySpec, DeadEntityError, Health, Name, World, tag
from popecs.physics import Border

Ball = tag("Ball")
Rock = tag("Rock")


@pytest.fixture()
def world():
    w = World(seed=3, border=Border.sized(200, 20))
    yield w
    w.close()


def _mixed(world: World, n: int = 300) -> None:
    rng = np.random.default_rng(1)
    kinds = rng.integers(0, 4, n)
    for k in kinds.tolist():
        comps = [(Ball(),), (Rock(),), (Ball(), Health()), (Name("x"),)][k]
        body = None if k == 3 and rng.random() < 0.5 else BodySpec(position=(float(rng.uniform(1, 199)), 5.0))
        world.spawn(*comps, body=body)
    world.spawn_many(50, lambda: (Ball(), Name("bulk")), body=BodySpec(), positions=np.full((50, 2), 3.0))
    world.spawn_many(20, lambda: (Rock(),))  # no body


def _reference_ids(world: World, *types: type) -> list[int]:
    world.activate()
    if len(types) == 1:
        return sorted(e for e, _ in esper.get_component(types[0]))
    return sorted(e for e, _ in esper.get_components(*types))


def _reference_rows(world: World, *types: type) -> list[int]:
    return sorted(world.row_of(e) for e in _reference_ids(world, *types) if world.exists(e)
                  and e in set(world.columns.entity.tolist()))


@pytest.mark.parametrize("types", [(Ball,), (Rock,), (Name,), (Health,), (Ball, Health), (Ball, Name), (Rock, Ball)])
def test_ids_and_rows_with_match_the_per_entity_queries(world, types):
    _mixed(world)
    rng = np.random.default_rng(2)
    for _ in range(3):  # and again after deletes moved rows around
        assert world.ids_with(*types).tolist() == _reference_ids(world, *types)
        assert world.rows_with(*types).tolist() == _reference_rows(world, *types)
        world.delete_rows_later(rng.choice(len(world.columns), 40, replace=False))
        world.spawn_many_later(10, lambda: (Ball(), Health()), body=BodySpec())
        world.flush()


def test_answers_are_cached_until_the_component_index_changes(world):
    _mixed(world)
    first = world.rows_with(Ball)
    builds = world.kinds.builds
    for _ in range(5):
        assert world.rows_with(Ball) is first and world.ids_with(Ball) is world.ids_with(Ball)
    assert world.kinds.builds == builds  # no rebuild while nothing changed
    world.columns.pos[:] += 1.0  # moving bodies is not an index change
    assert world.rows_with(Ball) is first
    with pytest.raises(ValueError):
        first[0] = 7  # read-only: the cache cannot be spoiled
    world.activate()
    e = int(world.ids_with(Rock)[0])
    esper.add_component(e, Ball())  # esper's own call changes the index: the next answer sees it
    assert e in world.ids_with(Ball).tolist() and world.kinds.builds > builds
    world.delete(e)
    assert e not in world.ids_with(Ball).tolist() and e not in world.ids_with(Rock).tolist()


def test_has_and_rows_of(world):
    a = world.spawn(Ball(), body=BodySpec(position=(1, 1)))
    b = world.spawn(Rock(), body=BodySpec(position=(2, 1)))
    c = world.spawn(Ball())  # no body
    query = np.array([a, b, c, 10_000, -5])
    assert world.has(Ball, query).tolist() == [True, False, True, False, False]
    assert world.rows_of([a, b]).tolist() == [0, 1]
    assert world.rows_of(query, missing=-1).tolist() == [0, 1, -1, -1, -1]
    with pytest.raises(DeadEntityError, match=f"entity {c} has no body"):
        world.rows_of([a, c])
    world.delete(a)  # b's row moves to 0
    assert world.rows_of([b]).tolist() == [0] and world.row_of(b) == 0
    with pytest.raises(DeadEntityError):
        world.row_of(a)
    assert world.rows_with(Ball).tolist() == [] and world.ids_with(Ball).tolist() == [c]


def test_index_is_per_world_and_reset_forgets(world):
    other = World(seed=1)
    try:
        world.spawn(Ball(), body=BodySpec())
        other.spawn(Rock(), body=BodySpec())
        assert len(world.ids_with(Ball)) == 1 and len(world.ids_with(Rock)) == 0
        assert len(other.ids_with(Rock)) == 1 and len(other.ids_with(Ball)) == 0
        world.reset()
        assert len(world.ids_with(Ball)) == 0 and len(world.rows_with(Ball)) == 0
    finally:
        other.close()
