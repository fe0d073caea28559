"""Compiled kernels for the broadphase sweep and the circle narrowphase (see :mod:`popecs.accel`).

The systems and the public functions in :mod:`popecs.collisions.broadphase`
and :mod:`popecs.collisions.narrowphase` decide which rows go in; these
loops do the per-body work in one call each:

- :func:`sweep_pairs`: the banded sort-and-sweep over a set of rows, sorted
  *once* per call by the total order (band, coordinate along the sweep,
  row). The sort is an insertion sort warm-started from last call's order
  (nearly sorted, so close to linear), falling back to a cold stable sort
  when the warm start is far off; either way the order, and so the pair
  order, is the unique sorted order of the current state, never a function
  of history. Bodies far larger than the median are tested directly.
- :func:`few_against_many`: a handful of bodies against a whole group.
- :func:`circle_contacts`: distance, normal and depth of candidate pairs,
  keeping those that overlap or come within ``skin``; optionally measuring
  across wrapping edges the short way round (the minimum image).

Every output array is allocated here (sized from a hint; when it proves
too small the pass is redone into one of the exact size), so a result
never aliases another call's.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel

#: a body is "large" (tested directly, outside the sweep) above this multiple of the median radius
LARGE_FACTOR = 4.0
#: at most this many large bodies are split off; beyond it they simply widen the sweep
MAX_LARGE = 64
#: a warm-started insertion sort gives up (and sorts cold) after this many moves per body
WARM_MOVES_PER_BODY = 8
#: the bands are a hair taller than 2 * rmax, so rounding never puts two touching discs two bands apart
_BAND_SLACK = 1.0 - 1e-6
#: the sweep runs along y only when the bodies' y span is this much longer than their x span
_AXIS_BIAS = 1.25


@kernel
def _less(band_a: float, s_a: float, a: int, band_b: float, s_b: float, b: int) -> bool:
    """The sweep's total order: by band, then s, then local index."""
    return band_a < band_b or (band_a == band_b and (s_a < s_b or (s_a == s_b and a < b)))


@kernel
def _insertion_sort(keys_s: np.ndarray, keys_band: np.ndarray, idx: np.ndarray, n: int, budget: int,
                    f1: np.ndarray, f2: np.ndarray) -> bool:
    """Insertion-sort the first ``n`` entries by (band, s, idx), carrying ``f1`` and ``f2`` along; False past
    ``budget`` moves (the arrays are then a permutation, no longer meaningful as a sort)."""
    moves = 0
    for p in range(1, n):
        sa, ba, a, xa, ya = keys_s[p], keys_band[p], idx[p], f1[p], f2[p]
        q = p - 1
        while q >= 0 and _less(ba, sa, a, keys_band[q], keys_s[q], idx[q]):
            keys_s[q + 1] = keys_s[q]
            keys_band[q + 1] = keys_band[q]
            idx[q + 1] = idx[q]
            f1[q + 1] = f1[q]
            f2[q + 1] = f2[q]
            q -= 1
        keys_s[q + 1] = sa
        keys_band[q + 1] = ba
        idx[q + 1] = a
        f1[q + 1] = xa
        f2[q + 1] = ya
        moves += p - 1 - q
        if moves > budget:
            return False
    return True


@kernel
def _cold_order(bodies: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """``rows`` (local indices, increasing) sorted by (band, s, index): stable by s, then stable by band."""
    by_s = np.argsort(bodies[rows, 0], kind="mergesort")
    by_band = np.argsort(bodies[rows[by_s], 3], kind="mergesort")
    return rows[by_s[by_band]]


@kernel
def _put_body(bodies: np.ndarray, k: int, p: int, s: np.ndarray, t: np.ndarray, r: np.ndarray,
              band: np.ndarray) -> None:
    """Sorted position ``p`` of the four sorted rows (s, t, r, band) gets body ``k``'s values."""
    s[p] = bodies[k, 0]
    t[p] = bodies[k, 1]
    r[p] = bodies[k, 2]
    band[p] = bodies[k, 3]


@kernel
def _sort_bodies(bodies: np.ndarray, order: np.ndarray, prev_len: int, out: np.ndarray, prev_band: np.ndarray,
                 tmp: np.ndarray, split_rows: np.ndarray) -> bool:
    """Sort: ``order[:m]`` becomes the local indices by (band, s, index), ``out[:, :m]`` the columns of ``bodies`` so.

    ``bodies`` is (m, 4): s, t, r, band (band as a float). On entry
    ``order[:prev_len]`` holds last call's order (a permutation of
    ``0..prev_len-1``) and ``prev_band[:prev_len]`` the band at each sorted
    position then (so it is read in turn, not gathered):
    the warm start (rows that went are dropped, rows that came are new). In
    one pass the bodies that kept their band are gathered in last call's
    order, nearly sorted, then insertion-sorted where they lie (close to
    linear); the few that changed band, or are new, are sorted apart and
    merged in from the back. When too many moved it sorts cold (stable by
    s, then stable by band). Either way the result is the unique order by
    (band, s, index), whatever the warm start was; ``prev_band[:m]`` is left
    holding this call's bands in sorted order. ``tmp`` (4, m) and ``split_rows`` (2, m) are
    scratch. Returns whether it sorted cold.
    """
    m = len(bodies)
    out0, out1, out2, out3 = out[0], out[1], out[2], out[3]
    move = split_rows[1]
    n_stay = 0
    n_move = 0
    seen = 0
    for p in range(prev_len):  # last order, in turn: the rows that kept their band, compacted in place
        k = order[p]
        if k < m:
            seen += 1
            band = bodies[k, 3]
            if prev_band[p] == band:
                order[n_stay] = k  # n_stay <= p: in place
                out0[n_stay] = bodies[k, 0]
                out1[n_stay] = bodies[k, 1]
                out2[n_stay] = bodies[k, 2]
                out3[n_stay] = band
                n_stay += 1
            else:
                move[n_move] = k
                n_move += 1
    for k in range(prev_len, m):  # rows that came since
        move[n_move] = k
        n_move += 1
    cold = seen != min(prev_len, m) or n_stay + n_move != m or n_move > m // 4 + 16
    if not cold:
        cold = not _insertion_sort(out0, out3, order, n_stay, WARM_MOVES_PER_BODY * m + 64, out1, out2)
    if not cold and n_move:
        # the movers (a few): sorted apart, by insertion while that is cheap, else cold
        m_s, m_t, m_r, m_b = tmp[0], tmp[1], tmp[2], tmp[3]
        for p in range(n_move):
            _put_body(bodies, move[p], p, m_s, m_t, m_r, m_b)
        if not _insertion_sort(m_s, m_b, move, n_move, WARM_MOVES_PER_BODY * n_move + 64, m_t, m_r):
            moved = _cold_order(bodies, np.sort(move[:n_move]))
            for p in range(n_move):
                move[p] = moved[p]
                _put_body(bodies, moved[p], p, m_s, m_t, m_r, m_b)
        # merge the movers into the sorted stayers, from the back (the stayers fill the front of out)
        a = n_stay - 1
        b = n_move - 1
        for p in range(m - 1, -1, -1):
            if b < 0:
                break  # the stayers left are already in place
            if a >= 0 and _less(m_b[b], m_s[b], move[b], out3[a], out0[a], order[a]):
                order[p] = order[a]
                out0[p] = out0[a]
                out1[p] = out1[a]
                out2[p] = out2[a]
                out3[p] = out3[a]
                a -= 1
            else:
                order[p] = move[b]
                out0[p] = m_s[b]
                out1[p] = m_t[b]
                out2[p] = m_r[b]
                out3[p] = m_b[b]
                b -= 1
    if cold:
        every = np.arange(m)
        sorted_rows = _cold_order(bodies, every)
        for p in range(m):
            order[p] = sorted_rows[p]
            _put_body(bodies, sorted_rows[p], p, out0, out1, out2, out3)
    prev_band[:m] = out3[:m]  # the bands in sorted order: next call reads them in turn
    return cold


@kernel
def _accept(a: int, b: int, split: int, use_layers: bool, rows: np.ndarray, layer: np.ndarray,
            mask: np.ndarray) -> bool:
    """Whether local indices a, b pass the sweep's filters: across ``split`` (if >= 0), layers (if asked)."""
    if split >= 0 and (a < split) == (b < split):
        return False
    if use_layers:
        ra, rb = rows[a], rows[b]
        return bool((layer[ra] & mask[rb]) != 0 and (layer[rb] & mask[ra]) != 0)
    return True


@kernel
def _scan(p: int, q: int, end: int, reach: float, ss: np.ndarray, st: np.ndarray, sr: np.ndarray, sk: np.ndarray,
          split: int, use_layers: bool, rows: np.ndarray, layer: np.ndarray, mask: np.ndarray, out_i: np.ndarray,
          out_j: np.ndarray, count: int, candidates: int) -> tuple[int, int]:
    """Sorted position ``p`` against positions ``q..end-1`` while within ``reach`` along s: pairs written, counted."""
    sa, ta, ra = ss[p], st[p], sr[p]
    cap = len(out_i)
    while q < end and ss[q] - sa < reach:
        candidates += 1
        rr = ra + sr[q]
        if abs(sa - ss[q]) < rr and abs(ta - st[q]) < rr and _accept(sk[p], sk[q], split, use_layers, rows,
                                                                    layer, mask):
            if count < cap:
                a, b = rows[sk[p]], rows[sk[q]]
                out_i[count] = min(a, b)
                out_j[count] = max(a, b)
            count += 1
        q += 1
    return count, candidates


@kernel
def _sweep_core(sorted_bodies: np.ndarray, sk: np.ndarray, start: int, rmax: float, split: int, use_layers: bool,
                rows: np.ndarray, layer: np.ndarray, mask: np.ndarray, out_i: np.ndarray,
                out_j: np.ndarray) -> tuple[int, int]:
    """The sweep over bodies sorted by (band, s): (pairs found, candidates examined).

    ``sorted_bodies`` rows are s, t, r, band, each in sorted order, ``sk`` the
    local index of each sorted position; positions before ``start`` (the
    large bodies) are skipped. Pairs are written while they fit in ``out_i`` /
    ``out_j``; the count is exact either way (the caller retries when full).
    """
    m = len(sk)
    ss = sorted_bodies[0]
    st = sorted_bodies[1]
    sr = sorted_bodies[2]
    sb = sorted_bodies[3]
    count = 0
    candidates = 0
    two_rmax = 2.0 * rmax
    run_end = start
    up = start
    above_end = start
    for p in range(start, m):
        if p >= run_end:  # a new band starts: find its end, and the band above
            run_end = p + 1
            while run_end < m and sb[run_end] == sb[p]:
                run_end += 1
            up = run_end
            above_end = run_end
            while above_end < m and sb[above_end] == sb[p] + 1:
                above_end += 1
        sa = ss[p]
        reach = sr[p] + rmax
        # later bodies in the same band, then the band above (from just within reach)
        count, candidates = _scan(p, p + 1, run_end, reach, ss, st, sr, sk, split, use_layers, rows, layer, mask,
                                  out_i, out_j, count, candidates)
        while up < above_end and sa - ss[up] >= two_rmax:
            up += 1
        count, candidates = _scan(p, up, above_end, reach, ss, st, sr, sk, split, use_layers, rows, layer, mask,
                                  out_i, out_j, count, candidates)
    return count, candidates


@kernel
def _large_core(pos: np.ndarray, r: np.ndarray, large: np.ndarray, split: int, use_layers: bool,
                rows: np.ndarray, layer: np.ndarray, mask: np.ndarray, out_i: np.ndarray, out_j: np.ndarray,
                count: int) -> int:
    """Each large body against every other (a pair of two large bodies once), appended from ``count`` on."""
    m = len(rows)
    cap = len(out_i)
    for a in range(m):
        if not large[a]:
            continue
        xa, ya = pos[rows[a], 0], pos[rows[a], 1]
        for b in range(m):
            if b == a or (large[b] and b < a):
                continue
            rr = r[a] + r[b]
            xb, yb = pos[rows[b], 0], pos[rows[b], 1]
            if abs(xa - xb) < rr and abs(ya - yb) < rr and _accept(a, b, split, use_layers, rows, layer, mask):
                if count < cap:
                    out_i[count] = min(rows[a], rows[b])
                    out_j[count] = max(rows[a], rows[b])
                count += 1
    return count


@kernel
def sweep_pairs(pos: np.ndarray, radius: np.ndarray, half_margin: float, rows: np.ndarray, split: int,
                use_layers: bool, layer: np.ndarray, mask: np.ndarray, order: np.ndarray, prev_len: int,
                r: np.ndarray, large: np.ndarray, bodies: np.ndarray, sorted_bodies: np.ndarray,
                prev_band: np.ndarray, tmp: np.ndarray, split_rows: np.ndarray,
                cap_hint: int) -> tuple[np.ndarray, np.ndarray, int, bool]:
    """Bounding-square pairs among ``pos[rows]``: returns (i, j, candidates, sorted cold).

    ``i < j`` are rows of ``pos`` whose squares of half-side
    ``radius + half_margin`` overlap (strictly). ``split >= 0`` keeps only
    pairs with one local index below ``split`` and one at or above it (two
    groups swept together); ``use_layers`` keeps only pairs whose layers
    match. ``candidates`` counts the pairs the sweep windows examined.

    ``order[:prev_len]`` and ``prev_band[:prev_len]`` are last call's sort
    and its bands in sorted order (the warm start); on return they are this call's. ``r``,
    ``large``, ``bodies``, ``sorted_bodies``, ``tmp`` and ``split_rows``
    are scratch, at least ``len(rows)`` long (kept by the caller: fresh
    memory each step costs page faults). ``cap_hint`` is a
    guess at the number of pairs (a wrong one costs a retry).
    """
    m = len(rows)
    empty = np.empty(0, dtype=np.intp)
    if m < 2:
        for k in range(m):
            order[k] = k
        return empty, empty, 0, False
    r = r[:m]
    large = large[:m]
    bodies = bodies[:m]
    sorted_bodies = sorted_bodies[:, :m]
    order_m = order[:m]
    lo_x, hi_x, lo_y, hi_y = np.inf, -np.inf, np.inf, -np.inf
    rmin, rmax = np.inf, 0.0
    for k in range(m):  # radii and bounds in one pass
        row = rows[k]
        rk = radius[row] + half_margin
        r[k] = rk
        large[k] = False
        x, y = pos[row, 0], pos[row, 1]
        lo_x = min(lo_x, x)
        hi_x = max(hi_x, x)
        lo_y = min(lo_y, y)
        hi_y = max(hi_y, y)
        rmin = min(rmin, rk)
        rmax = max(rmax, rk)
    rmax_small = rmax
    # large bodies: far above the median radius, at most MAX_LARGE of them, tested directly
    n_large = 0
    if m >= 8 and rmax > LARGE_FACTOR * rmin:  # (else none can be: the median is at least rmin)
        med = np.median(r) if m < 4096 else np.median(r[:: max(1, m // 2048)])
        if rmax > LARGE_FACTOR * med:
            for k in range(m):
                if r[k] > LARGE_FACTOR * med:
                    large[k] = True
                    n_large += 1
            if n_large > MAX_LARGE:
                large[:] = False
                n_large = 0
        if n_large:  # the sweep's bounds and rmax are the small bodies'
            lo_x, hi_x, lo_y, hi_y, rmax_small = np.inf, -np.inf, np.inf, -np.inf, 0.0
            for k in range(m):
                if not large[k]:
                    x, y = pos[rows[k], 0], pos[rows[k], 1]
                    lo_x = min(lo_x, x)
                    hi_x = max(hi_x, x)
                    lo_y = min(lo_y, y)
                    hi_y = max(hi_y, y)
                    rmax_small = max(rmax_small, r[k])
    # the sweep's bands: a hair over 2 * rmax (of the small bodies) high, across the short axis
    # sweep along the long axis, band across the short one; x unless y is clearly longer, so a square
    # world does not flip between the two from one step to the next (a flip costs a cold sort)
    along_x = (hi_x - lo_x) * _AXIS_BIAS >= hi_y - lo_y
    axis_s = 0 if along_x else 1
    # bands fixed in space, their height 2 * rmax rounded up to a step of 2**(1/4): bodies coming and going
    # rarely move every band (which would cost a cold sort)
    scale = 0.0
    if rmax_small > 0:
        height = 2.0 * math.pow(2.0, math.ceil(4.0 * math.log2(rmax_small)) / 4.0)
        scale = _BAND_SLACK / max(height, 2.0 * rmax_small)
    axis_t = 1 - axis_s
    # s, t, r, band: one row per body, gathered once in sorted order
    for k in range(m):
        row = rows[k]
        t = pos[row, axis_t]
        bodies[k, 0] = pos[row, axis_s]
        bodies[k, 1] = t
        bodies[k, 2] = r[k]
        bodies[k, 3] = -np.inf if large[k] else math.floor(t * scale)
    cold = _sort_bodies(bodies, order, prev_len, sorted_bodies, prev_band, tmp[:, :m], split_rows[:, :m])
    cap = max(16, cap_hint)
    while True:
        out_i = np.empty(cap, dtype=np.intp)
        out_j = np.empty(cap, dtype=np.intp)
        count, candidates = 0, 0
        if rmax_small > 0:
            count, candidates = _sweep_core(sorted_bodies, order_m, n_large, rmax_small, split, use_layers, rows,
                                            layer, mask, out_i, out_j)
        if n_large:
            count = _large_core(pos, r, large, split, use_layers, rows, layer, mask, out_i, out_j, count)
        if count <= cap:
            return out_i[:count], out_j[:count], candidates, cold
        cap = count


#: few_against_many tests every (few, many) pair directly below this many of them (the grids cost more there)
FEW_DIRECT_TESTS = 2048
#: cells per axis of few_against_many's masks (each cell: a bit per few body whose reach covers it)
FEW_CELLS = 256


@kernel
def _few_direct(pos: np.ndarray, radius: np.ndarray, half_margin: float, few: np.ndarray,
                many: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`few_against_many` by testing every pair, few by few (the reference order)."""
    cap = 64
    while True:
        out_i = np.empty(cap, dtype=np.intp)
        out_j = np.empty(cap, dtype=np.intp)
        count = 0
        for f in range(len(few)):
            a = few[f]
            xa, ya, ra = pos[a, 0], pos[a, 1], radius[a] + half_margin
            for g in range(len(many)):
                b = many[g]
                rr = ra + (radius[b] + half_margin)
                if abs(pos[b, 0] - xa) < rr and abs(pos[b, 1] - ya) < rr:
                    if count < cap:
                        out_i[count] = min(a, b)
                        out_j[count] = max(a, b)
                    count += 1
        if count <= cap:
            return out_i[:count], out_j[:count]
        cap = count


@kernel
def _cover_cells(cells: np.ndarray, bit: np.uint64, lo: float, hi: float, origin: float, scale: float) -> None:
    """Set ``bit`` in the cells covering ``[lo, hi]`` (one cell more each side: rounding never loses a body).

    Never the two end cells (the grid leaves room for that), so a body clamped there is a candidate of none.
    """
    n = len(cells)
    c0 = max(1, math.floor((lo - origin) * scale) - 1)
    c1 = min(n - 2, math.floor((hi - origin) * scale) + 1)
    for c in range(c0, c1 + 1):
        cells[c] |= bit


@kernel
def _max_radius(radius: np.ndarray, rows: np.ndarray) -> float:
    """The largest of ``radius[rows]`` (0 for none)."""
    r = 0.0
    for k in range(len(rows)):
        r = max(r, radius[rows[k]])
    return r


@kernel
def _few_hits(pos: np.ndarray, radius: np.ndarray, half_margin: float, many: np.ndarray, fx: np.ndarray,
              fy: np.ndarray, fr: np.ndarray, cells_x: np.ndarray, cells_y: np.ndarray, origin_x: float,
              scale_x: float, origin_y: float, scale_y: float, hit_f: np.ndarray, hit_g: np.ndarray,
              per_few: np.ndarray) -> int:
    """The pass of :func:`few_against_many` over ``many``: (few, many) index hits written while they fit, counted."""
    nf = len(fx)
    cap = len(hit_f)
    top = len(cells_x) - 1.0
    count = 0
    for g in range(len(many)):
        b = many[g]
        xb, yb = pos[b, 0], pos[b, 1]
        # off the grid (or NaN): clamped to an end cell, which no reach covers (no branch to mispredict)
        tx = (xb - origin_x) * scale_x
        tx = tx if tx >= 0.0 else 0.0
        tx = tx if tx < top else top
        ty = (yb - origin_y) * scale_y
        ty = ty if ty >= 0.0 else 0.0
        ty = ty if ty < top else top
        bits = cells_x[int(tx)] & cells_y[int(ty)]
        if bits == 0:
            continue
        rb = radius[b] + half_margin
        for f in range(nf):
            if (bits >> np.uint64(f)) & np.uint64(1) == 0:
                continue
            rr = fr[f] + rb
            if abs(xb - fx[f]) < rr and abs(yb - fy[f]) < rr:
                if count < cap:
                    hit_f[count] = f
                    hit_g[count] = g
                    per_few[f + 1] += 1
                count += 1
    return count


@kernel
def few_against_many(pos: np.ndarray, radius: np.ndarray, half_margin: float, few: np.ndarray,
                     many: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bounding-square pairs (lo row, hi row) between each of ``few`` and each of ``many``, few by few.

    The pairs come in the order of testing every one of ``few`` (in turn)
    against every one of ``many`` (in turn): :func:`_few_direct`, which this
    is below ``FEW_DIRECT_TESTS`` tests or above 64 few bodies. Otherwise
    one pass over ``many`` finds its candidates through two masks of
    ``FEW_CELLS`` cells along x and y, each cell holding a bit per few body
    whose reach (its radius plus the largest of ``many``'s, plus the
    margin) covers it; only a body whose two cells share a bit gets the
    exact test, the same test as the direct one. The hits, found many by
    many, are then put few by few (a stable counting sort), so the result is
    exactly the direct one's.
    """
    nf, nm = len(few), len(many)
    if nf * nm < FEW_DIRECT_TESTS or nf > 64:
        return _few_direct(pos, radius, half_margin, few, many)
    r_many = _max_radius(radius, many) + half_margin
    fx = np.empty(nf)
    fy = np.empty(nf)
    fr = np.empty(nf)
    lo_x, hi_x, lo_y, hi_y = np.inf, -np.inf, np.inf, -np.inf
    for f in range(nf):
        a = few[f]
        fx[f], fy[f], fr[f] = pos[a, 0], pos[a, 1], radius[a] + half_margin
        reach = fr[f] + r_many
        lo_x = min(lo_x, fx[f] - reach)
        hi_x = max(hi_x, fx[f] + reach)
        lo_y = min(lo_y, fy[f] - reach)
        hi_y = max(hi_y, fy[f] + reach)
    if not (math.isfinite(lo_x) and math.isfinite(hi_x) and math.isfinite(lo_y) and math.isfinite(hi_y)):
        return _few_direct(pos, radius, half_margin, few, many)
    # a cell must dwarf the rounding of coordinates this far out (else the spare cells might not cover it)
    far = max(max(abs(lo_x), abs(hi_x)), max(abs(lo_y), abs(hi_y)))
    if min(hi_x - lo_x, hi_y - lo_y) <= far * 1e-9:
        return _few_direct(pos, radius, half_margin, few, many)
    cells_x = np.zeros(FEW_CELLS, dtype=np.uint64)
    cells_y = np.zeros(FEW_CELLS, dtype=np.uint64)
    # the grid spans the reach of every few body with two cells spare each side: the cover (one cell wider
    # each side) never reaches the end cells, where bodies off the grid are put
    scale_x = (FEW_CELLS - 4) / max(hi_x - lo_x, 1e-300)
    scale_y = (FEW_CELLS - 4) / max(hi_y - lo_y, 1e-300)
    origin_x = lo_x - 2.0 / scale_x
    origin_y = lo_y - 2.0 / scale_y
    for f in range(nf):
        bit = np.uint64(1) << np.uint64(f)
        reach = fr[f] + r_many
        _cover_cells(cells_x, bit, fx[f] - reach, fx[f] + reach, origin_x, scale_x)
        _cover_cells(cells_y, bit, fy[f] - reach, fy[f] + reach, origin_y, scale_y)
    cap = 64
    while True:  # hits written while they fit; the count is exact either way (then once more, the exact size)
        hit_f = np.empty(cap, dtype=np.intp)
        hit_g = np.empty(cap, dtype=np.intp)
        per_few = np.zeros(nf + 1, dtype=np.intp)
        count = _few_hits(pos, radius, half_margin, many, fx, fy, fr, cells_x, cells_y, origin_x, scale_x, origin_y,
                          scale_y, hit_f, hit_g, per_few)
        if count <= cap:
            break
        cap = count
    for f in range(nf):
        per_few[f + 1] += per_few[f]
    out_i = np.empty(count, dtype=np.intp)
    out_j = np.empty(count, dtype=np.intp)
    for k in range(count):  # few by few, each few's hits in the order of many
        f = hit_f[k]
        at = per_few[f]
        per_few[f] += 1
        a, b = few[f], many[hit_g[k]]
        out_i[at] = min(a, b)
        out_j[at] = max(a, b)
    return out_i, out_j


@kernel
def circle_contacts(pos: np.ndarray, radius: np.ndarray, i: np.ndarray, j: np.ndarray, skin: float,
                    wrapping: bool, edge_x: np.ndarray, edge_y: np.ndarray, wrap_code: int,
                    span_x: float, span_y: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """The pairs among (i, j) whose discs overlap or come within ``skin``: (i, j, normal, depth, overlapping).

    The same arithmetic as the numpy reference
    (:func:`popecs.collisions.narrowphase.circle_contacts_reference`):
    delta ``pos[j] - pos[i]``, squared distance ``dx*dx + dy*dy`` against
    ``(r_i + r_j + skin)**2``, normal ``delta / distance`` (``(1, 0)`` for
    coincident centres), depth ``r_i + r_j - distance``. With ``wrapping``,
    a pair whose two bodies both wrap on an axis (``edge == wrap_code``)
    measures that axis's delta the short way round the span.
    ``overlapping`` counts the kept pairs with depth > 0.
    """
    k = len(i)
    ci = np.empty(k, dtype=np.intp)
    cj = np.empty(k, dtype=np.intp)
    normal = np.empty((k, 2))
    depth = np.empty(k)
    count = 0
    overlapping = 0
    for p in range(k):
        a, b = i[p], j[p]
        dx = pos[b, 0] - pos[a, 0]
        dy = pos[b, 1] - pos[a, 1]
        if wrapping:
            if edge_x[a] == wrap_code and edge_x[b] == wrap_code:
                dx -= span_x * np.rint(dx / span_x)
            if edge_y[a] == wrap_code and edge_y[b] == wrap_code:
                dy -= span_y * np.rint(dy / span_y)
        dist2 = dx * dx + dy * dy
        reach = radius[a] + radius[b]
        limit = reach + skin if skin > 0 else reach
        if not dist2 < limit * limit:
            continue
        dist = math.sqrt(dist2)
        ci[count] = a
        cj[count] = b
        if dist == 0.0:
            normal[count, 0] = 1.0
            normal[count, 1] = 0.0
        else:
            normal[count, 0] = dx / dist
            normal[count, 1] = dy / dist
        d = reach - dist
        depth[count] = d
        if d > 0:
            overlapping += 1
        count += 1
    return ci[:count], cj[:count], normal[:count], depth[:count], overlapping


@kernel
def layer_kinds(layer: np.ndarray, mask: np.ndarray, max_kinds: int
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """The (layer, mask) kinds of body: (keys, rows, starts, count), or count -1 past ``max_kinds`` kinds.

    ``keys`` are ``layer << 32 | mask``, sorted; the rows of kind ``g`` are
    ``rows[starts[g]:starts[g + 1]]``, in increasing order. One pass over the
    rows with a table of at most ``max_kinds`` keys (no sort of N).
    """
    n = len(layer)
    keys = np.empty(max_kinds, dtype=np.uint64)
    kind = np.empty(n, dtype=np.intp)
    nk = 0
    last = -1
    for k in range(n):
        key = (np.uint64(layer[k]) << np.uint64(32)) | np.uint64(mask[k])
        if last >= 0 and keys[last] == key:
            kind[k] = last
            continue
        found = -1
        for g in range(nk):
            if keys[g] == key:
                found = g
                break
        if found < 0:
            if nk == max_kinds:
                return keys[:0], kind[:0], np.zeros(1, dtype=np.intp), -1
            keys[nk] = key
            found = nk
            nk += 1
        kind[k] = found
        last = found
    perm = np.argsort(keys[:nk])
    rank = np.empty(nk, dtype=np.intp)
    for g in range(nk):
        rank[perm[g]] = g
    starts = np.zeros(nk + 1, dtype=np.intp)
    for k in range(n):
        starts[rank[kind[k]] + 1] += 1
    for g in range(nk):
        starts[g + 1] += starts[g]
    fill = starts[:nk].copy()
    rows = np.empty(n, dtype=np.intp)
    for k in range(n):
        g = rank[kind[k]]
        rows[fill[g]] = k
        fill[g] += 1
    return keys[:nk][perm], rows, starts, nk


@kernel
def refresh_layer_kinds(kept_layer: np.ndarray, kept_mask: np.ndarray, kept_n: int, kind_of: np.ndarray,
                        keys: np.ndarray, layer: np.ndarray, mask: np.ndarray, rows: np.ndarray, starts: np.ndarray,
                        new_rows: np.ndarray, new_starts: np.ndarray) -> int:
    """:func:`layer_kinds` again from last call's answer: 0 nothing changed, 1 made anew, -1 the kinds changed.

    The kept answer: ``rows`` / ``starts`` (each kind's rows, ascending, kind
    by kind, as :func:`layer_kinds` gives them) for the values
    ``kept_layer[:kept_n]`` / ``kept_mask[:kept_n]``, with ``kind_of[:kept_n]``
    each row's kind (an index into the sorted ``keys``); the kept arrays are
    at least ``len(layer)`` long. A row holding its kept values keeps its
    kind; any other is looked up among ``keys`` (and its kept values and
    kind updated). Returns 0 (touching nothing else) when every row holds
    its kept values. Otherwise each kind's list is its kept rows below the
    first row whose kind changed (or the kept rows' end), then its rows from
    there on, written to ``new_rows`` / ``new_starts``: exactly what
    :func:`layer_kinds` gives for the new values, at the cost of the rows
    that changed kind (or came) rather than of every row. Returns -1,
    leaving the kept arrays half updated, when a row is of a kind not in
    ``keys`` or a kind has no rows left (the caller then finds the kinds
    from scratch).
    """
    n = len(layer)
    nk = len(keys)
    common = min(n, kept_n)
    lo = common  # the first row whose kind changed: the rows from here on are listed again
    changed = n != kept_n
    last_key = np.uint64(0)
    last_kind = -1
    for k in range(n):
        if k < kept_n and kept_layer[k] == layer[k] and kept_mask[k] == mask[k]:
            continue
        changed = True
        key = (np.uint64(layer[k]) << np.uint64(32)) | np.uint64(mask[k])
        if last_kind < 0 or key != last_key:
            last_kind = -1
            for g in range(nk):
                if keys[g] == key:
                    last_kind = g
                    break
            if last_kind < 0:
                return -1
            last_key = key
        if k < lo and kind_of[k] != last_kind:
            lo = k
        kind_of[k] = last_kind
        kept_layer[k] = layer[k]
        kept_mask[k] = mask[k]
    if not changed:
        return 0
    keep = np.empty(nk, dtype=np.intp)
    for g in range(nk):  # each kind's kept rows below lo: a prefix of its ascending list
        keep[g] = np.searchsorted(rows[starts[g]:starts[g + 1]], lo)
    added = np.zeros(nk, dtype=np.intp)
    for k in range(lo, n):
        added[kind_of[k]] += 1
    new_starts[0] = 0
    for g in range(nk):
        new_starts[g + 1] = new_starts[g] + keep[g] + added[g]
        if new_starts[g + 1] == new_starts[g]:
            return -1
    fill = np.empty(nk, dtype=np.intp)
    for g in range(nk):
        new_rows[new_starts[g]:new_starts[g] + keep[g]] = rows[starts[g]:starts[g] + keep[g]]
        fill[g] = new_starts[g] + keep[g]
    for k in range(lo, n):
        g = kind_of[k]
        new_rows[fill[g]] = k
        fill[g] += 1
    return 1


@kernel
def any_code(edge_x: np.ndarray, edge_y: np.ndarray, code: int) -> bool:
    """Whether any body has edge strategy ``code`` on either axis."""
    for k in range(len(edge_x)):  # noqa: SIM110 (numba compiles loops, not any() over a generator)
        if edge_x[k] == code or edge_y[k] == code:
            return True
    return False


@kernel
def same_values(kept_layer: np.ndarray, kept_mask: np.ndarray, layer: np.ndarray, mask: np.ndarray) -> bool:
    """Whether ``layer`` and ``mask`` hold exactly the kept values (same lengths, same entries)."""
    if len(kept_layer) != len(layer) or len(kept_mask) != len(mask):
        return False
    for k in range(len(layer)):  # noqa: SIM110 (numba compiles loops, not all() over a generator)
        if kept_layer[k] != layer[k] or kept_mask[k] != mask[k]:
            return False
    return True


@kernel
def sweep_contacts(pos: np.ndarray, radius: np.ndarray, half_margin: float, rows: np.ndarray, use_layers: bool,
                   layer: np.ndarray, mask: np.ndarray, order: np.ndarray, prev_len: int, r: np.ndarray,
                   large: np.ndarray, bodies: np.ndarray, sorted_bodies: np.ndarray, prev_band: np.ndarray,
                   tmp: np.ndarray, split_rows: np.ndarray, cap_hint: int, skin: float
                   ) -> tuple[int, int, bool, np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """:func:`sweep_pairs` then :func:`circle_contacts` on its pairs, in one call (the collision step's detection).

    Returns (pairs, candidates, sorted cold, i, j, normal, depth, overlapping):
    exactly what the two calls give, without the round trip through Python
    (no wrapping: the collision system measures ghost pairs apart).
    """
    i, j, candidates, cold = sweep_pairs(pos, radius, half_margin, rows, -1, use_layers, layer, mask, order, prev_len,
                                         r, large, bodies, sorted_bodies, prev_band, tmp, split_rows, cap_hint)
    no_edges = np.empty(0, dtype=np.int8)
    ci, cj, normal, depth, overlapping = circle_contacts(pos, radius, i, j, skin, False, no_edges, no_edges, 0,
                                                         1.0, 1.0)
    return len(i), candidates, cold, ci, cj, normal, depth, overlapping
