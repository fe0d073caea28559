"""The spring force: oscillates at sqrt(k/m), damps, snaps like Pop's rod, and links chains (worms)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from popecs.ecs.components import Player
from popecs.physics import ForceSystem, Seek, Spring, link_chain
from popecs.physics.reference import spring_reference


def crossings(xs: np.ndarray, dt: float) -> np.ndarray:
    """Times where ``xs`` crosses zero upward (linear interpolation between steps)."""
    i = np.flatnonzero((xs[:-1] < 0) & (xs[1:] >= 0))
    return (i + xs[i] / (xs[i] - xs[i + 1])) * dt


@pytest.mark.parametrize(("k", "m"), [(4.0, 1.0), (9.0, 2.0), (1.0, 0.25)])
def test_a_spring_oscillates_at_sqrt_k_over_m(make_sim, k, m):
    sim = make_sim()
    w = sim.world
    w.add_force("spring", Spring(target="point", point=(0.0, 0.0), stiffness=k, rest_length=2.0))
    e = w.spawn(body=dict(position=(3.0, 0.0), mass=m, forces=("spring",), max_speed=math.inf))
    dt = 1 / 240
    xs = []
    for _ in range(int(6 * 2 * math.pi * math.sqrt(m / k) / dt)):  # about six periods
        sim.step(1, dt)
        xs.append(w.columns.pos[w.row_of(e)][0] - 2.0)  # displacement from the rest length
    ups = crossings(np.array(xs), dt)
    assert len(ups) >= 5
    period = float(np.mean(np.diff(ups)))
    assert period == pytest.approx(2 * math.pi * math.sqrt(m / k), rel=2e-3)
    assert max(xs) == pytest.approx(1.0, rel=1e-2)  # no damping: the amplitude stays


def test_damping_makes_it_settle_at_the_rest_length(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("spring", Spring(target="point", point=(0.0, 0.0), stiffness=4.0, rest_length=2.0, damping=1.5))
    e = w.spawn(body=dict(position=(0.0, 5.0), forces=("spring",)))
    sim.step(1200)
    assert math.dist(w.columns.pos[w.row_of(e)], (0, 0)) == pytest.approx(2.0, abs=1e-3)
    assert np.hypot(*w.columns.vel[w.row_of(e)]) < 1e-3


def test_a_rod_never_lets_the_body_closer_than_its_length(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("rod", Spring(target="point", point=(0.0, 0.0), stiffness=1.0, rest_length=2.0, rod=True))
    e = w.spawn(body=dict(position=(0.5, 0.0), forces=("rod",)))
    ForceSystem(w).process(1 / 120)
    assert tuple(w.columns.pos[w.row_of(e)]) == (2.0, 0.0)  # put back at the rod's length ...
    assert tuple(w.columns.force_acc[w.row_of(e)]) == (0.0, 0.0)  # ... with no pull that step


def test_a_chain_follows_its_leader_each_link_near_its_rest_length(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("lead", Seek(intensity=4.0))
    w.add_force("link", Spring(target="chain", stiffness=40.0, rest_length=0.5, damping=4.0))
    w.spawn(Player(), body=dict(position=(30.0, 10.0), fixed=True))
    leader = w.spawn(body=dict(position=(0.0, 0.0), forces=("lead",), max_speed=2.0))
    segments = w.spawn_many(9, positions=np.stack([-0.5 * np.arange(1, 10), np.zeros(9)], axis=1),
                            body=dict(forces=("link",), max_speed=20.0))
    ids = np.concatenate([[leader], segments])
    link_chain(w, ids)
    assert list(w.columns.column("target_entity")[w.rows_of(ids)]) == [-1, *ids[:-1]]
    sim.step(600)
    pos = w.columns.pos[w.rows_of(ids)]
    assert math.dist(pos[0], (30, 10)) < math.dist((0, 0), (30, 10)) - 5  # the leader went toward the player
    gaps = np.hypot(*np.diff(pos, axis=0).T)
    assert np.all(np.abs(gaps - 0.5) < 0.2), gaps  # and every segment followed, one rest length behind the next


def test_bulk_equals_one_entity_and_the_numpy_reference(make_sim):
    sim = make_sim()
    w = sim.world
    force = Spring(stiffness=3.0, rest_length=1.5, damping=0.7)
    w.add_force("spring", force)
    w.spawn(Player(), body=dict(position=(1.0, 2.0), velocity=(0.5, -1.0)))
    rng = np.random.default_rng(8)
    n = 300
    ids = w.spawn_many(n, positions=rng.uniform(-10, 10, (n, 2)), velocities=rng.normal(0, 2, (n, 2)),
                       body=dict(forces=("spring",)), columns={"mass": rng.uniform(0.1, 3.0, n)})
    ForceSystem(w).process(1 / 120)
    cols = w.columns
    rows = w.rows_of(ids)
    bulk = cols.force_acc[rows].copy()
    want = spring_reference(cols.pos[rows], cols.vel[rows], cols.mass[rows], np.broadcast_to(cols.pos[0], (n, 2)),
                            np.broadcast_to(cols.vel[0], (n, 2)), np.ones(n, bool), 3.0, 1.5, 0.7)
    np.testing.assert_array_equal(bulk, want)
    for entity, expected in zip(ids[:30], bulk[:30], strict=True):
        assert force.acceleration_of(w, entity) == tuple(expected)
