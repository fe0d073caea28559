"""Broadphase: which pairs of bodies might touch, found over whole columns at once.

The method is a *banded sort-and-sweep*, compiled
(:mod:`popecs.collisions._kernels`). Bodies are cut into bands across the
world's short axis, each band a hair over ``2 * rmax`` high (so any two
touching discs lie in the same band or in neighbouring bands), and sorted
once per step by (band, coordinate ``s`` along the long axis, row). Each
body is paired with the later bodies of its own band, and the bodies of the
band above, whose ``s`` lies within reach, and each such candidate gets the
exact test. Work and memory grow with N plus the number of pairs found,
never with N**2, whatever the world's shape: a long thin world has few
bands, a square one many.

The sort is warm-started from the previous step's order (then almost
sorted: an insertion sort, close to linear), with a cold stable sort when
the warm start is far off. The order by (band, s, row) is unique, so the
pairs, and their order, depend only on the current state, never on
history: a loaded save steps exactly like the original.

A handful of discs much bigger than the rest (a hoop among balls) would
widen every band and every window, so bodies over ``LARGE_FACTOR`` times
the median radius are taken out of the sweep and tested against everyone
directly (N work each).

The pair test is on bounding squares: rows ``i < j`` are a candidate pair
when ``|x_i - x_j| < r_i + r_j + margin`` and the same holds for ``y``, and
their layers match (see :func:`layers_match`). The narrowphase then keeps
the pairs whose discs overlap. Bodies do not collide across a wrapping edge
here; the collision system adds ghosts for that (:mod:`popecs.collisions.wrap`).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from popecs.collisions import _kernels
from popecs.collisions._kernels import LARGE_FACTOR, MAX_LARGE

__all__ = ["LARGE_FACTOR", "MAX_GROUPS", "MAX_LARGE", "LayerGroups", "SweepBroadphase", "brute_force_pairs",
           "candidate_pairs", "layer_groups_from_scratch", "layers_match"]

#: at most this many (layer, mask) kinds of body are swept group by group
MAX_GROUPS = 16

_EMPTY = np.empty(0, dtype=np.intp)
_NO_LAYERS = np.empty(0, dtype=np.uint32)
_NO_EDGES = np.empty(0, dtype=np.int8)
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
    ``sorts`` counts the sorts (one per sweep: one a step when every body
    may meet every other, one per swept group otherwise), ``cold_sorts``
    those that could not use the last step's order. The (layer, mask) groups are kept from step to step
    (:class:`LayerGroups`) and updated only when the layers or masks change
    or rows come and go; ``group_builds`` counts the updates.
    """

    def __init__(self) -> None:
        self._work: dict[tuple[Any, ...], _SweepWork] = {}
        self.last_candidates = 0
        self.sorts = 0
        self.cold_sorts = 0
        self.layer_groups = LayerGroups()
        self._rows = np.arange(1024, dtype=np.intp)

    def pairs(self, pos: np.ndarray, radius: np.ndarray, layer: np.ndarray | None = None,
              mask: np.ndarray | None = None, *, margin: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Row pairs (i, j), i < j, whose bounding squares (grown by ``margin``) overlap and whose layers match.

        ``pos`` is (N, 2), ``radius`` (N,); ``layer`` and ``mask`` are uint32
        (N,) or None for "everything collides". Both results are intp arrays,
        in an order that depends only on the arguments.

        Bodies are grouped by their (layer, mask); only groups that accept
        each other are swept together, so ten thousand balls that ignore one
        another cost a sweep of nothing plus one player against them all,
        not the million overlapping ball pairs a filter-afterwards would see.
        """
        n = len(radius)
        self.last_candidates = 0
        if n < 2:
            return _EMPTY, _EMPTY
        if not (margin >= 0 and math.isfinite(margin)):
            raise ValueError(f"broadphase margin must be finite and >= 0, got {margin!r}")
        pos = np.ascontiguousarray(pos, dtype=np.float64)
        radius = np.ascontiguousarray(radius, dtype=np.float64)
        half = 0.5 * margin
        groups = self._layer_groups(layer, mask)
        if groups is None:  # everything collides with everything, or too many kinds to be worth splitting
            if len(self._rows) < n:
                self._rows = np.arange(2 * n, dtype=np.intp)
            if self.layer_groups.filter and layer is not None and mask is not None:
                return self._sweep(("all",), pos, radius, half, self._rows[:n], -1, _as_u32(layer), _as_u32(mask))
            return self._sweep(("all",), pos, radius, half, self._rows[:n], -1, None, None)
        return self._grouped_pairs(pos, radius, half, groups)

    def _grouped_pairs(self, pos: np.ndarray, radius: np.ndarray, half: float,
                       groups: list[_Group]) -> tuple[np.ndarray, np.ndarray]:
        """The pairs of each layer group in turn (swept, or a few bodies tested against many), concatenated."""
        i_parts, j_parts = [], []
        for g in groups:
            if g.rows_b is None:
                i, j = self._sweep(("group", g.a), pos, radius, half, g.rows_a, -1, None, None)
            elif g.few is not None and g.many is not None:
                i, j = _kernels.few_against_many(pos, radius, half, g.few, g.many)
            else:  # two big groups: sweep them together, keep the pairs across
                i, j = self._sweep(("cross", g.a, g.b), pos, radius, half, g.both, len(g.rows_a), None, None)
            if len(i):
                i_parts.append(i)
                j_parts.append(j)
        if not i_parts:
            return _EMPTY, _EMPTY
        if len(i_parts) == 1:
            return i_parts[0], j_parts[0]
        return np.concatenate(i_parts), np.concatenate(j_parts)

    def contacts(self, pos: np.ndarray, radius: np.ndarray, layer: np.ndarray | None = None,
                 mask: np.ndarray | None = None, *, margin: float = 0.0, skin: float = 0.0
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int, int]:
        """:meth:`pairs`, then the narrowphase on them: (i, j, normal, depth, pairs, overlapping).

        Exactly ``circle_contacts(pos, radius, *pairs(...), skin=skin)``'s
        arrays (see :func:`popecs.collisions.narrowphase.circle_contacts`),
        plus how many broadphase pairs there were and how many contacts
        overlap. Where every body may meet every other (no layer groups)
        this is one compiled call.
        """
        n = len(radius)
        pos = np.ascontiguousarray(pos, dtype=np.float64)
        radius = np.ascontiguousarray(radius, dtype=np.float64)
        if n < 2 or not (margin >= 0 and math.isfinite(margin)):
            i, j = self.pairs(pos, radius, layer, mask, margin=margin)  # (nothing to find, or the margin's error)
        elif (groups := self._layer_groups(layer, mask)) is not None:
            self.last_candidates = 0
            i, j = self._grouped_pairs(pos, radius, 0.5 * margin, groups)
        else:
            self.last_candidates = 0
            filtering = self.layer_groups.filter and layer is not None and mask is not None
            if len(self._rows) < n:
                self._rows = np.arange(2 * n, dtype=np.intp)
            work = self._work_for(("all",), n)
            count, candidates, cold, ci, cj, normal, depth, overlapping = _kernels.sweep_contacts(
                pos, radius, 0.5 * margin, self._rows[:n], filtering,
                _as_u32(layer) if filtering and layer is not None else _NO_LAYERS,
                _as_u32(mask) if filtering and mask is not None else _NO_LAYERS, work.order, work.length, work.r,
                work.large, work.bodies, work.sorted, work.band, work.tmp, work.split, work.pairs_hint, float(skin))
            self._done(work, n, count, candidates, cold)
            return ci, cj, normal, depth, count, overlapping
        ci, cj, normal, depth, overlapping = _kernels.circle_contacts(pos, radius, i, j, float(skin), False,
                                                                      _NO_EDGES, _NO_EDGES, 0, 1.0, 1.0)
        return ci, cj, normal, depth, len(i), overlapping

    def _work_for(self, slot: tuple[Any, ...], m: int) -> _SweepWork:
        work = self._work.get(slot)
        if work is None:
            work = self._work[slot] = _SweepWork()
        work.reserve(m)
        return work

    def _done(self, work: _SweepWork, m: int, pairs: int, candidates: int, cold: bool) -> None:
        work.length = m
        work.pairs_hint = pairs + (pairs >> 2) + 16
        self.last_candidates += candidates
        self.sorts += 1
        self.cold_sorts += bool(cold)

    def _sweep(self, slot: tuple[Any, ...], pos: np.ndarray, radius: np.ndarray, half: float, rows: np.ndarray,
               split: int, layer: np.ndarray | None, mask: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """One kernel sweep over ``rows``, warm-started from (and keeping) the order of this ``slot``."""
        m = len(rows)
        work = self._work_for(slot, m)
        use_layers = layer is not None and mask is not None
        i, j, candidates, cold = _kernels.sweep_pairs(
            pos, radius, half, rows, split, use_layers, layer if layer is not None else _NO_LAYERS,
            mask if mask is not None else _NO_LAYERS, work.order, work.length, work.r, work.large, work.bodies,
            work.sorted, work.band, work.tmp, work.split, work.pairs_hint)
        self._done(work, m, len(i), candidates, cold)
        return i, j

    @property
    def group_builds(self) -> int:
        """How many times the layer groups were made or updated (see :class:`LayerGroups`)."""
        return self.layer_groups.builds

    def _layer_groups(self, layer: np.ndarray | None, mask: np.ndarray | None) -> list[_Group] | None:
        """The groups to sweep for these layers and masks (None: one sweep of everything)."""
        if layer is None or mask is None:
            return None
        return self.layer_groups.update(_as_u32(layer), _as_u32(mask))


class _SweepWork:
    """One sweep's kept state: last step's sort order and bands (the warm start) and scratch arrays, grown as needed."""

    def __init__(self) -> None:
        self.length = 0  # order[:length] is the last sort
        self.pairs_hint = 64
        self.order = np.empty(0, dtype=np.intp)
        self.r = np.empty(0)
        self.large = np.empty(0, dtype=np.bool_)
        self.bodies = np.empty((0, 4))
        self.sorted = np.empty((4, 0))
        self.band = np.empty(0)
        self.tmp = np.empty((4, 0))
        self.split = np.empty((2, 0), dtype=np.intp)

    def reserve(self, m: int) -> None:
        """Make every array hold at least ``m`` rows (keeping the order)."""
        if len(self.order) >= m:
            return
        cap = max(64, 2 * m)
        order = np.empty(cap, dtype=np.intp)
        order[: self.length] = self.order[: self.length]
        self.order = order
        band = np.empty(cap)
        band[: self.length] = self.band[: self.length]
        self.band = band
        self.tmp = np.empty((4, cap))
        self.split = np.empty((2, cap), dtype=np.intp)
        self.r = np.empty(cap)
        self.large = np.empty(cap, dtype=np.bool_)
        self.bodies = np.empty((cap, 4))
        self.sorted = np.empty((4, cap))


class _Group:
    """Two (layer, mask) kinds that collide: ``rows_b`` None for a kind against itself.

    ``few`` / ``many``: set when one side has at most MAX_LARGE rows (then
    tested directly); ``both``: the rows of a and b, for a sweep across.
    """

    def __init__(self, a: int, b: int, rows_a: np.ndarray, rows_b: np.ndarray | None) -> None:
        self.a, self.b = a, b
        self.set_rows(rows_a, rows_b)

    def set_rows(self, rows_a: np.ndarray, rows_b: np.ndarray | None) -> None:
        """The two kinds' rows now (after rows came, went or changed kind)."""
        self.rows_a, self.rows_b = rows_a, rows_b
        self.few: np.ndarray | None = None
        self.many: np.ndarray | None = None
        self.both = rows_a
        if rows_b is not None:
            if min(len(rows_a), len(rows_b)) <= MAX_LARGE:
                self.few, self.many = (rows_a, rows_b) if len(rows_a) <= len(rows_b) else (rows_b, rows_a)
            else:
                self.both = np.concatenate((rows_a, rows_b))


def _as_u32(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.uint32)


class LayerGroups:
    """The broadphase's (layer, mask) groups, kept across steps: the one place they are made and updated.

    :meth:`update` is called once a step with the rows' layers and masks and
    returns the groups to sweep (None: one sweep of every body, which must
    test layers when ``filter`` is set). Its answer is always what a
    from-scratch build (:func:`layer_groups_from_scratch`) gives for the same
    values; it is only cheaper to get:

    - the rows' kinds (their distinct (layer, mask) values, at most
      MAX_GROUPS of them) are kept with the values they came from; a step
      whose rows hold the same values costs one compiled compare;
    - when rows come or go or change (a flush, a body put on another layer)
      and every row is still of a kept kind, one compiled pass looks up
      only the rows whose values changed and lists each kind's rows again
      (:func:`popecs.collisions._kernels.refresh_layer_kinds`); the groups
      are then cut from those lists;
    - only when a kind appears or vanishes are the kinds found from scratch
      (:func:`popecs.collisions._kernels.layer_kinds`).

    ``builds`` counts the updates that changed the rows or kinds,
    ``kind_builds`` the from-scratch ones among them.
    """

    def __init__(self) -> None:
        self.groups: list[_Group] | None = None
        self.filter = False
        self.builds = 0
        self.kind_builds = 0
        self._n = -1  # rows the kept answer is for; -1: none yet
        self._keys: np.ndarray | None = None  # the kinds' keys (layer << 32 | mask), sorted; None: too many kinds
        self._layer = np.empty(0, dtype=np.uint32)  # the values the kept answer came from (capacity long)
        self._mask = np.empty(0, dtype=np.uint32)
        self._kind_of = np.empty(0, dtype=np.intp)  # each row's kind (an index into _keys)
        self._rows = np.empty(0, dtype=np.intp)  # each kind's rows, ascending, kind by kind
        self._starts = np.zeros(MAX_GROUPS + 1, dtype=np.intp)
        self._spare_rows = np.empty(0, dtype=np.intp)  # where the next update writes (then the two swap)
        self._spare_starts = np.zeros(MAX_GROUPS + 1, dtype=np.intp)

    def update(self, layer: np.ndarray, mask: np.ndarray) -> list[_Group] | None:
        """The groups for rows with these ``layer`` and ``mask`` values (uint32, C-contiguous, one per row)."""
        n = len(layer)
        if self._n >= 0 and self._keys is not None:
            self._reserve(n)
            status = _kernels.refresh_layer_kinds(self._layer, self._mask, self._n, self._kind_of, self._keys, layer,
                                                  mask, self._rows, self._starts, self._spare_rows, self._spare_starts)
            if status == 0:
                return self.groups
            if status > 0:  # the new lists were written to the spare arrays: they become the kept ones
                self._rows, self._spare_rows = self._spare_rows, self._rows
                self._starts, self._spare_starts = self._spare_starts, self._starts
                self._n = n
                self.builds += 1
                if self.groups is not None:  # (None: every kind accepts every other, whichever rows they hold)
                    kind_rows = _kind_rows(self._rows, self._starts, len(self._keys))
                    for group in self.groups:  # the same pairs of kinds, their rows now
                        group.set_rows(kind_rows[group.a], None if group.a == group.b else kind_rows[group.b])
                return self.groups
        elif self._n == n and _kernels.same_values(self._layer[:n], self._mask[:n], layer, mask):
            return self.groups  # more kinds than MAX_GROUPS, the same values as last step
        self._from_scratch(layer, mask)
        return self.groups

    def _from_scratch(self, layer: np.ndarray, mask: np.ndarray) -> None:
        n = len(layer)
        self.builds += 1
        self.kind_builds += 1
        self._reserve(n)
        self._layer[:n], self._mask[:n] = layer, mask
        self._n = n
        keys, rows, starts, count = _kernels.layer_kinds(layer, mask, MAX_GROUPS)
        if count < 0:
            self._keys = None
            self.groups = None
            self.filter = not (bool((mask == _ALL_BITS).all()) and bool((layer != 0).all()))
            return
        self._keys = keys
        self._rows[:n] = rows
        self._starts[: count + 1] = starts
        for g in range(count):  # bounded by MAX_GROUPS
            self._kind_of[rows[starts[g]:starts[g + 1]]] = g
        self.filter = False
        g_layer, g_mask = _kind_values(keys)
        every_accepts = bool((g_mask == _ALL_BITS).all()) and bool((g_layer != 0).all())
        self.groups = None if every_accepts else _groups_of_kinds(keys, self._rows, self._starts)

    def _reserve(self, n: int) -> None:
        """Make the kept arrays hold at least ``n`` rows (keeping their first ``_n``)."""
        if len(self._layer) >= n:
            return
        cap = max(64, 2 * n)
        keep = max(self._n, 0)
        for name in ("_layer", "_mask", "_kind_of", "_rows", "_spare_rows"):
            old = getattr(self, name)
            new = np.zeros(cap, dtype=old.dtype)
            new[:keep] = old[:keep]
            setattr(self, name, new)


def _kind_values(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The (layer, mask) of each kind key."""
    return (keys >> np.uint64(32)).astype(np.uint32), (keys & np.uint64(0xFFFFFFFF)).astype(np.uint32)


def _kind_rows(rows: np.ndarray, starts: np.ndarray, count: int) -> list[np.ndarray]:
    """Each kind's rows (views of ``rows``)."""
    bounds = starts[: count + 1].tolist()
    return [rows[bounds[g]:bounds[g + 1]] for g in range(count)]


def _groups_of_kinds(keys: np.ndarray, rows: np.ndarray, starts: np.ndarray) -> list[_Group]:
    """The groups to sweep: each pair of kinds (a kind with itself too) whose layers and masks accept each other."""
    count = len(keys)
    g_layer, g_mask = _kind_values(keys)
    kind_rows = _kind_rows(rows, starts, count)
    out = []
    for a in range(count):
        for b in range(a, count):
            if (g_layer[a] & g_mask[b]) and (g_layer[b] & g_mask[a]):
                out.append(_Group(a, b, kind_rows[a], None if a == b else kind_rows[b]))
    return out


def layer_groups_from_scratch(layer: np.ndarray, mask: np.ndarray) -> tuple[list[_Group] | None, bool]:
    """(groups, filter): the (layer, mask) groups to sweep, or None with whether one sweep must filter layers.

    None when every body accepts every other (one sweep does it all, no
    filter) or there are more than MAX_GROUPS kinds of body (one sweep that
    filters by layers is then simpler). The kinds come from one pass over
    the rows (no sort of N), in the order of their (layer, mask) values.
    What :class:`LayerGroups` keeps always equals this (the tests' reference).
    """
    groups = LayerGroups()
    groups.update(_as_u32(layer), _as_u32(mask))
    return groups.groups, groups.filter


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
