"""Shared components: alike bodies of a bulk spawn share one template, and every reader still gets its own objects."""
from __future__ import annotations

import dataclasses
import weakref
from dataclasses import dataclass, field

import esper
import numpy as np
import pytest

import popecs.ecs.world as world_module
from popecs.ecs import BodySpec, Counters, Health, Name, World, component, tag
from popecs.ecs.packed import COMPONENTS
from popecs.ecs.persist import dumps, loads, state_digest
from popecs.ecs.shared import SharedComponents, copyable, share_made

Ball = tag("Ball")
Mark = tag("Mark")


@component
@dataclass
class Inventory:
    """A component with a mutable field of its own per entity (for these tests)."""

    items: list[str] = field(default_factory=list)
    weight: float = 1.5


def _alike() -> tuple:
    return Name("ball"), Ball(), Health(value=2), Counters(), Inventory()


def _spawn(world: World, n: int, factory=_alike) -> np.ndarray:
    pos = np.column_stack([np.arange(n, dtype=float), np.zeros(n)])
    return world.spawn_many(n, factory, body=BodySpec(), positions=pos)


def _packed_entries(world: World) -> list:
    return world.columns.private(COMPONENTS).tolist()


def _by_value(world: World) -> dict:
    return {e: [(type(c).__name__, dataclasses.asdict(c)) for c in comps] for e, comps in world._components_of_all()}


@pytest.fixture()
def world():
    w = World(seed=2)
    yield w
    w.close()


def test_alike_bodies_share_one_template_and_each_reader_gets_its_own_objects(world):
    ids = _spawn(world, 40)
    entries = _packed_entries(world)
    assert type(entries[0]) is SharedComponents and all(x is entries[0] for x in entries)  # no tuple per body
    a, b = int(ids[3]), int(ids[4])
    assert world.try_component(a, Mark) is None and type(_packed_entries(world)[3]) is SharedComponents
    health_a = world.component(a, Health)
    health_a.damage(1.5, now=1.0)
    world.component(a, Counters).bump("hops")
    world.component(a, Inventory).items.append("key")
    assert world.component(b, Health).value == 2 and world.component(b, Counters)["hops"] == 0
    assert world.component(b, Inventory).items == [] and world.component(int(ids[5]), Inventory).items == []
    assert world.component(a, Health) is health_a and world.component(a, Health).value == 0.5  # kept, not re-copied
    world.activate()
    assert esper.component_for_entity(a, Health) is health_a
    assert world.component(a, Counters).values is not world.component(b, Counters).values
    assert world.component(a, Inventory).items is not world.component(b, Inventory).items
    # only the three bodies read have their own objects; the others still share the template, which nobody changed
    assert sum(type(x) is SharedComponents for x in _packed_entries(world)) == 40 - 3
    assert entries[0].components[2].value == 2 and entries[0].components[4].items == []
    by_query = dict(world.query(Health))  # reads (and so gives its own objects to) every body
    assert by_query[a] is health_a and len({id(h) for h in by_query.values()}) == 40
    assert not any(type(x) is SharedComponents for x in _packed_entries(world))


def test_shared_and_per_entity_bodies_agree_spawn_after_spawn_and_flush_after_flush(monkeypatch):
    """The same steps with and without sharing: columns, components by value, digests, saves and queries agree."""
    plain, shared = World(name="share-off", seed=4), World(name="share-on", seed=4)
    rng = np.random.default_rng(9)
    for step in range(6):
        k = int(rng.integers(8, 60))
        pos = rng.uniform(-9, 9, (k, 2))
        doomed = rng.choice(len(plain.columns), min(len(plain.columns), int(rng.integers(0, 20))), replace=False) \
            if len(plain.columns) else np.zeros(0, np.intp)
        for w, sharing in ((plain, False), (shared, True)):
            if not sharing:
                monkeypatch.setattr(world_module, "share_made", lambda made: None)
            w.delete_rows_later(doomed)
            w.spawn_many_later(k, lambda step=step: (Name(f"s{step}"), Ball(), Health(value=3 + step)),
                               body=BodySpec(radius=0.3), positions=pos)
            w.flush()
            monkeypatch.undo()
            victim = int(w.columns.entity[step % len(w.columns)])
            w.component(victim, Health).value = 0.25 * step  # one body changed per step, through a copy
            if step == 3:
                w.activate()
                esper.add_component(victim, Mark())  # and one unpacked for good
        assert any(type(x) is SharedComponents for x in _packed_entries(shared))
        assert not any(type(x) is SharedComponents for x in _packed_entries(plain))
        for name, column in plain.columns.snapshot().items():
            np.testing.assert_array_equal(shared.columns.snapshot()[name], column, err_msg=f"step {step}: {name}")
        assert _by_value(plain) == _by_value(shared)
        assert state_digest(plain) == state_digest(shared)
        assert plain.ids_with(Ball).tolist() == shared.ids_with(Ball).tolist()
        assert plain.ids_with(Mark).tolist() == shared.ids_with(Mark).tolist()
    values = {e: h.value for e, h in plain.query(Health)}
    assert {e: h.value for e, h in shared.query(Health)} == values
    data = dumps(shared)
    loaded = World(name="share-loaded")
    loads(loaded, data)
    assert state_digest(loaded) == state_digest(plain) and {e: h.value for e, h in loaded.query(Health)} == values
    for w in (plain, shared, loaded):
        w.close()


def test_unpacking_a_sharing_body_gives_it_its_own_objects(world):
    ids = _spawn(world, 20)
    a, b = int(ids[0]), int(ids[1])
    world.activate()
    esper.add_component(a, Mark())  # unpacks a: its table holds copies
    esper.component_for_entity(a, Inventory).items.append("map")
    assert esper.component_for_entity(a, Inventory).items == ["map"]
    assert esper.component_for_entity(b, Inventory).items == []
    removed = esper.remove_component(b, Health)
    assert removed.value == 2 and world.component(int(ids[2]), Health) is not removed


def test_deleting_sharing_bodies_leaves_the_others_theirs(world):
    ids = _spawn(world, 30)
    world.component(int(ids[29]), Health).value = 4.0  # the last row: moves into a hole
    world.delete_rows_later(np.arange(0, 30, 3))
    world.flush()
    assert world.component(int(ids[29]), Health).value == 4.0
    assert all(world.component(int(e), Health).value == 2 for e in ids if e % 3 != 1 and e != ids[29])


def test_share_made_takes_alike_results_and_keeps_an_object_shared_by_all():
    made = [(Inventory(weight=float(f"{0.5 * i - 0.5 * i}")),) for i in range(10)]  # equal zeros, own objects
    assert share_made(made) is not None
    made = [_alike() for _ in range(10)]
    template = share_made(made)
    assert template is not None and template.types == tuple(map(type, _alike()))
    copies = template.own(), template.own()
    assert [dataclasses.asdict(c) for c in copies[0]] == [dataclasses.asdict(c) for c in _alike()]
    assert all(x is not y for x, y in zip(*copies, strict=True))
    sprite_like = Inventory(items=["shared"])
    template = share_made([(Name("x"), sprite_like) for _ in range(10)])  # the caller gave every entity this one
    assert template is not None and template.own()[1] is sprite_like
    same = (Name("y"), Ball())
    assert share_made([same] * 10) is not None and share_made([same] * 10).own()[0] is same[0]


_HELD: list = []  # what a factory that keeps its components (a registry) holds


def _kept() -> tuple:
    h = Health()
    _HELD.append(h)
    return Name("k"), h


class _Slotted:
    __slots__ = ("a",)

    def __init__(self) -> None:
        self.a = 1


class _WithDel:
    def __del__(self) -> None:
        pass


@pytest.mark.parametrize("results", [
    pytest.param(lambda: [_kept() for _ in range(10)], id="a component held outside the spawn"),
    pytest.param(lambda: [(Name(f"b{i}"),) for i in range(10)], id="different names"),
    pytest.param(lambda: [(Inventory(weight=float(i % 2)),) for i in range(10)], id="different numbers"),
    pytest.param(lambda: [(Inventory(weight=float(f"{'-' if i else ''}0")),) for i in range(10)],
                 id="zeros of both signs"),
    pytest.param(lambda: [(Inventory(weight=2 if i else 2.0),) for i in range(10)], id="an int and a float"),
    pytest.param(lambda: [(Counters(values={"a": 1}),) for _ in range(10)], id="non-empty own containers"),
    pytest.param(lambda: [(Name("x"), Ball()) if i else (Name("x"),) for i in range(10)], id="different lengths"),
    pytest.param(lambda: [(Name("x"), Ball()) if i else (Name("x"), Mark()) for i in range(10)],
                 id="different types"),
    pytest.param(lambda: [(_WithDel(),) for _ in range(10)], id="a class with __del__"),
    pytest.param(lambda: [(Inventory(items=[]),) if i else (Inventory(items=["a"]),) for i in range(10)],
                 id="one non-empty list"),
    pytest.param(lambda: [(Inventory(weight=float("nan")),) for _ in range(10)], id="nan"),
])
def test_share_made_refuses_results_it_cannot_prove_interchangeable(results):
    assert share_made(results()) is None


def test_share_made_refuses_extra_attributes_weak_references_and_held_results():
    made = [(Health(),) for _ in range(10)]
    made[4][0].poisoned = True
    assert share_made(made) is None
    made = [(Health(),) for _ in range(10)]
    ref = weakref.ref(made[6][0])
    assert share_made(made) is None and ref() is not None
    kept = (Health(),)
    made = [(Health(),) for _ in range(9)] + [kept]
    assert share_made(made) is None  # the last result is also held here
    made = [(_Slotted(),) for _ in range(10)]
    assert share_made(made) is not None and copyable(_Slotted())
    del made[3][0].a
    assert share_made(made) is None  # a slot left unset


def test_a_template_passed_as_components_makes_no_objects_per_entity(world):
    template = SharedComponents([Name("t"), Ball(), Counters()])
    ids = world.spawn_many(25, template, body=BodySpec())
    assert all(x is template for x in _packed_entries(world))
    world.component(int(ids[0]), Counters).bump("x")
    assert world.component(int(ids[1]), Counters)["x"] == 0 and template.components[2].values == {}
    loose = World(name="shared-no-body")
    try:
        made = loose.spawn_many(3, template)  # no bodies: ordinary esper entities, each with its own copies
        loose.activate()
        assert esper.component_for_entity(int(made[0]), Counters) is not esper.component_for_entity(
            int(made[1]), Counters)
    finally:
        loose.close()
    with pytest.raises(TypeError, match="_WithDel"):
        SharedComponents([_WithDel()])


def test_a_bulk_spawn_of_alike_bodies_matches_one_at_a_time_spawns_by_value(monkeypatch):
    """spawn_many's shared template against spawn() per entity: the same worlds, by value and digest."""
    one, many = World(name="share-one"), World(name="share-many")
    pos = np.column_stack([np.arange(30.0), np.ones(30)])
    for p in pos:
        one.spawn(*_alike(), body=BodySpec(position=tuple(p)))
    many.spawn_many(30, _alike, body=BodySpec(), positions=pos)
    assert type(_packed_entries(many)[0]) is SharedComponents
    assert _by_value(one) == _by_value(many) and state_digest(one) == state_digest(many)
    for e in one.ids_with(Health).tolist():
        assert dataclasses.asdict(one.component(e, Inventory)) == dataclasses.asdict(many.component(e, Inventory))
    one.close()
    many.close()
