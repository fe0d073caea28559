"""The broadphase's fast paths give exactly what their plain forms give: the same pairs, in the same order."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from popecs.collisions import _kernels


def few_and_many(seed, n_few, n_many, spread, scale, odd):
    rng = np.random.default_rng(seed)
    n = n_few + n_many
    pos = rng.uniform(-spread, spread, (n, 2)) * scale
    radius = rng.uniform(0.05, 2.0, n) * scale
    if odd and n:  # bodies off anywhere: NaN, infinite, coincident, huge
        k = rng.integers(0, n, 4)
        pos[k[0]] = np.nan
        pos[k[1], 0] = np.inf
        pos[k[2]] = pos[k[3]]
        radius[k[3]] = 40.0 * scale
    rows = rng.permutation(n)
    few, many = np.sort(rows[:n_few]), np.sort(rows[n_few:])
    return pos, radius, few.astype(np.intp), many.astype(np.intp)


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 10_000), n_few=st.integers(0, 64), n_many=st.integers(0, 3000),
       spread=st.sampled_from([3.0, 50.0, 500.0]), scale=st.sampled_from([1.0, 1e-3, 1e6]),
       margin=st.sampled_from([0.0, 0.02, 1.0]), odd=st.booleans())
def test_few_against_many_grid_matches_the_direct_test(seed, n_few, n_many, spread, scale, margin, odd):
    pos, radius, few, many = few_and_many(seed, n_few, n_many, spread, scale, odd)
    i, j = _kernels.few_against_many(pos, radius, 0.5 * margin * scale, few, many)
    want_i, want_j = _kernels._few_direct(pos, radius, 0.5 * margin * scale, few, many)
    assert np.array_equal(i, want_i) and np.array_equal(j, want_j)  # the same pairs in the same order


def test_few_against_many_finds_the_pairs_of_a_crowd():
    """Enough tests that the grid path runs (not the direct one), with plenty of hits in a dense crowd."""
    pos, radius, few, many = few_and_many(3, 40, 5000, 20.0, 1.0, False)
    assert len(few) * len(many) >= _kernels.FEW_DIRECT_TESTS
    i, j = _kernels.few_against_many(pos, radius, 0.0, few, many)
    want_i, want_j = _kernels._few_direct(pos, radius, 0.0, few, many)
    assert len(i) > 500
    assert np.array_equal(i, want_i) and np.array_equal(j, want_j)


# -- layer groups kept across steps -------------------------------------------------------------------------------
KIND_VALUES = [(1, 0xFFFFFFFF), (2, 1), (4, 1 | 2), (8, 8), (1, 2 | 4), (16, 0)]  # (layer, mask) kinds to pick from


def group_summary(groups):
    if groups is None:
        return None
    return [(g.a, g.b, g.rows_a.tolist(), None if g.rows_b is None else g.rows_b.tolist(),
             None if g.few is None else g.few.tolist(), None if g.many is None else g.many.tolist(), g.both.tolist())
            for g in groups]


def compact(arrays, doomed):
    """Remove rows as the world's flush does: each hole below the new length filled by the surviving tail rows."""
    n = len(arrays[0])
    doomed = np.unique(doomed)
    new_n = n - len(doomed)
    holes = doomed[doomed < new_n]
    tail = np.setdiff1d(np.arange(new_n, n), doomed)
    out = []
    for a in arrays:
        a = a.copy()
        a[holes] = a[tail]
        out.append(a[:new_n])
    return out


step_ops = st.lists(st.tuples(st.sampled_from(["spawn", "delete", "relayer", "swap", "same"]),
                              st.integers(0, 2**31)), min_size=1, max_size=12)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(0, 300), ops=step_ops,
       kinds=st.lists(st.integers(0, len(KIND_VALUES) - 1), min_size=1, max_size=4, unique=True))
def test_kept_layer_groups_equal_a_rebuild_after_spawns_deletes_and_layer_changes(seed, n, ops, kinds):
    """After any sequence of spawns, deletes (compacted like a flush) and layer changes, the kept groups, and the
    pairs of a broadphase that kept them, are exactly a from-scratch build's (same rows, same order)."""
    from popecs.collisions.broadphase import LayerGroups, SweepBroadphase, candidate_pairs, layer_groups_from_scratch

    rng = np.random.default_rng(seed)
    values = np.array(KIND_VALUES, dtype=np.uint32)
    pick = np.array(kinds)
    kind = pick[rng.integers(0, len(pick), n)]
    layer, mask = values[kind, 0].copy(), values[kind, 1].copy()
    pos = rng.uniform(0, 30, (n, 2))
    radius = rng.uniform(0.2, 1.0, n)
    kept, bp = LayerGroups(), SweepBroadphase()
    for op, arg in ops:
        r = np.random.default_rng(arg)
        m = len(layer)
        if op == "spawn":
            k = int(r.integers(1, 40))
            new_kind = pick[r.integers(0, len(pick), k)] if r.random() < 0.8 else r.integers(0, len(KIND_VALUES), k)
            layer = np.concatenate([layer, values[new_kind, 0]])
            mask = np.concatenate([mask, values[new_kind, 1]])
            pos = np.concatenate([pos, r.uniform(0, 30, (k, 2))])
            radius = np.concatenate([radius, r.uniform(0.2, 1.0, k)])
        elif op == "delete" and m:
            doomed = r.choice(m, int(r.integers(1, m + 1)) if r.random() < 0.2 else min(m, 5), replace=False)
            layer, mask, pos, radius = compact([layer, mask, pos, radius], doomed)
        elif op == "relayer" and m:
            at = r.integers(0, m, int(r.integers(1, 4)))
            v = values[r.integers(0, len(KIND_VALUES), len(at))]
            layer[at], mask[at] = v[:, 0], v[:, 1]
        elif op == "swap" and m >= 2:
            a, b = r.choice(m, 2, replace=False)
            layer[[a, b]], mask[[a, b]] = layer[[b, a]], mask[[b, a]]
        pos = pos + r.normal(0, 0.1, pos.shape)
        got = kept.update(layer.copy(), mask.copy())
        want, want_filter = layer_groups_from_scratch(layer, mask)
        assert group_summary(got) == group_summary(want)
        assert kept.filter == want_filter
        i, j = bp.pairs(pos, radius, layer, mask, margin=0.05)
        fi, fj = candidate_pairs(pos, radius, layer, mask, margin=0.05)
        assert np.array_equal(i, fi) and np.array_equal(j, fj)


def test_layer_groups_follow_a_flush_without_finding_the_kinds_again():
    """Shots that come and go (the same kinds) update the kept groups; the kinds are found from scratch once."""
    from popecs.collisions.broadphase import LayerGroups, layer_groups_from_scratch

    rng = np.random.default_rng(5)
    layer = np.array([1] * 16 + [2] * 2000, dtype=np.uint32)
    mask = np.array([0xFFFFFFFF] * 16 + [1] * 2000, dtype=np.uint32)
    kept = LayerGroups()
    for _ in range(10):
        doomed = 16 + rng.choice(len(layer) - 16, 30, replace=False)
        layer, mask = compact([layer, mask], doomed)
        layer = np.concatenate([layer, np.full(25, 2, np.uint32)])
        mask = np.concatenate([mask, np.ones(25, np.uint32)])
        assert group_summary(kept.update(layer, mask)) == group_summary(layer_groups_from_scratch(layer, mask)[0])
    assert kept.kind_builds == 1 and kept.builds == 10
    assert kept.update(layer, mask) is kept.groups and kept.builds == 10  # nothing changed: nothing done
