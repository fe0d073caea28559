"""A hypothesis state machine: spawns, deletes (now and deferred), flushes and writes against a dict model.

Bulk spawns (``spawn_many``, ``spawn_many_later``) and bulk deletes
(``delete_rows_later``, ``delete_many_later``) run alongside the one-entity
forms; a flush compacts all queued deletes at once. The world's rows after a
flush must be a pure function of its state: a twin world given the same
requests with the deletes queued in the opposite order ends with the same
entity in every row. Bodies spawned in groups are packed (see
:mod:`popecs.ecs.packed`); changing one through esper unpacks it, and
esper's answers and the world's cached index arrays must follow either way.
"""
import esper
import numpy as np
from hypothesis import settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, invariant, precondition, rule

from popecs.ecs import DeadEntityError, Health, World, tag

coords = st.floats(-5, 5, allow_nan=False)
Mark = tag("Mark")


class LifecycleMachine(RuleBasedStateMachine):
    """The world must always hold exactly the model's entities, each with its own values."""

    def __init__(self) -> None:
        super().__init__()
        self.world = World(capacity=4)  # tiny capacity: growth happens too
        self.twin = World(capacity=4)   # same requests, deletes queued in reverse order
        self.twin_deletes: list[int] = []
        self.model: dict[int, tuple[float, float, float]] = {}
        self.pending: set[int] = set()
        self.handles = {}
        self.dead_handles = []
        self.queued_spawns: list[list] = []
        self.then_calls: list[list] = []
        self.no_health: set[int] = set()   # entities whose Health esper.remove_component took
        self.marked: set[int] = set()      # entities esper.add_component gave a Mark

    @rule(x=coords, y=coords, r=st.floats(0.05, 2.0), hp=st.integers(0, 9))
    def spawn(self, x, y, r, hp):
        e = self.world.spawn(Health(value=hp), body=dict(position=(x, y), radius=r))
        assert self.twin.spawn(Health(value=hp), body=dict(position=(x, y), radius=r)) == e
        assert e not in self.model
        self.model[e] = (x, y, r)
        self.handles[e] = self.world.body(e)

    @rule(points=st.lists(st.tuples(coords, coords, st.floats(0.05, 2.0)), max_size=20), later=st.booleans())
    def spawn_many(self, points, later):
        n = len(points)
        pos = np.array([p[:2] for p in points], dtype=float).reshape(n, 2)
        radii = np.array([p[2] for p in points], dtype=float)
        made = []
        for world in (self.world, self.twin):
            if later:
                world.spawn_many_later(n, lambda: (Health(value=1),), body=dict(), positions=pos,
                                       columns={"radius": radii}, then=made.append)
            else:
                made.append(world.spawn_many(n, lambda: (Health(value=1),), body=dict(), positions=pos,
                                             columns={"radius": radii}))
        if later:
            self.queued_spawns.append(points)
            return
        ids = made[0].tolist()
        assert made[1].tolist() == ids
        assert ids == sorted(ids) and not set(ids) & set(self.model)
        for e, (x, y, r) in zip(ids, points, strict=False):
            self.model[e] = (x, y, r)
            self.handles[e] = self.world.body(e)

    @rule(x=coords, y=coords, r=st.floats(0.05, 2.0), with_then=st.booleans())
    def spawn_later(self, x, y, r, with_then):
        made = []
        for world in (self.world, self.twin):
            world.spawn_later(Health(value=2), body=dict(position=(x, y), radius=r),
                              then=made.append if with_then else None)
        self.queued_spawns.append([(x, y, r)])
        self.then_calls.append(made)

    @precondition(lambda self: self.model)
    @rule(data=st.data())
    def delete_rows_later(self, data):
        picked = data.draw(st.lists(st.sampled_from(sorted(self.model)), max_size=8))
        self.world.delete_rows_later(self.world.rows_of(picked))
        self.twin_deletes.extend(picked)
        self.pending.update(picked)

    @precondition(lambda self: self.model)
    @rule(data=st.data())
    def delete_now(self, data):
        e = data.draw(st.sampled_from(sorted(self.model)))
        self.world.delete(e)
        self.twin.delete(e)
        if e in self.twin_deletes:
            self.twin_deletes = [d for d in self.twin_deletes if d != e]
        del self.model[e]
        self.no_health.discard(e)
        self.marked.discard(e)
        self.pending.discard(e)
        self.dead_handles.append(self.handles.pop(e))

    @precondition(lambda self: self.model)
    @rule(data=st.data())
    def delete_later(self, data):
        e = data.draw(st.sampled_from(sorted(self.model)))
        self.world.delete_later(e)
        self.twin_deletes.append(e)
        self.pending.add(e)

    @precondition(lambda self: self.model)
    @rule(data=st.data(), remove=st.booleans())
    def change_through_esper(self, data, remove):
        e = data.draw(st.sampled_from(sorted(self.model)))
        for world in (self.world, self.twin):
            world.activate()
            if remove and e not in self.no_health:
                assert esper.remove_component(e, Health) is not None
            elif not remove:
                esper.add_component(e, Mark())
        (self.no_health if remove else self.marked).add(e)

    @rule()
    def flush(self):
        before = self.world._spawn_queue[:]
        deleted, spawned = self.world.flush()
        self.twin.delete_many_later(self.twin_deletes[::-1])
        self.twin_deletes.clear()
        assert self.twin.flush() == (deleted, spawned)
        assert deleted == len(self.pending)
        assert spawned == sum(r.count for r in before)
        for e in self.pending:
            self.no_health.discard(e)
            self.marked.discard(e)
            del self.model[e]
            self.dead_handles.append(self.handles.pop(e))
        self.pending.clear()
        new_ids = sorted(set(self.world.entities()) - set(self.model))
        points = [p for batch in self.queued_spawns for p in batch]
        assert len(new_ids) == len(points)
        for e, (x, y, r) in zip(new_ids, points, strict=False):
            self.model[e] = (x, y, r)
            self.handles[e] = self.world.body(e)
        self.queued_spawns.clear()
        for made in self.then_calls:  # each spawn_later's then got its one new entity, in both worlds alike
            assert made == [] or (len(made) == 2 and made[0] == made[1] and made[0] in self.model)
        self.then_calls.clear()

    @precondition(lambda self: self.model)
    @rule(data=st.data(), x=coords)
    def move(self, data, x):
        e = data.draw(st.sampled_from(sorted(self.model)))
        self.handles[e].position.x = x
        self.twin.body(e).position.x = x
        _, y, r = self.model[e]
        self.model[e] = (x, y, r)

    @invariant()
    def world_matches_model(self):
        assert set(self.world.entities()) == set(self.model)
        assert len(self.world.columns) == len(self.model)
        for e, (x, y, r) in self.model.items():
            assert tuple(self.handles[e].position) == (x, y)
            assert self.handles[e].radius == r
            assert self.world.row_of(e) == self.handles[e].row

    @invariant()
    def esper_and_the_index_agree_with_the_model(self):
        healthy = sorted(set(self.model) - self.no_health)
        for world in (self.world, self.twin):
            world.activate()
            assert sorted(e for e, _ in esper.get_component(Health)) == healthy
            assert world.ids_with(Health).tolist() == healthy
            assert world.ids_with(Mark).tolist() == sorted(self.marked)
            assert world.rows_with(Health).tolist() == sorted(world.rows_of(healthy).tolist())
            assert world.entity_count() == len(self.model)
            for e in list(self.model)[:5]:
                assert esper.entity_exists(e) and world.has(Health, [e])[0] == (e not in self.no_health)

    @invariant()
    def rows_depend_only_on_the_state(self):
        assert self.twin.columns.entity.tolist() == self.world.columns.entity.tolist()
        assert np.array_equal(self.twin.columns.pos, self.world.columns.pos)

    @invariant()
    def dead_handles_refuse(self):
        for h in self.dead_handles[-3:]:
            try:
                _ = h.position.x
            except DeadEntityError:
                continue
            raise AssertionError(f"a deleted entity's handle still reads: {h}")


TestLifecycleMachine = LifecycleMachine.TestCase
TestLifecycleMachine.settings = settings(max_examples=60, stateful_step_count=60, deadline=None)
