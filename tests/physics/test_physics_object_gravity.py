"""Object gravity (Pop's cForceObjectGravity): a 1/d**2 pull toward a body, which may move."""
from __future__ import annotations

import math

import numpy as np
import pytest

from popecs.ecs.components import Name, tag
from popecs.physics import ForceSystem, ObjectGravity
from popecs.physics.reference import object_gravity_reference


def test_the_pull_falls_off_as_one_over_distance_squared(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("sun", ObjectGravity(target="entity", name="sun", intensity=2.0, min_distance=0.1))
    w.spawn(Name("sun"), body=dict(position=(0.0, 0.0), mass=30.0, fixed=True))
    ds = np.array([1.0, 2.0, 4.0, 8.0, 16.0])
    ids = w.spawn_many(len(ds), positions=np.stack([ds, np.zeros_like(ds)], axis=1), body=dict(forces=("sun",)))
    ForceSystem(w).process(1 / 120)
    acc = w.columns.force_acc[w.rows_of(ids)]
    np.testing.assert_allclose(acc[:, 0], -2.0 * 30.0 / ds**2, rtol=1e-14)  # G * M / d**2, toward the sun
    assert (acc[:, 1] == 0).all()
    np.testing.assert_allclose(acc[:-1, 0] / acc[1:, 0], 4.0, rtol=1e-14)  # twice as far, a quarter the pull


def test_it_follows_a_moving_body(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("sun", ObjectGravity(target="nearest", tag="Sun", intensity=1.0))
    sun = w.spawn(tag("Sun")(), body=dict(position=(-20.0, 0.0), velocity=(4.0, 0.0), mass=10.0, fixed=False,
                                          max_speed=10.0))
    planet = w.spawn(body=dict(position=(0.0, 5.0), forces=("sun",), max_speed=math.inf))
    for _ in range(10):
        sim.step(30)
        sun_now = w.columns.pos[w.row_of(sun)]
        p = w.columns.pos[w.row_of(planet)]
        acc = w.columns.force_acc[w.row_of(planet)]
        before = w.columns.prev_pos  # the force was worked out from the positions before this step's move
        to_sun = before[w.row_of(sun)] - before[w.row_of(planet)]
        assert acc @ to_sun / (np.hypot(*acc) * np.hypot(*to_sun)) == pytest.approx(1.0, abs=1e-12)
        assert np.hypot(*acc) == pytest.approx(10.0 / (to_sun @ to_sun), rel=1e-12)
        assert sun_now[0] > -20.0 + 1.0 and p[1] < 5.0  # the sun moved on, the planet fell toward it


def test_a_circular_orbit_stays_circular(make_sim):
    sim = make_sim()
    w = sim.world
    gm = 50.0
    w.add_force("sun", ObjectGravity(target="entity", name="sun", intensity=1.0))
    w.spawn(Name("sun"), body=dict(position=(0.0, 0.0), mass=gm, fixed=True))
    r = 6.0
    planet = w.spawn(body=dict(position=(r, 0.0), velocity=(0.0, math.sqrt(gm / r)), forces=("sun",),
                               max_speed=math.inf))
    period = 2 * math.pi * math.sqrt(r**3 / gm)
    radii = []
    for _ in range(int(period * 120)):
        sim.step(1)
        radii.append(math.dist(w.columns.pos[w.row_of(planet)], (0, 0)))
    # (symplectic Euler: the start is off by half a step, an ellipse within omega * dt of the circle, no drift)
    assert max(radii) == pytest.approx(r, rel=4e-3) and min(radii) == pytest.approx(r, rel=4e-3)
    assert math.dist(w.columns.pos[w.row_of(planet)], (r, 0)) < 0.2  # back where it started after one period


def test_bulk_equals_one_entity_and_the_numpy_reference(make_sim):
    sim = make_sim()
    w = sim.world
    force = ObjectGravity(target="nearest", tag="Planet", intensity=3.0, min_distance=0.7)
    w.add_force("pull", force)
    rng = np.random.default_rng(12)
    Planet = tag("Planet")
    planets = w.spawn_many(5, lambda: (Planet(),), positions=rng.uniform(-10, 10, (5, 2)),
                           body=dict(), columns={"mass": rng.uniform(1, 9, 5)})
    n = 300
    ids = w.spawn_many(n, positions=rng.uniform(-12, 12, (n, 2)), body=dict(forces=("pull",)))
    ForceSystem(w).process(1 / 120)
    cols = w.columns
    rows, prow = w.rows_of(ids), w.rows_of(planets)
    nearest = prow[np.argmin(np.hypot(*(cols.pos[rows][:, None, :] - cols.pos[prow][None, :, :]).transpose(2, 0, 1)),
                             axis=1)]
    want = object_gravity_reference(cols.pos[rows], cols.pos[nearest], cols.mass[nearest], np.ones(n, bool), 3.0, 0.7)
    bulk = cols.force_acc[rows].copy()
    np.testing.assert_array_equal(bulk, want)
    for entity, expected in zip(ids[:30], bulk[:30], strict=True):
        assert force.acceleration_of(w, entity) == tuple(expected)
