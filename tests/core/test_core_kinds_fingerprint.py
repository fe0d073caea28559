"""KindIndex keeps a rare kind's arrays across other kinds' spawns and deletes: always equal to a rebuild.

The world fingerprints a kind with a few esper entities and no packed body
(its id set); while the fingerprint holds, that kind's id and membership
arrays outlive changes to the component index. Random sequences of spawns
(one at a time and packed in bulk), deletes (now and deferred), component
adds and removes and flushes check every answer against a KindIndex with no
fingerprint, which rebuilds everything after each change.
"""
from __future__ import annotations

import esper
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from popecs.ecs import BodySpec, Health, World, tag
from popecs.ecs.kinds import KindIndex
from popecs.physics import Border

Target = tag("Target")
Shot = tag("Shot")
Ship = tag("Ship")
KINDS = (Target, Health, Shot, Ship)
ASKED = [(Target,), (Health,), (Shot,), (Ship,), (Target, Health), (Health, Target), (Shot, Health)]

OPS = st.lists(st.tuples(st.sampled_from(["target", "ship", "shots", "delete", "delete_later", "add", "remove",
                                          "flush"]),
                         st.integers(0, 10_000)), min_size=1, max_size=25)


def _scratch(world: World) -> KindIndex:
    """A KindIndex over the same world that keeps nothing across changes (no fingerprint)."""
    return KindIndex(world._members, world._row_table, world.columns.__len__)


def _apply(world: World, op: str, k: int) -> None:
    rng = np.random.default_rng(k)
    alive = world.entities()
    if op == "target":
        world.spawn(Target(), Health(), body=BodySpec(position=(float(k % 90) + 5.0, 5.0)) if k % 3 else None)
    elif op == "ship":
        world.spawn(Ship(), body=BodySpec(position=(50.0, float(k % 15) + 2.0)))
    elif op == "shots":
        n = 1 + k % 20
        world.spawn_many_later(n, lambda: (Shot(),), body=BodySpec(radius=0.1), positions=rng.uniform(1, 19, (n, 2)))
    elif op in ("delete", "delete_later") and alive:
        victims = rng.choice(alive, min(len(alive), 1 + k % 6), replace=False).tolist()
        for e in victims:
            world.delete(e) if op == "delete" else world.delete_later(e)
    elif op == "add" and alive:
        e = alive[k % len(alive)]
        world.activate()
        esper.add_component(e, Health())
    elif op == "remove" and alive:
        e = alive[k % len(alive)]
        world.activate()
        if esper.has_component(e, Health):
            esper.remove_component(e, Health)
    elif op == "flush":
        world.flush()


@settings(max_examples=40, deadline=None)
@given(OPS)
def test_kept_arrays_equal_a_rebuild_after_every_change(ops):
    world = World(seed=1, border=Border.sized(100, 20), capacity=64)
    try:
        world.spawn_many(30, lambda: (Shot(),), body=BodySpec(radius=0.1), positions=np.full((30, 2), 3.0))
        for k in range(3):
            world.spawn(Target(), Health(), body=BodySpec(position=(10.0 * k + 5, 5.0)))
        for op, k in ops:
            _apply(world, op, k)
            scratch = _scratch(world)
            probe = np.arange(-1, world.entity_count() + 80)
            for key in ASKED:
                assert world.ids_with(*key).tolist() == scratch.ids_with(*key).tolist(), (op, key)
                assert world.rows_with(*key).tolist() == scratch.rows_with(*key).tolist(), (op, key)
            for kind in KINDS:
                assert world.has(kind, probe).tolist() == scratch.has(kind, probe).tolist(), (op, kind)
    finally:
        world.close()


def test_a_rare_kind_is_not_rebuilt_when_only_shots_spawn_and_die():
    world = World(seed=2, border=Border.sized(100, 20), capacity=64)
    try:
        targets = [world.spawn(Target(), Health(), body=BodySpec(position=(10.0 * k + 5, 5.0))) for k in range(4)]
        world.spawn_many(40, lambda: (Shot(),), body=BodySpec(radius=0.1), positions=np.full((40, 2), 3.0))
        assert world.ids_with(Target).tolist() == targets
        assert world.has(Health, targets).all()
        builds = world.kinds.builds
        for step in range(5):  # shots come and go: the component index changes every time
            world.spawn_many_later(5, lambda: (Shot(),), body=BodySpec(radius=0.1), positions=np.full((5, 2), 4.0))
            world.delete_rows_later(np.arange(4 + step, 9 + step))  # shots only (the targets are rows 0-3)
            world.flush()
            assert world.ids_with(Target).tolist() == targets
            assert world.has(Health, targets).all()
            assert world.rows_with(Target).tolist() == world.rows_of(targets).tolist()
        assert world.kinds.builds == builds  # Target and Health kept throughout
        world.delete(targets[1])  # a target's own change: rebuilt
        assert world.ids_with(Target).tolist() == [targets[0], *targets[2:]]
        assert world.kinds.builds == builds + 1
        assert not world.has(Health, [targets[1]]).any()
    finally:
        world.close()
