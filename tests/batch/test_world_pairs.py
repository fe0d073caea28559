"""The batch pair search (collisions/_batch_kernels.world_pairs) against a plain reference, order included."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.collisions._batch_kernels import world_pairs


def reference_pairs(world, count, pos, radius, layer, mask, half):
    """Every pair of one world (rows grouped by world, stable), layers matching, bounding squares overlapping."""
    order = np.argsort(world, kind="stable")
    out = []
    for k in range(count):
        rows = order[world[order] == k].tolist()
        for a, ra in enumerate(rows):
            for rb in rows[a + 1:]:
                if (layer[ra] & mask[rb]) == 0 or (layer[rb] & mask[ra]) == 0:
                    continue
                reach = (radius[ra] + half) + (radius[rb] + half)
                if abs(pos[ra, 0] - pos[rb, 0]) < reach and abs(pos[ra, 1] - pos[rb, 1]) < reach:
                    out.append((min(ra, rb), max(ra, rb)))
    return out


@pytest.mark.parametrize(("count", "n", "span"), [(50, 300, 4.0), (4, 200, 3.0), (1, 60, 1.0), (30, 0, 1.0)])
def test_world_pairs_match_the_reference_in_order(count, n, span):
    """Sparse many worlds, dense few (the output grows past its first guess), one world, no rows."""
    rng = np.random.default_rng(count + n)
    world = rng.integers(0, count, n).astype(np.int64)
    pos = rng.uniform(0, span, (n, 2))
    radius = rng.uniform(0.1, 0.6, n)
    layer = rng.choice(np.array([1, 2, 4], dtype=np.uint32), n)
    mask = rng.choice(np.array([1, 6, 7], dtype=np.uint32), n)
    i, j, biggest = world_pairs(world, count, pos, radius, layer, mask, 0.05, 10**6)
    want = reference_pairs(world, count, pos, radius, layer, mask, 0.05)
    assert list(zip(i.tolist(), j.tolist(), strict=True)) == want
    assert biggest == (np.bincount(world, minlength=count).max() if n else 0)
    if n > 100:
        assert len(want) > 20  # the layouts make pairs to find
        none_i, none_j, big = world_pairs(world, count, pos, radius, layer, mask, 0.05, biggest - 1)
        assert len(none_i) == len(none_j) == 0 and big == biggest  # too big a world: the caller sweeps
