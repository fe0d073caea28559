"""Deferred lifecycle, handles, and a property test against a plain dict model."""
import numpy as np
import pytest

from popecs.ecs import DeadEntityError, Health, Name, System, World, tag
from popecs.loop import Game
from popecs.physics import Border


def test_deferred_delete_inside_a_system_and_handles():
    world = World(border=Border(0, 0, 10, 10))
    doomed = [world.spawn(Name(f"b{i}"), body=dict(position=(1 + i * 0.5, 5))) for i in range(10)]
    keep = world.spawn(Name("keeper"), body=dict(position=(9, 9)))

    class Deleter(System):
        priority = 650
        seen_during = None

        def process(self, dt):
            for e in doomed[::2]:
                self.world.delete_later(e)
                self.world.delete_later(e)  # twice is harmless
            # still alive until the flush
            Deleter.seen_during = all(self.world.exists(e) for e in doomed)

    game = Game(world, [Deleter(world)])
    keep_handle = world.body(keep)
    game.step()
    assert Deleter.seen_during is True
    alive = [e for e in doomed if world.exists(e)]
    assert alive == doomed[1::2]
    assert keep_handle.position.x == 9.0  # moved rows keep their handles right
    with pytest.raises(DeadEntityError, match=str(doomed[0])):
        world.body(doomed[0])
    for e in alive:
        assert world.component(e, Name).value == f"b{doomed.index(e)}"
        assert world.body(e).position.x == pytest.approx(1 + doomed.index(e) * 0.5)


def test_stale_handle_raises_instead_of_reading_another_row():
    world = World()
    a = world.spawn(body=dict(position=(1, 1)))
    b = world.spawn(body=dict(position=(2, 2)))
    ha = world.body(a)
    world.delete(a)
    assert world.body(b).position.x == 2.0
    with pytest.raises(DeadEntityError):
        _ = ha.position.x
    with pytest.raises(DeadEntityError):
        ha.radius = 3


def test_spawn_later_then_callback_and_order_deletes_first():
    world = World()
    e = world.spawn(body=dict(position=(0, 0)))
    made = []
    world.spawn_later(tag("Ball")(), body=dict(position=(1, 1)), then=made.append)
    world.delete_later(e)
    deleted, spawned = world.flush()
    assert (deleted, spawned) == (1, 1)
    assert world.exists(made[0]) and not world.exists(e)
    assert len(world.columns) == 1


def test_two_worlds_do_not_share_entities():
    w1, w2 = World(), World()
    w1.spawn(tag("Ball")(), body=dict(position=(0, 0)))
    w2.spawn(tag("Ball")(), body=dict(position=(0, 0)))
    w2.spawn(tag("Ball")(), body=dict(position=(0, 0)))
    assert len(list(w1.query(tag("Ball")))) == 1
    assert len(list(w2.query(tag("Ball")))) == 2


def test_random_spawn_delete_against_dict_model():
    """10,000 random operations checked against a plain dictionary model."""
    rng = np.random.default_rng(12345)
    world = World(capacity=16)
    model: dict[int, tuple[float, float, float]] = {}
    handles = {}
    pending: set[int] = set()
    for op in range(10_000):
        choice = rng.random()
        if choice < 0.45 or not model:
            x, y, r = float(rng.uniform(-5, 5)), float(rng.uniform(-4, 4)), float(rng.uniform(0.1, 1))
            e = world.spawn(Health(value=float(op % 7)), body=dict(position=(x, y), radius=r))
            model[e] = (x, y, r)
            handles[e] = world.body(e)
        elif choice < 0.7:
            e = list(model)[int(rng.integers(len(model)))]
            world.delete(e)
            del model[e]
            pending.discard(e)
        elif choice < 0.85:
            e = list(model)[int(rng.integers(len(model)))]
            world.delete_later(e)
            pending.add(e)
        elif choice < 0.9:
            world.flush()
            for e in pending:
                model.pop(e, None)
            pending.clear()
        else:
            e = list(model)[int(rng.integers(len(model)))]
            x = float(rng.uniform(-5, 5))
            handles[e].position.x = x
            model[e] = (x, model[e][1], model[e][2])
        if op % 500 == 0 or op == 9999:
            world.activate()
            assert set(world.entities()) == set(model)
            assert len(world.columns) == len(model)
            assert sorted(world.columns.entity.tolist()) == sorted(model)
            for e, (x, y, r) in model.items():
                assert tuple(handles[e].position) == (x, y)
                assert handles[e].radius == r
    for e in list(handles):
        if e not in model:
            assert not handles[e].alive


def test_esper_internals_choose_and_peek_entity_ids():
    from popecs.ecs.esper_internals import entities_with, next_entity_id, set_next_entity_id

    world = World()
    world.activate()
    peek = next_entity_id()
    assert next_entity_id() == peek
    e = world.spawn(Name("a"))
    assert e == peek
    set_next_entity_id(500)
    assert world.spawn(Name("b")) == 500
    assert entities_with(Name) == {e, 500}
