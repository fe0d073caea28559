"""The compiled broadphase and narrowphase against their numpy references, and their order's independence of history."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from popecs.collisions import SweepBroadphase, brute_force_pairs, candidate_pairs, circle_contacts, collisions_of
from popecs.collisions import _kernels
from popecs.collisions.broadphase import MAX_GROUPS, MAX_LARGE
from popecs.collisions.narrowphase import circle_contacts_reference


def as_set(i, j):
    return set(zip(np.asarray(i).tolist(), np.asarray(j).tolist(), strict=True))


def scene(seed, n, width=60.0, height=12.0, rmin=0.3, rmax=0.8):
    rng = np.random.default_rng(seed)
    pos = np.column_stack([rng.uniform(0, width, n), rng.uniform(0, height, n)])
    return pos, rng.uniform(rmin, rmax, n)


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 300), st.sampled_from([0.0, 0.01, 0.3]),
       st.booleans())
def test_kernel_contacts_equal_the_numpy_reference_exactly(seed, n, skin, ties):
    """Same pairs kept, same order, bit-identical normals and depths (coincident centres included)."""
    pos, radius = scene(seed, n, width=20.0, height=8.0)
    if ties and n > 4:
        pos[1] = pos[0]  # coincident centres: the (1, 0) normal
        pos[3, 0] = pos[2, 0]
    i, j = brute_force_pairs(pos, radius, margin=2 * skin)
    got = circle_contacts(pos, radius, i, j, skin=skin)
    want = circle_contacts_reference(pos, radius, i, j, skin=skin)
    assert got.i.tolist() == want.i.tolist() and got.j.tolist() == want.j.tolist()
    assert got.normal.tobytes() == want.normal.tobytes()
    assert got.depth.tobytes() == want.depth.tobytes()


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(2, 200))
def test_wrapped_kernel_contacts_equal_the_minimum_image_reference(seed, n):
    """The kernel's own minimum image (both bodies wrapping on an axis) equals the numpy shortener."""
    from popecs.collisions.wrap import minimum_image
    from popecs.physics import WRAP, Border

    rng = np.random.default_rng(seed)
    border = Border(0.0, 0.0, 10.0, 6.0)
    pos = np.column_stack([rng.uniform(0, 10, n), rng.uniform(0, 6, n)])
    radius = rng.uniform(0.2, 0.9, n)
    ex = rng.choice(np.array([WRAP, 0], dtype=np.int8), n)
    ey = rng.choice(np.array([WRAP, 0], dtype=np.int8), n)
    i, j = np.triu_indices(n, 1)
    i, j = i.astype(np.intp), j.astype(np.intp)

    def shorten(d, a, b):
        minimum_image(border, d, (ex[a] == WRAP) & (ex[b] == WRAP), (ey[a] == WRAP) & (ey[b] == WRAP))

    want = circle_contacts_reference(pos, radius, i, j, skin=0.05, shorten=shorten)
    ci, cj, normal, depth, overlapping = _kernels.circle_contacts(pos, radius, i, j, 0.05, True, ex, ey, WRAP,
                                                                  border.width, border.height)
    assert ci.tolist() == want.i.tolist() and cj.tolist() == want.j.tolist()
    assert normal.tobytes() == want.normal.tobytes() and depth.tobytes() == want.depth.tobytes()
    assert overlapping == int((want.depth > 0).sum())


def test_the_sweep_sorts_once_per_step():
    """One sort per sweep (the old sweep sorted twice, once per band parity), warm from the step before."""
    pos, radius = scene(5, 3000)
    bp = SweepBroadphase()
    bp.pairs(pos, radius)
    assert bp.sorts == 1
    bp.pairs(pos + 0.01, radius)
    assert bp.sorts == 2
    assert bp.cold_sorts == 1  # the second step started from the first step's order


def test_falling_bodies_keep_the_sort_warm():
    """Bodies crossing bands every step (a square world under gravity) are merged in, never a cold sort."""
    rng = np.random.default_rng(8)
    n = 4000
    pos = rng.uniform(0, 180, (n, 2))
    radius = np.full(n, 0.5)
    bp = SweepBroadphase()
    for step in range(12):
        i, j = bp.pairs(pos, radius)
        if step % 4 == 0:
            fresh = candidate_pairs(pos, radius)
            assert i.tolist() == fresh[0].tolist() and j.tolist() == fresh[1].tolist()
        pos[:, 1] -= rng.uniform(0, 0.4, n)  # a good share change band each step
    assert bp.cold_sorts == 1


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 400))
def test_pair_order_is_the_same_whatever_the_history(seed, n):
    """A broadphase that saw other scenes (other sizes, a reversed order) gives exactly a fresh one's arrays."""
    pos, radius = scene(seed, n)
    fresh = candidate_pairs(pos, radius, margin=0.02)
    bp = SweepBroadphase()
    other_pos, other_radius = scene(seed + 1, max(0, n + 37))
    bp.pairs(other_pos, other_radius)  # another history: another scene, more rows
    bp.pairs(other_pos[::-1].copy(), other_radius[::-1].copy())
    warm = bp.pairs(pos, radius, margin=0.02)
    assert warm[0].tolist() == fresh[0].tolist() and warm[1].tolist() == fresh[1].tolist()


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 400), st.sampled_from([0.0, 0.05, 0.3, 1.0]))
def test_sorted_order_is_unique_from_any_warm_start(seed, m, moved):
    """The kernel's sort gives the order by (band, s, index) from any earlier order and bands.

    Exact ties in s and band; warm starts sorted, reversed, shuffled, longer
    and shorter than now; a share ``moved`` of the bodies in another band
    than last time (the movers sorted apart and merged in).
    """
    rng = np.random.default_rng(seed)
    bodies = np.zeros((m, 4))
    bodies[:, 0] = rng.integers(0, 50, m)      # many exact ties in s
    bodies[:, 1] = rng.normal(size=m)
    bodies[:, 2] = rng.uniform(0.1, 1, m)
    bodies[:, 3] = rng.integers(-1, 4, m)       # and in band
    want = np.lexsort((np.arange(m), bodies[:, 0], bodies[:, 3]))
    starts = (want, want[::-1], rng.permutation(m), np.arange(m + 20)[::-1], np.arange(m // 2),
              np.concatenate((want, np.arange(m, m + 5))))
    for start in starts:
        order = np.empty(m + 40, dtype=np.intp)
        order[: len(start)] = start
        prev_band = np.full(m + 40, np.nan)  # the band at each sorted position last time
        kept = start[start < m]
        at = np.flatnonzero(start < m)
        prev_band[at] = np.where(rng.random(len(at)) < moved, bodies[kept, 3] + 1, bodies[kept, 3])
        out = np.empty((4, m))
        _kernels._sort_bodies(bodies, order, len(start), out, prev_band, np.empty((4, m)),
                              np.empty((2, m), dtype=np.intp))
        assert order[:m].tolist() == want.tolist()
        assert np.array_equal(out.T, bodies[want])
        assert np.array_equal(prev_band[:m], bodies[want, 3])  # this call's bands, in sorted order


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(8, 300), st.integers(1, MAX_LARGE + 10))
def test_large_bodies_tested_directly_match_brute_force(seed, n, n_large):
    """Hoops among balls: pairs of large with small, and of large with large (once), as brute force finds them."""
    pos, radius = scene(seed, n, width=30.0)
    rng = np.random.default_rng(seed)
    radius[rng.choice(n, min(n, n_large), replace=False)] = rng.uniform(4, 9, min(n, n_large))
    got = candidate_pairs(pos, radius)
    assert len(set(zip(*[a.tolist() for a in got], strict=True))) == len(got[0])  # no pair twice
    assert as_set(*got) == as_set(*brute_force_pairs(pos, radius))


def test_empty_and_one_body_worlds():
    bp = SweepBroadphase()
    for n in (0, 1, 2, 0, 1):
        pos = np.zeros((n, 2))
        i, j = bp.pairs(pos, np.ones(n))
        assert i.dtype == np.intp and len(i) == (1 if n == 2 else 0)
        assert bp.last_candidates == (1 if n == 2 else 0)
        c = circle_contacts(pos, np.ones(n), i, j)
        assert len(c) == len(i)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 300), st.integers(1, MAX_GROUPS + 3))
def test_layer_kinds_match_numpy_unique(seed, n, kinds):
    rng = np.random.default_rng(seed)
    choices = rng.integers(0, 2**32, (kinds, 2), dtype=np.uint64).astype(np.uint32)
    pick = rng.integers(0, kinds, n)
    layer, mask = choices[pick, 0].copy(), choices[pick, 1].copy()
    keys, rows, starts, count = _kernels.layer_kinds(layer, mask, MAX_GROUPS)
    want, inverse = np.unique((layer.astype(np.uint64) << np.uint64(32)) | mask, return_inverse=True)
    if len(want) > MAX_GROUPS:
        assert count == -1
        return
    assert count == len(want) and keys.tolist() == want.tolist()
    for g in range(count):
        assert rows[starts[g]:starts[g + 1]].tolist() == np.flatnonzero(inverse.reshape(-1) == g).tolist()


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 300))
def test_many_kinds_sweep_once_and_filter_layers_in_the_kernel(seed, n):
    """Over MAX_GROUPS (layer, mask) kinds: one sweep with the layer test inside still finds brute force's pairs."""
    pos, radius = scene(seed, n, width=25.0)
    rng = np.random.default_rng(seed)
    layer = (np.uint32(1) << rng.integers(0, 20, n).astype(np.uint32)).astype(np.uint32)
    mask = rng.integers(0, 2**20, n).astype(np.uint32)
    assert as_set(*candidate_pairs(pos, radius, layer, mask)) == as_set(*brute_force_pairs(pos, radius, layer, mask))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 300), st.sampled_from([0.0, 0.01, 0.2]),
       st.sampled_from(["all", "groups", "many kinds"]), st.booleans())
def test_fused_detection_equals_pairs_then_narrowphase(seed, n, skin, layers, hoops):
    """SweepBroadphase.contacts (one call where no groups) gives the very arrays of pairs() + circle_contacts()."""
    pos, radius = scene(seed, n, width=30.0)
    rng = np.random.default_rng(seed)
    if hoops and n > 10:
        radius[:2] = 5.0  # large bodies, tested directly
    layer = mask = None
    if layers == "groups":
        layer = rng.choice(np.array([1, 2, 4], dtype=np.uint32), n)
        mask = rng.choice(np.array([2 | 4, 1 | 4, 7], dtype=np.uint32), n)
    elif layers == "many kinds":
        layer = (np.uint32(1) << rng.integers(0, 20, n).astype(np.uint32)).astype(np.uint32)
        mask = rng.integers(0, 2**20, n).astype(np.uint32)
    bp, ref = SweepBroadphase(), SweepBroadphase()
    for _ in range(2):
        ci, cj, normal, depth, pairs, overlapping = bp.contacts(pos, radius, layer, mask, margin=skin, skin=skin)
        i, j = ref.pairs(pos, radius, layer, mask, margin=skin)
        want = circle_contacts_reference(pos, radius, i, j, skin=skin)
        assert pairs == len(i) and bp.last_candidates == ref.last_candidates
        assert ci.tolist() == want.i.tolist() and cj.tolist() == want.j.tolist()
        assert normal.tobytes() == want.normal.tobytes() and depth.tobytes() == want.depth.tobytes()
        assert overlapping == int((want.depth > 0).sum())
        pos = pos + rng.normal(0, 0.05, pos.shape)


def test_a_world_rebuilt_from_the_same_state_steps_bit_for_bit_alike():
    """Contacts (so the response's sums) depend on the state only: a fresh collision system, no history, agrees."""
    from popecs.collisions import collision_plugin
    from popecs.ecs import World
    from popecs.physics import Border, Gravity, physics_systems

    def make(pos, vel):
        world = World(seed=2, border=Border.sized(40.0, 40.0), capacity=len(pos))
        world.add_force("gravity", Gravity(25.0, (0.0, -1.0)))
        systems = sorted([*physics_systems(world), collision_plugin(world)], key=lambda s: -s.priority)
        world.spawn_many(len(pos), body={"radius": 0.5, "bounciness": 0.9, "max_speed": np.inf,
                                         "forces": ("gravity",)}, positions=pos, velocities=vel)
        return world, systems

    rng = np.random.default_rng(11)
    pos, vel = rng.uniform(1, 39, (600, 2)), rng.normal(0, 3, (600, 2))
    old, old_systems = make(pos, vel)
    for _ in range(25):  # a history: warm starts, bodies changing bands, falling
        for system in old_systems:
            system.process(1 / 120)
    new, new_systems = make(old.columns.pos.copy(), old.columns.vel.copy())
    for _ in range(3):
        for systems in (old_systems, new_systems):
            for system in systems:
                system.process(1 / 120)
        a, b = collisions_of(old).last_contacts, collisions_of(new).last_contacts
        assert a.i.tolist() == b.i.tolist() and a.j.tolist() == b.j.tolist()
        assert old.columns.pos.tobytes() == new.columns.pos.tobytes()
        assert old.columns.vel.tobytes() == new.columns.vel.tobytes()
    assert collisions_of(old).broadphase.cold_sorts == 1  # the old one sorted warm all along
