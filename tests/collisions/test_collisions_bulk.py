"""Bulk rule handlers (``bulk=True``): the same events as the one-pair form, as arrays; kinds from cached indexes."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.collisions import CollisionHandlerError, ContactEvents
from popecs.collisions.handlers import ContactTracker, classify_reference, pair_keys
from popecs.collisions.narrowphase import Contacts
from popecs.collisions.system import _contact_table, _oriented_table
from popecs.ecs import BodySpec, Player, tag
from popecs.physics import Gravity

Ball = tag("Ball")
Rock = tag("Rock")
Mark = tag("Mark")


def crowd(sim, seed: int = 3, n: int = 60):
    """Balls, rocks and a player jostling in a small box under gravity: many enters, stays and exits."""
    rng = np.random.default_rng(seed)
    world = sim.world
    world.add_force("gravity", Gravity(4.0))
    kinds = [Ball] * 40 + [Rock] * 19 + [Player]
    made = []
    for k in range(n):
        kind = kinds[k % len(kinds)]
        made.append(world.spawn(kind(), body=BodySpec(position=(rng.uniform(-8, 8), rng.uniform(-5, 5)),
                                                      velocity=tuple(rng.normal(0, 3, 2)), radius=rng.uniform(0.3, 0.8),
                                                      bounciness=0.9, forces=("gravity",), max_speed=20)))
    return made


class PairLog:
    """One-pair handler: records every call."""

    def __init__(self) -> None:
        self.seen: list[tuple] = []

    def __call__(self, world, contact) -> None:
        self.seen.append((world.step_count, contact.phase, contact.entity_a, contact.entity_b,
                          round(contact.normal[0], 12), round(contact.normal[1], 12), round(contact.depth, 12)))


class BulkLog:
    """Bulk handler: records every event of every batch, and the batches."""

    def __init__(self) -> None:
        self.seen: list[tuple] = []
        self.batches: list[ContactEvents] = []

    def __call__(self, world, events: ContactEvents) -> None:
        self.batches.append(events)
        for k in range(len(events)):
            self.seen.append((world.step_count, events.phase, int(events.entity_a[k]), int(events.entity_b[k]),
                              round(float(events.normal[k, 0]), 12), round(float(events.normal[k, 1]), 12),
                              round(float(events.depth[k]), 12)))


RULES = [(Ball, Ball, "enter"), (Ball, Ball, "stay"), (Ball, Ball, "exit"), (Rock, Ball, "enter"),
         (Ball, Rock, "stay"), (Player, Ball, "enter"), (Ball, Player, "exit"), (Rock, Rock, "stay")]


def run_crowd(make_sim, bulk: bool, steps: int = 240):
    sim = make_sim()
    crowd(sim)
    logs = []
    for a, b, phase in RULES:
        log = BulkLog() if bulk else PairLog()
        sim.collisions.on(a, b, log, phase=phase, bulk=bulk)
        logs.append(log)
    sim.step(steps)
    return sim, logs


def test_bulk_rules_get_exactly_the_events_the_one_pair_rules_get(make_sim):
    pair_sim, pair_logs = run_crowd(make_sim, bulk=False)
    bulk_sim, bulk_logs = run_crowd(make_sim, bulk=True)
    for (a, b, phase), pair, bulk in zip(RULES, pair_logs, bulk_logs, strict=True):
        assert bulk.seen == pair.seen, f"{a.__name__}-{b.__name__} {phase}"
    assert sum(len(p.seen) for p in pair_logs) > 100
    assert {s[1] for p in pair_logs for s in p.seen} == {"enter", "stay", "exit"}
    for name in ("pos", "vel"):
        np.testing.assert_array_equal(pair_sim.world.columns.column(name), bulk_sim.world.columns.column(name))
    # one call per rule and step, never an empty batch
    assert all(len(batch) > 0 for log in bulk_logs for batch in log.batches)
    steps = [log.seen[k][0] for log in bulk_logs for k in range(len(log.seen))]
    assert max(len(log.batches) for log in bulk_logs) <= 240 and len(steps) > 100


def test_a_batch_is_arrays_in_the_registered_order_with_rows_normals_and_depths(make_sim):
    sim = make_sim()
    rock = sim.world.spawn(Rock(), body=BodySpec(position=(0.0, 0.0), radius=0.5))
    balls = [sim.world.spawn(Ball(), body=BodySpec(position=(x, 0.0), radius=0.5)) for x in (0.8, -0.6)]
    got: list[ContactEvents] = []
    sim.collisions.on(Ball, Rock, lambda world, events: got.append(events), bulk=True)
    sim.step()
    (events,) = got
    assert len(events) == 2 and events.phase == "enter" and events.type_a is Ball and events.type_b is Rock
    assert events.entity_a.tolist() == balls and events.entity_b.tolist() == [rock, rock]  # by pair key
    assert events.row_a.tolist() == [sim.world.row_of(b) for b in balls]
    assert events.row_b.tolist() == [sim.world.row_of(rock)] * 2
    np.testing.assert_allclose(events.normal, [[-1.0, 0.0], [1.0, 0.0]])  # from the ball to the rock
    np.testing.assert_allclose(events.depth, [0.2, 0.4])
    with pytest.raises(ValueError):
        events.entity_a[0] = 99  # read-only: a handler cannot corrupt another rule's batch
    first = events[0]
    assert (first.entity_a, first.entity_b, first.phase) == (balls[0], rock, "enter")
    assert [c.entity_a for c in events] == balls
    assert len(events.select(events.depth > 0.3)) == 1
    assert sim.collisions.stats.handler_calls == 1


def test_a_bulk_batch_leaves_out_entities_an_earlier_rule_deleted(make_sim):
    sim = make_sim()
    player = sim.world.spawn(Player(), body=BodySpec(position=(0, 0), radius=0.6, absorber=True))
    balls = [sim.world.spawn(Ball(), body=BodySpec(position=(0.5 * (k + 1), 0), radius=0.5)) for k in range(2)]
    sim.collisions.on(Player, Ball, lambda world, c: world.delete_later(balls[0]) if c.entity_b == balls[0] else None)
    later = BulkLog()
    sim.collisions.on(Player, Ball, later, bulk=True)
    sim.step()
    assert [s[3] for s in later.seen] == [balls[1]]
    assert not sim.world.exists(balls[0]) and sim.world.exists(player)


def test_a_raising_bulk_handler_names_the_rule_and_batch_and_later_rules_fire_next_step(make_sim):
    def world_with(raising: bool):
        sim = make_sim(separation=0.5)  # half of each overlap left: the pairs still touch on the next step
        sim.world.spawn(Ball(), body=BodySpec(position=(0, 0), velocity=(1, 0), radius=0.5))
        sim.world.spawn(Ball(), body=BodySpec(position=(0.8, 0), radius=0.5))
        sim.world.spawn(Rock(), body=BodySpec(position=(-0.8, 0), radius=0.5))
        rocks = BulkLog()

        def boom(world, events):
            if raising:
                raise KeyError("no such thing")

        sim.collisions.on(Ball, Ball, boom, bulk=True)
        sim.collisions.on(Ball, Rock, rocks, bulk=True)
        return sim, rocks

    sim, rocks = world_with(True)
    twin, twin_rocks = world_with(False)
    with pytest.raises(CollisionHandlerError) as info:
        sim.step()
    err = info.value
    assert isinstance(err.__cause__, KeyError)
    assert (err.type_a, err.type_b, err.phase) == (Ball, Ball, "enter")
    assert isinstance(err.events, ContactEvents) and len(err.events) == 1
    assert (err.entity_a, err.entity_b) == (int(err.events.entity_a[0]), int(err.events.entity_b[0]))
    for word in ("bulk handler", "boom", "Ball", "enter", "1 events", f"entity {err.entity_a}", "no such thing"):
        assert word in str(err)
    twin.step()
    for name in ("pos", "vel"):  # the step closed: the physics is the twin's
        np.testing.assert_array_equal(sim.world.columns.column(name), twin.world.columns.column(name))
    assert rocks.seen == [] and len(twin_rocks.seen) == 1
    sim.collisions.process(1 / 120)  # the Ball-Rock enter was put back: it fires now
    assert [s[1:4] for s in rocks.seen] == [s[1:4] for s in twin_rocks.seen]


def test_kinds_come_from_a_cached_index_rebuilt_when_components_change(make_sim, monkeypatch):
    sim = make_sim()
    a = sim.world.spawn(Ball(), body=BodySpec(position=(0, 0), radius=0.5))
    b = sim.world.spawn(Rock(), body=BodySpec(position=(0.5, 0), radius=0.5))
    log = BulkLog()
    sim.collisions.on(Mark, Rock, log, phase="stay", bulk=True)
    calls = []
    real = sim.world.kinds._members
    monkeypatch.setattr(sim.world.kinds, "_members", lambda t: calls.append(t) or real(t))
    assert sim.collisions.kinds is sim.world.kinds  # the collision system asks the world's index
    sim.step(10)
    assert log.seen == [] and calls.count(Mark) == 1 and calls.count(Rock) <= 1  # looked up once, not per step
    sim.world.activate()
    import esper

    esper.add_component(a, Mark())  # the index changes: the next step sees the Mark
    sim.step(3)
    assert [s[2:4] for s in log.seen] == [(a, b)] * 3
    assert calls.count(Mark) == 2


def test_kind_index_answers_membership_and_rows_without_python_loops(make_sim):
    sim = make_sim()
    ids = [sim.world.spawn(Ball() if k % 3 else Rock(), body=BodySpec(position=(k, 0), radius=0.1))
           for k in range(10)]
    index = sim.world.kinds
    sim.world.activate()
    query = np.array([*ids, 10_000], dtype=np.int64)
    assert index.has(Ball, query).tolist() == [bool(k % 3) for k in range(10)] + [False]
    np.testing.assert_array_equal(index.ids_with(Rock), [ids[k] for k in range(10) if k % 3 == 0])
    assert sim.world.rows_of(query, missing=-1).tolist() == [*range(10), -1]
    sim.world.delete(ids[0])  # the last row moves into row 0: the rows follow
    assert sim.world.rows_of(query, missing=-1).tolist() == [-1, *range(1, 9), 0, -1]
    assert not index.has(Rock, query[:1]).any()


def _random_contacts(seed: int, n_rows: int = 400, m: int = 900, skin: float = 0.05):
    """A shuffled entity column, unique contact pairs with depths around 0, and an active set half from them."""
    rng = np.random.default_rng(seed)
    entity = rng.permutation(np.arange(1, 3 * n_rows))[:n_rows].astype(np.int64)
    pairs = {tuple(sorted(p)) for p in rng.integers(0, n_rows, (3 * m, 2)).tolist() if p[0] != p[1]}
    chosen = np.array(sorted(pairs), dtype=np.intp)[rng.permutation(len(pairs))[:m]]
    ci, cj = chosen[:, 0].copy(), chosen[:, 1].copy()
    depth = rng.uniform(-2 * skin, skin, m)
    overlapping = depth > 0
    keys = pair_keys(entity[ci], entity[cj])
    stale = (rng.integers(1, 1000, 50).astype(np.int64) << 32) | rng.integers(1000, 2000, 50)
    active = np.unique(np.concatenate([keys[rng.random(m) < 0.5], stale]))
    angle = rng.uniform(0, 2 * np.pi, m)
    normal = np.column_stack([np.cos(angle), np.sin(angle)])
    normal[:5] = [[0.0, 1.0], [1.0, 0.0], [0.0, -1.0], [-0.0, 0.5], [0.5, 0.0]]  # zeros: -0.0 must match too
    return entity, ci, cj, overlapping, depth, skin, active, normal


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_compiled_classify_matches_the_numpy_reference(seed):
    entity, ci, cj, overlapping, depth, skin, active, _ = _random_contacts(seed)
    fast, ref = ContactTracker(), ContactTracker()
    fast.active, ref.active = active.copy(), active.copy()
    got = fast.classify(entity, ci, cj, overlapping, depth, skin)
    want = classify_reference(ref, entity, ci, cj, overlapping, depth, skin)
    for name, g, w in zip(("keys", "entered", "stayed", "exited"), got, want, strict=True):
        assert g.dtype == w.dtype or name in ("entered", "stayed"), name
        np.testing.assert_array_equal(g, w, err_msg=name)
    np.testing.assert_array_equal(fast.active, ref.active)
    assert len(got[1]) and len(got[2]) and len(got[3])  # the case exercises every phase
    got2 = fast.classify(entity, ci, cj, overlapping, depth, skin)  # and a second step from there
    want2 = classify_reference(ref, entity, ci, cj, overlapping, depth, skin)
    for g, w in zip(got2, want2, strict=True):
        np.testing.assert_array_equal(g, w)


def test_compiled_contact_table_matches_the_numpy_reference():
    entity, ci, cj, overlapping, depth, _skin, _active, normal = _random_contacts(7)
    contacts = Contacts(ci, cj, normal, depth)
    keys = pair_keys(entity[ci], entity[cj])
    at = np.flatnonzero(overlapping)[::2]
    fast = _oriented_table("stay", entity, ci, cj, contacts, keys, at)
    ref = _contact_table("stay", contacts, entity[ci], entity[cj], keys, at)
    for name in ("lo", "hi", "row_lo", "row_hi", "normal", "depth", "key"):
        g, w = getattr(fast, name), getattr(ref, name)
        np.testing.assert_array_equal(g, w, err_msg=name)
        if g.dtype.kind == "f":
            np.testing.assert_array_equal(np.signbit(g), np.signbit(w), err_msg=name)
    assert (fast.lo < fast.hi).all()


def test_same_kind_rule_takes_only_its_kind_when_not_every_body_has_it(make_sim):
    sim = make_sim()
    world = sim.world
    ids = [world.spawn(Ball(), body=BodySpec(position=(0.6 * k, 0), radius=0.5)) for k in range(6)]
    log = BulkLog()
    sim.collisions.on(Ball, Ball, log, phase="stay", bulk=True)
    sim.step(2)
    assert {s[2:4] for s in log.seen} == {(ids[k], ids[k + 1]) for k in range(5)}  # every body a Ball: fast path
    assert world.kinds.every_body(Ball)
    rock = world.spawn(Rock(), body=BodySpec(position=(0.6 * 2, 0.3), radius=0.5))  # one body that is not a Ball
    log.seen.clear()
    sim.step(2)
    assert not world.kinds.every_body(Ball)
    assert log.seen and all(rock not in s[2:4] for s in log.seen)
    assert {s[2:4] for s in log.seen} >= {(ids[k], ids[k + 1]) for k in range(5)}
