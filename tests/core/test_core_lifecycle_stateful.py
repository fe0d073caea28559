"""A hypothesis state machine: spawns, deletes (now and deferred), flushes and writes against a dict model."""
from hypothesis import settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, invariant, precondition, rule

from popecs.ecs import DeadEntityError, Health, World

coords = st.floats(-5, 5, allow_nan=False)


class LifecycleMachine(RuleBasedStateMachine):
    """The world must always hold exactly the model's entities, each with its own values."""

    def __init__(self) -> None:
        super().__init__()
        self.world = World(capacity=4)  # tiny capacity: growth happens too
        self.model: dict[int, tuple[float, float, float]] = {}
        self.pending: set[int] = set()
        self.handles = {}
        self.dead_handles = []

    @rule(x=coords, y=coords, r=st.floats(0.05, 2.0), hp=st.integers(0, 9))
    def spawn(self, x, y, r, hp):
        e = self.world.spawn(Health(value=hp), body=dict(position=(x, y), radius=r))
        assert e not in self.model
        self.model[e] = (x, y, r)
        self.handles[e] = self.world.body(e)

    @precondition(lambda self: self.model)
    @rule(data=st.data())
    def delete_now(self, data):
        e = data.draw(st.sampled_from(sorted(self.model)))
        self.world.delete(e)
        del self.model[e]
        self.pending.discard(e)
        self.dead_handles.append(self.handles.pop(e))

    @precondition(lambda self: self.model)
    @rule(data=st.data())
    def delete_later(self, data):
        e = data.draw(st.sampled_from(sorted(self.model)))
        self.world.delete_later(e)
        self.pending.add(e)

    @rule()
    def flush(self):
        self.world.flush()
        for e in self.pending:
            del self.model[e]
            self.dead_handles.append(self.handles.pop(e))
        self.pending.clear()

    @precondition(lambda self: self.model)
    @rule(data=st.data(), x=coords)
    def move(self, data, x):
        e = data.draw(st.sampled_from(sorted(self.model)))
        self.handles[e].position.x = x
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
    def dead_handles_refuse(self):
        for h in self.dead_handles[-3:]:
            try:
                _ = h.position.x
            except DeadEntityError:
                continue
            raise AssertionError(f"a deleted entity's handle still reads: {h}")


TestLifecycleMachine = LifecycleMachine.TestCase
TestLifecycleMachine.settings = settings(max_examples=60, stateful_step_count=60, deadline=None)
