"""Physical response: velocity exchange, fixed/absorber bodies, momentum, push-apart, coincident centres."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from popecs.collisions import brute_force_pairs, circle_contacts, resolve
from popecs.ecs import BodySpec


RADIUS = np.array([0.5, 0.5])


def _resolve_all(pos, vel, mass, bounce, immovable):
    """Find the overlapping pairs by brute force and resolve them."""
    i, j = brute_force_pairs(pos, RADIUS)
    c = circle_contacts(pos, RADIUS, i, j)
    resolve(pos, vel, mass, bounce, immovable, c.select(c.depth > 0))


def two_bodies(x0=-0.45, x1=0.45, v0=1.0, v1=-1.0, m0=1.0, m1=1.0, b0=1.0, b1=1.0, fixed=(False, False)):
    pos = np.array([[x0, 0.0], [x1, 0.0]])
    vel = np.array([[v0, 0.0], [v1, 0.0]])
    return pos, vel, np.array([m0, m1]), np.array([b0, b1]), np.array(fixed)


def test_equal_masses_head_on_swap_velocities():
    pos, vel, m, b, imm = two_bodies()
    _resolve_all(pos, vel, m, b, imm)
    np.testing.assert_allclose(vel, [[-1.0, 0.0], [1.0, 0.0]])


def test_equal_masses_swap_in_a_real_world(make_sim):
    sim = make_sim()
    a = sim.world.spawn(body=BodySpec(position=(-1, 0), velocity=(2, 0), radius=0.5, mass=1, max_speed=10))
    b = sim.world.spawn(body=BodySpec(position=(1, 0), velocity=(-1, 0), radius=0.5, mass=1, max_speed=10))
    for _ in range(200):
        sim.step()
        if sim.collisions.stats.physical:
            break
    assert sim.collisions.stats.physical == 1
    assert sim.world.velocity(a).x == pytest.approx(-1.0)
    assert sim.world.velocity(b).x == pytest.approx(2.0)


def test_fixed_body_reflects_the_other_and_keeps_still():
    pos, vel, m, b, imm = two_bodies(v0=1.0, v1=0.0, m1=1e-3, fixed=(False, True))
    _resolve_all(pos, vel, m, b, imm)
    np.testing.assert_allclose(vel, [[-1.0, 0.0], [0.0, 0.0]])
    assert pos[1, 0] == 0.45  # the fixed body is not pushed either
    assert pos[0, 0] == pytest.approx(-0.55)


def test_absorber_keeps_its_velocity():
    pos, vel, m, b, imm = two_bodies(v0=1.0, v1=-0.5, fixed=(False, True))
    _resolve_all(pos, vel, m, b, imm)
    assert vel[1, 0] == -0.5
    assert vel[0, 0] == pytest.approx(-2.0)  # reflected off an infinite mass moving at -0.5


def test_absorber_keeps_its_velocity_in_a_real_world(make_sim):
    """Through the collision system: an absorber (BodySpec.absorber) is not slowed, yet it still moves."""
    sim = make_sim()
    ball = sim.world.spawn(body=BodySpec(position=(-1, 0), velocity=(1, 0), radius=0.5, mass=1, max_speed=10))
    wall = sim.world.spawn(body=BodySpec(position=(1, 0), velocity=(-0.5, 0), radius=0.5, mass=1, max_speed=10,
                                         absorber=True))
    for _ in range(200):
        sim.step()
        if sim.collisions.stats.physical:
            break
    assert sim.collisions.stats.physical == 1
    # equal masses would swap velocities (the ball -0.5, the absorber +1); an absorber counts as infinite mass
    assert sim.world.velocity(wall).x == pytest.approx(-0.5)
    assert sim.world.velocity(ball).x == pytest.approx(-2.0)
    x0 = sim.world.body(wall).position.x
    sim.step(12)
    assert sim.world.body(wall).position.x == pytest.approx(x0 - 0.5 * 12 / 120), "an absorber is not fixed: it moves"


def test_two_immovable_bodies_do_nothing():
    pos, vel, m, b, imm = two_bodies(fixed=(True, True))
    before = pos.copy(), vel.copy()
    _resolve_all(pos, vel, m, b, imm)
    np.testing.assert_array_equal(pos, before[0])
    np.testing.assert_array_equal(vel, before[1])


def test_restitution_is_the_product_of_bounciness():
    pos, vel, m, b, imm = two_bodies(v0=1.0, v1=-1.0, b0=0.5, b1=0.8)
    _resolve_all(pos, vel, m, b, imm)
    rel_after = vel[1, 0] - vel[0, 0]
    assert rel_after == pytest.approx(0.4 * 2.0)
    assert vel.sum() == pytest.approx(0.0)


def test_separating_pairs_get_no_impulse():
    pos, vel, m, b, imm = two_bodies(v0=-1.0, v1=1.0)
    _resolve_all(pos, vel, m, b, imm)
    np.testing.assert_array_equal(vel, [[-1.0, 0.0], [1.0, 0.0]])


def test_coincident_centres_give_no_nan_and_separate():
    pos = np.zeros((3, 2))
    vel = np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]])
    radius = np.full(3, 0.5)
    i, j = brute_force_pairs(pos, radius)
    c = circle_contacts(pos, radius, i, j)
    assert len(c) == 3
    assert np.isfinite(c.normal).all() and np.isfinite(c.depth).all()
    np.testing.assert_array_equal(c.normal, [[1.0, 0.0]] * 3)
    resolve(pos, vel, np.ones(3), np.ones(3), np.zeros(3, bool), c)
    assert np.isfinite(pos).all() and np.isfinite(vel).all()
    assert np.ptp(pos[:, 0]) > 0


@settings(max_examples=60, deadline=None)
@given(n=st.integers(2, 60), seed=st.integers(0, 2**31 - 1), bounce=st.floats(0, 1))
def test_momentum_is_conserved_for_free_pairs(n, seed, bounce):
    rng = np.random.default_rng(seed)
    pos = rng.uniform(-2, 2, (n, 2))
    vel = rng.normal(0, 3, (n, 2))
    mass = rng.uniform(0.1, 10, n)
    radius = rng.uniform(0.2, 0.8, n)
    before = (mass[:, None] * vel).sum(axis=0)
    i, j = brute_force_pairs(pos, radius)
    c = circle_contacts(pos, radius, i, j)
    resolve(pos, vel, mass, np.full(n, bounce), np.zeros(n, bool), c.select(c.depth > 0))
    after = (mass[:, None] * vel).sum(axis=0)
    np.testing.assert_allclose(after, before, atol=1e-9 * (1 + np.abs(mass[:, None] * vel).sum()))
    assert np.isfinite(pos).all()


def test_push_apart_resolves_a_single_overlap_by_inverse_mass():
    pos, vel, m, b, imm = two_bodies(x0=-0.2, x1=0.2, v0=0.0, v1=0.0, m0=1.0, m1=3.0)
    _resolve_all(pos, vel, m, b, imm)
    assert pos[1, 0] - pos[0, 0] == pytest.approx(1.0)
    assert pos[0, 0] == pytest.approx(-0.2 - 0.6 * 0.75)  # the light body moves three times as far
    assert pos[1, 0] == pytest.approx(0.2 + 0.6 * 0.25)


def test_a_heap_of_overlapping_bodies_spreads_out(make_sim):
    sim = make_sim()
    rng = np.random.default_rng(3)
    for p in rng.uniform(-1.5, 1.5, (40, 2)):
        sim.world.spawn(body=BodySpec(position=tuple(p), radius=0.5, bounciness=0.5, max_speed=20))
    cols = sim.world.columns

    def worst_overlap():
        i, j = brute_force_pairs(cols.pos, cols.radius)
        c = circle_contacts(cols.pos, cols.radius, i, j)
        return float(c.depth.max(initial=0.0))

    start = worst_overlap()
    assert start > 0.5
    sim.step(120)
    assert worst_overlap() < 0.05 * start
    assert np.isfinite(cols.pos).all() and np.isfinite(cols.vel).all()
