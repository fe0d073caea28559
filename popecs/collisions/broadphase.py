"""Broadphase: which pairs of bodies might touch, found over whole columns at once.

The method is a *banded sort-and-sweep*. Bodies are cut into bands across
the world's short axis, each band ``2 * rmax`` high (so any two touching
discs lie in the same band or in neighbouring bands), and sorted by one key
``band * stride + s`` where ``s`` is the coordinate along the long axis.
For every body, two ``np.searchsorted`` calls find the run of later bodies
in its own band, and the run of bodies in the band above, whose ``s`` lies
within reach; the runs are expanded into index pairs without a Python loop
and filtered exactly. Work and memory grow with N plus the number of pairs
found, never with N**2, whatever the world's shape: a long thin world has
few bands, a square one many.

A handful of discs much bigger than the rest (a hoop among balls) would
widen every band and every window, so bodies over ``LARGE_FACTOR`` times
the median radius are taken out of the sweep and tested against everyone
directly (N work each). The sort is warm-started from the previous step's
order (then almost sorted), with a result that never depends on history.

The pair test is on bounding squares: rows ``i < j`` are a candidate pair
when ``|x_i - x_j| < r_i + r_j + margin`` and the same holds for ``y``, and
their layers match (see :func:`layers_match`). The narrowphase then keeps
the pairs whose discs overlap. Bodies do not collide across a wrapping edge.
"""
from __future__ import annotations

from typing import Any

import numpy as np

#: a body is "large" (tested directly, outside the sweep) above this multiple of the median radius
LARGE_FACTOR = 4.0
#: at most this many large bodies are split off; beyond it they simply widen the sweep
MAX_LARGE = 64
#: at most this many (layer, mask) kinds of body are swept group by group
MAX_GROUPS = 16

_EMPTY = np.empty(0, dtype=np.intp)
_ALL_BITS = np.uint32(0xFFFFFFFF)


def layers_match(layer: np.ndarray, mask: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Which pairs (i, j) collide by their layers: ``layer[i] & mask[j]`` and ``layer[j] & mask[i]`` both non-zero.

    Each body declares the layers it is on (``layer``) and the layers it
    collides with (``mask``); a pair counts only when each accepts the other.
    """
    li, lj = layer[i], layer[j]
    match: np.ndarray = ((li & mask[j]) != 0) & ((lj & mask[i]) != 0)
    return match


def _filter_layers(layer: np.ndarray | None, mask: np.ndarray | None,
                   i: np.ndarray, j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if layer is None or mask is None or len(i) == 0:
        return i, j
    if bool((mask == _ALL_BITS).all()) and bool((layer != 0).all()):
        return i, j  # every body accepts every layer: nothing to filter
    keep = layers_match(layer, mask, i, j)
    return i[keep], j[keep]


class SweepBroadphase:
    """The banded sort-and-sweep, keeping last step's sort order to warm-start the next sort.

    Call :meth:`pairs` once a step; ``last_candidates`` is the number of
    index pairs the sweep examined before the exact bounding-square test.
    The (layer, mask) groups are kept from step to step and rebuilt only
    when the layers or masks change (or rows come and go);
    ``group_builds`` counts the rebuilds.
    """

    def __init__(self) -> None:
        self._orders: dict[tuple[Any, ...], np.ndarray] = {}
        self.last_candidates = 0
        self.group_builds = 0
        self._group_layer: np.ndarray | None = None
        self._group_mask: np.ndarray | None = None
        self._groups: list[Any] | None = None

    def pairs(self, pos: np.ndarray, radius: np.ndarray, layer: np.ndarray | None = None,
              mask: np.ndarray | None = None, *, margin: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Row pairs (i, j), i < j, whose bounding squares (grown by ``margin``) overlap and whose layers match.

        ``pos`` is (N, 2), ``radius`` (N,); ``layer`` and ``mask`` are uint32
        (N,) or None for "everything collides". Both results are intp arrays.

        Bodies are grouped by their (layer, mask); only groups that accept
        each other are swept together, so ten thousand balls that ignore one
        another cost a sweep of nothing plus one player against them all,
        not the million overlapping ball pairs a filter-afterwards would see.
        """
        n = len(radius)
        self.last_candidates = 0
        if n < 2:
            return _EMPTY, _EMPTY
        if margin < 0 or not np.isfinite(margin):
            raise ValueError(f"broadphase margin must be finite and >= 0, got {margin!r}")
        half = 0.5 * margin
        r = radius + half if half else radius
        groups = self._layer_groups(layer, mask)
        if groups is None:  # everything collides with everything, or too many kinds to be worth splitting
            i, j = self._all_pairs(pos, r, "all")
            i, j = _filter_layers(layer, mask, i, j)
        else:
            i_parts, j_parts = [], []
            for a, b, rows_a, rows_b in groups:
                if rows_b is None:
                    si, sj = self._all_pairs(np.take(pos, rows_a, axis=0), r[rows_a], ("group", a))
                    i_parts.append(rows_a[si])
                    j_parts.append(rows_a[sj])
                elif min(len(rows_a), len(rows_b)) <= MAX_LARGE:
                    few, many = (rows_a, rows_b) if len(rows_a) <= len(rows_b) else (rows_b, rows_a)
                    fi, fj = _few_against_many(pos, r, few, many)
                    i_parts.append(fi)
                    j_parts.append(fj)
                else:  # two big groups: sweep them together, keep the pairs across
                    both = np.concatenate((rows_a, rows_b))
                    si, sj = self._all_pairs(np.take(pos, both, axis=0), r[both], ("cross", a, b))
                    across = (si < len(rows_a)) != (sj < len(rows_a))
                    i_parts.append(both[si[across]])
                    j_parts.append(both[sj[across]])
            if not i_parts:
                return _EMPTY, _EMPTY
            i, j = np.concatenate(i_parts), np.concatenate(j_parts)
        return np.minimum(i, j), np.maximum(i, j)

    def _layer_groups(self, layer: np.ndarray | None, mask: np.ndarray | None) -> list[Any] | None:
        """:func:`_layer_groups`, kept while ``layer`` and ``mask`` hold the same values (two N compares, no sort)."""
        if layer is None or mask is None:
            return None
        kept_layer, kept_mask = self._group_layer, self._group_mask
        if (kept_layer is not None and kept_mask is not None and len(kept_layer) == len(layer)
                and np.array_equal(kept_layer, layer) and np.array_equal(kept_mask, mask)):
            return self._groups
        self._groups = _layer_groups(layer, mask)
        self._group_layer, self._group_mask = layer.copy(), mask.copy()
        self.group_builds += 1
        return self._groups

    def _all_pairs(self, pos: np.ndarray, r: np.ndarray, cache: object) -> tuple[np.ndarray, np.ndarray]:
        """Every overlapping bounding-square pair among these rows (large discs tested directly)."""
        n = len(r)
        if n < 2:
            return _EMPTY, _EMPTY
        large = _large_rows(r)
        if not len(large):
            return self._sweep(pos, r, cache)
        small = np.ones(n, dtype=bool)
        small[large] = False
        small_rows = np.flatnonzero(small)
        li, lj = _direct_pairs(pos, r, large, n)
        si, sj = self._sweep(np.take(pos, small_rows, axis=0), r[small_rows], cache)
        return np.concatenate((li, small_rows[si])), np.concatenate((lj, small_rows[sj]))

    # -- the sweep ---------------------------------------------------------------
    def _sweep(self, pos: np.ndarray, r: np.ndarray, cache: object) -> tuple[np.ndarray, np.ndarray]:
        n = len(r)
        if n < 2:
            return _EMPTY, _EMPTY
        x, y = pos[:, 0], pos[:, 1]
        lo_x, hi_x = float(x.min()), float(x.max())
        lo_y, hi_y = float(y.min()), float(y.max())
        # sweep along the long axis, band across the short one
        if hi_x - lo_x >= hi_y - lo_y:
            s, t, s0, span, t0 = x, y, lo_x, hi_x - lo_x, lo_y
        else:
            s, t, s0, span, t0 = y, x, lo_y, hi_y - lo_y, lo_x
        rmax = float(r.max())
        band = np.floor((t - t0) * (0.5 / rmax)).astype(np.int64)
        stride = span + 4.0 * rmax + 1.0
        s_rel = s - s0
        i_parts, j_parts = [], []
        for parity in (0, 1):
            # parity 0 groups bands {0,1},{2,3},...; parity 1 groups {0},{1,2},{3,4},...
            group = (band + parity) >> 1
            key = group * stride
            key += s_rel
            order, ks = self._sorted_order((cache, parity), key)
            rs = r[order]
            p, q = _window_pairs(ks, rs + rmax)
            if len(p) == 0:
                continue
            self.last_candidates += len(p)
            if parity == 1:  # pairs within one band were found with parity 0
                bs = band[order]
                cross = bs[p] != bs[q]
                p, q = p[cross], q[cross]
            # exact bounding-square test in sorted space (near-contiguous gathers)
            ps = np.take(pos, order, axis=0)  # one row gather: far faster than x[order], y[order]
            rr = rs[p] + rs[q]
            keep = np.abs(ps[p, 0] - ps[q, 0]) < rr
            keep &= np.abs(ps[p, 1] - ps[q, 1]) < rr
            i_parts.append(order[p[keep]])
            j_parts.append(order[q[keep]])
        if not i_parts:
            return _EMPTY, _EMPTY
        return np.concatenate(i_parts), np.concatenate(j_parts)

    def _sorted_order(self, slot: tuple[Any, ...], key: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The stable sort order of ``key`` (ties by row) and the sorted keys, warm-started from last step's order.

        The warm start sorts the keys in last step's order, which is nearly
        sorted already, so timsort is close to linear. Rows added or removed
        since (swap-remove) only disturb it a little. Without ties the
        result is the unique sorted order, the same as a cold sort; with
        ties it is redone cold, so the pair order (and with it every
        floating-point sum downstream) depends only on the current state,
        never on the history: a loaded save steps exactly like the original.
        """
        n = len(key)
        prev = self._orders.get(slot)
        order = None
        if prev is not None:
            if len(prev) > n:
                prev = prev[prev < n]
            elif len(prev) < n:
                prev = np.concatenate((prev, np.arange(len(prev), n, dtype=np.intp)))
            order = prev[np.argsort(key[prev], kind="stable")]
            ks = key[order]
            if bool((ks[1:] == ks[:-1]).any()):
                order = None
        if order is None:
            order = np.argsort(key, kind="stable")
            ks = key[order]
        self._orders[slot] = order
        return order, ks


def _window_pairs(ks: np.ndarray, reach: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sorted-position pairs (p, q), p < q, with ``ks[q] - ks[p] < reach[p]``.

    Offset by offset: offset 1 is one contiguous whole-array comparison;
    at offset k > 1 only the positions whose partner at k-1 was still within
    reach are tested (the keys are sorted, so once a partner is out of
    reach every later one is too). The active set shrinks geometrically, so
    the total work is a small multiple of N even where bodies pile up.
    """
    n = len(ks)
    active = np.flatnonzero((ks[1:] - ks[:-1]) < reach[:-1])
    p_parts, q_parts = [active], [active + 1]
    limit = ks[active] + reach[active]  # absolute reach of each active position
    k = 2
    while True:
        inside = active < n - k
        if not inside.all():
            active, limit = active[inside], limit[inside]
        if len(active) == 0:
            break
        q = active + k
        within = ks[q] < limit
        active, limit = active[within], limit[within]
        p_parts.append(active)
        q_parts.append(q[within])
        k += 1
    return np.concatenate(p_parts), np.concatenate(q_parts)


def _layer_groups(layer: np.ndarray | None, mask: np.ndarray | None) -> list[Any] | None:
    """The (layer, mask) groups to sweep: ``(a, b, rows_a, rows_b or None)`` for each pair that may collide.

    ``rows_b is None`` means group ``a`` against itself. None when every body
    accepts every other (one sweep does it all) or there are more than
    MAX_GROUPS kinds of body (one sweep plus a filter is then simpler).
    """
    if layer is None or mask is None:
        return None
    if bool((mask == _ALL_BITS).all()) and bool((layer != 0).all()):
        return None
    kinds, inverse = np.unique((layer.astype(np.uint64) << np.uint64(32)) | mask, return_inverse=True)
    if len(kinds) > MAX_GROUPS:
        return None
    g_layer = (kinds >> np.uint64(32)).astype(np.uint32)
    g_mask = (kinds & np.uint64(0xFFFFFFFF)).astype(np.uint32)
    order = np.argsort(inverse, kind="stable")
    rows = np.split(order, np.cumsum(np.bincount(inverse, minlength=len(kinds)))[:-1])
    out = []
    for a in range(len(kinds)):
        for b in range(a, len(kinds)):
            if (g_layer[a] & g_mask[b]) and (g_layer[b] & g_mask[a]):
                out.append((a, b, rows[a], None if a == b else rows[b]))
    return out


def _few_against_many(pos: np.ndarray, r: np.ndarray, few: np.ndarray,
                      many: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bounding-square pairs between a handful of bodies and a whole group, one column test per body."""
    p_many, r_many = np.take(pos, many, axis=0), r[many]
    i_parts, j_parts = [], []
    for k in few.tolist():
        d = np.abs(p_many - pos[k])
        rr = r_many + r[k]
        hit = np.flatnonzero((d[:, 0] < rr) & (d[:, 1] < rr))
        i_parts.append(np.full(len(hit), k, dtype=np.intp))
        j_parts.append(many[hit])
    if not i_parts:
        return _EMPTY, _EMPTY
    return np.concatenate(i_parts), np.concatenate(j_parts)


def _large_rows(r: np.ndarray) -> np.ndarray:
    """Rows whose radius is far above the median (at most MAX_LARGE of them), else empty."""
    rmax = float(r.max())
    if len(r) < 8:
        return _EMPTY
    med = float(np.median(r)) if len(r) < 4096 else float(np.median(r[:: max(1, len(r) // 2048)]))
    if rmax <= LARGE_FACTOR * med:
        return _EMPTY
    large = np.flatnonzero(r > LARGE_FACTOR * med)
    if len(large) > MAX_LARGE:
        return _EMPTY
    return large


def _direct_pairs(pos: np.ndarray, r: np.ndarray, large: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Each large body against every other body; a pair of two large bodies is reported once."""
    is_large = np.zeros(n, dtype=bool)
    is_large[large] = True
    i_parts, j_parts = [], []
    for k in large.tolist():  # a few bodies, each a whole-column test
        d = np.abs(pos - pos[k])
        rr = r + r[k]
        hit = (d[:, 0] < rr) & (d[:, 1] < rr)
        hit[k] = False
        hit &= ~is_large | (np.arange(n) > k)  # large-large pairs once
        others = np.flatnonzero(hit)
        i_parts.append(np.full(len(others), k, dtype=np.intp))
        j_parts.append(others)
    return np.concatenate(i_parts), np.concatenate(j_parts)


def candidate_pairs(pos: np.ndarray, radius: np.ndarray, layer: np.ndarray | None = None,
                    mask: np.ndarray | None = None, *, margin: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """One-off broadphase (no warm start): see :meth:`SweepBroadphase.pairs`."""
    return SweepBroadphase().pairs(pos, radius, layer, mask, margin=margin)


def brute_force_pairs(pos: np.ndarray, radius: np.ndarray, layer: np.ndarray | None = None,
                      mask: np.ndarray | None = None, *, margin: float = 0.0,
                      chunk: int = 2048) -> tuple[np.ndarray, np.ndarray]:
    """The same pairs as :meth:`SweepBroadphase.pairs` by an O(N**2) test, in row chunks (reference and benchmark)."""
    n = len(radius)
    r = radius + 0.5 * margin
    i_parts, j_parts = [], []
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        rr = r[start:stop, None] + r[None, :]
        hit = np.abs(pos[start:stop, None, 0] - pos[None, :, 0]) < rr
        hit &= np.abs(pos[start:stop, None, 1] - pos[None, :, 1]) < rr
        hit &= np.arange(start, stop)[:, None] < np.arange(n)[None, :]
        a, b = np.nonzero(hit)
        i_parts.append(a + start)
        j_parts.append(b)
    if not i_parts:
        return _EMPTY, _EMPTY
    i = np.concatenate(i_parts).astype(np.intp)
    j = np.concatenate(j_parts).astype(np.intp)
    return _filter_layers(layer, mask, i, j)
