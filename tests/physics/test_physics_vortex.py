"""The vortex force (Pop's cForceVortex): bodies swirl around the centre, the way the spiral angle says."""
from __future__ import annotations

import math

import numpy as np
import pytest

from popecs.physics import ForceSystem, Vortex


def angular_momentum(world, rows, center):
    cols = world.columns
    r = cols.pos[rows] - center
    return cols.mass[rows] * (r[:, 0] * cols.vel[rows, 1] - r[:, 1] * cols.vel[rows, 0])


def spawn_ring(world, n, radius, center, force):
    angles = np.linspace(0, 2 * np.pi, n, endpoint=False)
    pos = np.stack([np.cos(angles), np.sin(angles)], axis=1) * radius + center
    return world.rows_of(world.spawn_many(n, positions=pos, body=dict(forces=(force,), max_speed=math.inf)))


@pytest.mark.parametrize(("angle", "sense"), [(0.6 * math.pi, 1), (0.5 * math.pi, 1), (-0.5 * math.pi, -1),
                                              (-0.6 * math.pi, -1)])
def test_angular_momentum_about_the_centre_grows_in_the_spiral_angles_sense(make_sim, angle, sense):
    sim = make_sim()
    w = sim.world
    center = np.array([3.0, -2.0])
    w.add_force("swirl", Vortex(strength=0.5, spiral_angle=angle, center=tuple(center), spin=1.0))
    rows = spawn_ring(w, 24, 5.0, center, "swirl")
    history = []
    for _ in range(5):
        sim.step(60)
        history.append(angular_momentum(w, rows, center))
    history = np.array(history) * sense
    assert (history > 0).all()  # from rest, the swirl gives every body angular momentum of the angle's sense
    if abs(angle) == 0.5 * math.pi:  # a pure swirl keeps the radius: it grows toward m * spin * r**2 ...
        assert (np.diff(history, axis=0) > 0).all()
        assert (history < 25.0).all()
    else:  # ... an inward spiral loses radius, so it peaks and falls (the sense stays)
        assert history[0].min() > 0.5


def test_at_a_quarter_turn_bodies_end_up_circling_at_spin_times_radius(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("swirl", Vortex(strength=5.0, spiral_angle=math.pi / 2, spin=0.8))
    rows = spawn_ring(w, 12, 4.0, np.zeros(2), "swirl")
    sim.step(1200)
    r = np.hypot(*w.columns.pos[rows].T)
    speed = np.hypot(*w.columns.vel[rows].T)
    np.testing.assert_allclose(speed, 0.8 * r, rtol=1e-2)  # the wind's speed there, counter-clockwise
    assert (angular_momentum(w, rows, np.zeros(2)) > 0).all()


def test_inward_and_outward_spirals(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("in", Vortex(strength=2.0, spiral_angle=0.75 * math.pi))
    w.add_force("out", Vortex(strength=2.0, spiral_angle=0.25 * math.pi))
    a = w.spawn(body=dict(position=(5.0, 0.0), forces=("in",), max_speed=math.inf))
    b = w.spawn(body=dict(position=(5.0, 0.0), forces=("out",), max_speed=math.inf))
    sim.step(240)
    assert math.dist(w.columns.pos[w.row_of(a)], (0, 0)) < 5.0 < math.dist(w.columns.pos[w.row_of(b)], (0, 0))


def test_the_compiled_pass_equals_the_numpy_form_and_one_entity(make_sim):
    sim = make_sim()
    w = sim.world
    force = Vortex(strength=1.3, spiral_angle=2.0, center=(1.0, 1.0), spin=0.7)
    w.add_force("swirl", force)
    rng = np.random.default_rng(4)
    n = 500
    ids = w.spawn_many(n, positions=rng.uniform(-30, 30, (n, 2)), velocities=rng.normal(0, 3, (n, 2)),
                       body=dict(forces=("swirl",)), columns={"mass": rng.uniform(0.01, 5.0, n)})
    dt = 1 / 120
    ForceSystem(w).process(dt)
    rows = w.rows_of(ids)
    bulk = w.columns.force_acc[rows].copy()
    np.testing.assert_array_equal(bulk, force.acceleration(w.columns, rows, dt))
    for entity, expected in zip(ids[:30], bulk[:30], strict=True):
        assert force.acceleration_of(w, entity, dt) == tuple(expected)
