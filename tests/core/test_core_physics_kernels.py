"""The compiled physics kernels give bit-identical results to the whole-column numpy forms they replace."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from popecs.ecs.columns import Columns
from popecs.physics import Border, Drag, Gravity, PointGravity, apply_edges
from popecs.physics.forces import Force
from popecs.physics.reference import age_reference, apply_edges_reference, integrate_reference

BORDER = Border(-3.0, -2.0, 7.0, 4.0)


def random_columns(seed: int, n: int, *, wild: bool = True) -> Columns:
    """``n`` bodies of every edge strategy, some fixed, some far outside, some with absurd speeds or forces."""
    rng = np.random.default_rng(seed)
    cols = Columns(max(16, n))
    values = {
        "pos": np.column_stack([rng.uniform(-6, 10, n), rng.uniform(-5, 7, n)]),
        "vel": rng.normal(0, 20, (n, 2)),
        "acc": rng.normal(0, 5, (n, 2)),
        "force_acc": rng.normal(0, 30, (n, 2)),
        "heading": rng.uniform(-3, 3, n),
        "radius": rng.choice([0.0, 0.3, 1.0, 6.0], n),    # 6: wider than the border's height
        "mass": rng.uniform(0.1, 3, n),
        "bounciness": rng.choice([0.0, 0.5, 0.9, 1.0], n),
        "max_speed": rng.choice([0.0, 3.0, 50.0, math.inf], n),
        "fixed": rng.random(n) < 0.1,
        "edge_x": rng.integers(0, 4, n).astype(np.int8),
        "edge_y": rng.integers(0, 4, n).astype(np.int8),
        "age": rng.uniform(0, 2, n),
        "lifetime": rng.choice([0.5, 1.0, math.inf], n),
        "forces": rng.integers(0, 8, n).astype(np.uint32),
    }
    if wild and n:
        k = rng.integers(0, n, max(1, n // 10))
        values["force_acc"][k] = rng.choice([1e300, -1e300, 1e160], (len(k), 2))  # overflow to inf
        values["vel"][k[: len(k) // 2]] = 1e200
    cols.append_many(np.arange(n), values)
    return cols


def same(a: np.ndarray, b: np.ndarray) -> bool:
    """Bit-identical arrays (NaNs equal, -0.0 told from 0.0)."""
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 300), st.sampled_from([1 / 120, 1 / 30, 0.5]))
def test_integrate_kernel_matches_the_numpy_reference(seed, n, dt):
    from popecs.physics import _kernels
    from popecs.physics.border import edge_bounds

    a, b = random_columns(seed, n), random_columns(seed, n)
    dead_ref = integrate_reference(a, BORDER, dt)
    dead = _kernels.integrate(n, b.pos, b.vel, b.acc, b.force_acc, b.prev_pos, b.heading, b.prev_heading,
                              b.max_speed, b.fixed, b.radius, b.bounciness, b.edge_x, b.edge_y, dt,
                              edge_bounds(BORDER))
    for name in ("pos", "vel", "prev_pos", "prev_heading"):
        assert same(a.column(name), b.column(name)), name
    assert dead.tolist() == dead_ref.tolist()


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 300))
def test_apply_edges_kernel_matches_the_numpy_reference(seed, n):
    a, b = random_columns(seed, n, wild=False), random_columns(seed, n, wild=False)
    dead_ref = apply_edges_reference(BORDER, a.pos, a.vel, a.radius, a.bounciness, a.edge_x, a.edge_y)
    dead = apply_edges(BORDER, b.pos, b.vel, b.radius, b.bounciness, b.edge_x, b.edge_y)
    assert same(a.pos, b.pos) and same(a.vel, b.vel)
    assert dead.tolist() == dead_ref.tolist()


def test_apply_edges_writes_back_to_arrays_that_are_not_contiguous():
    cols = random_columns(3, 50, wild=False)
    ref = random_columns(3, 50, wild=False)
    pos_f = np.asfortranarray(cols.pos)  # a copy laid out column-major: worked on as a copy, written back
    apply_edges(BORDER, pos_f, cols.vel, cols.radius, cols.bounciness, cols.edge_x, cols.edge_y)
    apply_edges_reference(BORDER, ref.pos, ref.vel, ref.radius, ref.bounciness, ref.edge_x, ref.edge_y)
    assert np.array_equal(pos_f, ref.pos) and np.array_equal(cols.vel, ref.vel)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 200))
def test_age_kernel_matches_the_numpy_reference(seed, n):
    from popecs.physics import _kernels

    a, b = random_columns(seed, n), random_columns(seed, n)
    expired_ref = age_reference(a, 0.25)
    expired = _kernels.age(b.age, b.lifetime, 0.25)
    assert same(a.age, b.age)
    assert expired.tolist() == expired_ref.tolist()


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 200), st.sampled_from([0.0, 1 / 120, 2.0]))
def test_compiled_forces_add_what_their_numpy_acceleration_gives(seed, n, dt):
    """Gravity and Drag's compiled add_to equals the generic path (acceleration() over the selected rows)."""
    for force in (Gravity(25.0, (-0.3, -1.0)), Drag(0.5, (1.5, -0.25)), Drag(40.0)):
        for flag in (np.uint32(1), np.uint32(4)):
            a, b = random_columns(seed, n, wild=False), random_columns(seed, n, wild=False)
            Force.add_to(force, a.force_acc, a, a.forces, flag, dt)  # the generic numpy form
            force.add_to(b.force_acc, b, b.forces, flag, dt)
            assert same(a.force_acc, b.force_acc), (force, flag)


def test_a_subclass_with_its_own_acceleration_is_honoured():
    class Stronger(Gravity):
        def acceleration(self, columns, rows, dt):
            return 2 * self._acc

    cols = random_columns(1, 20, wild=False)
    cols.force_acc[:] = 0.0
    Stronger(10.0).add_to(cols.force_acc, cols, np.full(20, 1, np.uint32), np.uint32(1), 0.1)
    assert np.allclose(cols.force_acc, [0.0, -20.0])


def test_point_gravity_keeps_its_numpy_form():
    cols = random_columns(2, 30, wild=False)
    cols.force_acc[:] = 0.0
    force = PointGravity(10.0, (1.0, 1.0))
    force.add_to(cols.force_acc, cols, np.full(30, 1, np.uint32), np.uint32(1), 0.1)
    assert np.array_equal(cols.force_acc, force.acceleration(cols, slice(None), 0.1))


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 200))
def test_force_system_equals_zeroing_then_adding_each_force(seed, n):
    """The first uniform force fused with the zeroing gives what zero-then-add gives, bit for bit."""
    from popecs.ecs import World
    from popecs.physics import ForceSystem

    world = World(seed=seed, border=BORDER)
    world.add_force("gravity", Gravity(25.0, (0.2, -1.0)))
    world.add_force("drag", Drag(0.7, (0.5, 0.0)))
    world.add_force("pull", PointGravity(3.0, (1.0, 1.0)))
    cols = world.columns
    source = random_columns(seed, n, wild=False)
    if n:
        world.spawn_many(n, body={"radius": 0.5})
        for name in ("pos", "vel", "mass", "forces"):
            cols.column(name)[:] = source.column(name)
    cols.force_acc[:] = 123.0  # stale values from a step before
    ForceSystem(world).process(1 / 60)
    want = np.zeros((n, 2))
    for bit, force in enumerate(world.forces.values()):
        Force.add_to(force, want, cols, cols.forces, np.uint32(1 << bit), 1 / 60)
    assert same(cols.force_acc, want)
