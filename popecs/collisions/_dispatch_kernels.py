"""Compiled loops of the rule dispatch (see :mod:`popecs.accel`): telling enter from stay, orienting events.

Each replaces a dozen or more small numpy calls of
:meth:`popecs.collisions.system.CollisionSystem._dispatch` (at 10k bodies
~2,000 contacts, where the calls' fixed cost, not the arithmetic, set the
time) with one pass. The numpy forms they replace stay as references:
:meth:`popecs.collisions.handlers.ContactTracker.update` and
:func:`popecs.collisions.system._contact_table`; tests hold the two equal.
"""
from __future__ import annotations

import numpy as np

from popecs.accel import kernel


@kernel
def contact_keys(entity: np.ndarray, ci: np.ndarray, cj: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """Each contact's pair key, (low entity id << 32) | high id, for rows ``ci[k]``, ``cj[k]``."""
    m = ci.shape[0]
    keys = np.empty(m, dtype=np.int64)
    for k in range(m):
        a = entity[ci[k]]
        b = entity[cj[k]]
        if a < b:
            keys[k] = (a << 32) | b
        else:
            keys[k] = (b << 32) | a
    return keys


@kernel
def classify_sorted(keys: np.ndarray, order: np.ndarray, overlapping: np.ndarray, depth: np.ndarray, skin: float,
                    active: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover
    """(entered, stayed, exited, touching) of contacts with pair ``keys`` (``order`` sorts them) against ``active``.

    A contact touches when it overlaps, or when it touched last step (its
    key is in the sorted ``active``) and its gap is under ``skin``.
    ``entered`` / ``stayed`` are the touching contacts' indices, new and
    kept, in key order; ``exited`` the active keys no contact touches now;
    ``touching`` the sorted keys that touch (the next ``active``). The sort
    itself is numpy's (``np.argsort``: several times faster than a compiled one).
    """
    m = keys.shape[0]
    n_active = active.shape[0]
    kept = np.zeros(n_active, dtype=np.bool_)
    entered = np.empty(m, dtype=np.intp)
    stayed = np.empty(m, dtype=np.intp)
    touching = np.empty(m, dtype=np.int64)
    n_enter = 0
    n_stay = 0
    n_touch = 0
    p = 0
    for q in range(m):
        k = order[q]
        key = keys[k]
        while p < n_active and active[p] < key:
            p += 1
        was = p < n_active and active[p] == key
        if overlapping[k] or (was and depth[k] > -skin):
            touching[n_touch] = key
            n_touch += 1
            if was:
                stayed[n_stay] = k
                n_stay += 1
                kept[p] = True
            else:
                entered[n_enter] = k
                n_enter += 1
    n_exit = 0
    for p in range(n_active):
        if not kept[p]:
            n_exit += 1
    exited = np.empty(n_exit, dtype=np.int64)
    n_exit = 0
    for p in range(n_active):
        if not kept[p]:
            exited[n_exit] = active[p]
            n_exit += 1
    return entered[:n_enter].copy(), stayed[:n_stay].copy(), exited, touching[:n_touch].copy()


@kernel
def orient_contacts(entity: np.ndarray, ci: np.ndarray, cj: np.ndarray, normal: np.ndarray, depth: np.ndarray,
                    keys: np.ndarray, at: np.ndarray
                    ) -> tuple[np.ndarray, ...]:  # pragma: no cover - compiled
    """The contacts at ``at`` as (lo, hi, row_lo, row_hi, normal, depth, key): lower id first, normal lo -> hi."""
    m = at.shape[0]
    lo = np.empty(m, dtype=np.int64)
    hi = np.empty(m, dtype=np.int64)
    row_lo = np.empty(m, dtype=np.intp)
    row_hi = np.empty(m, dtype=np.intp)
    out_normal = np.empty((m, 2), dtype=np.float64)
    out_depth = np.empty(m, dtype=np.float64)
    out_key = np.empty(m, dtype=np.int64)
    for q in range(m):
        k = at[q]
        i = ci[k]
        j = cj[k]
        a = entity[i]
        b = entity[j]
        if a > b:
            lo[q], hi[q], row_lo[q], row_hi[q] = b, a, j, i
            out_normal[q, 0] = -normal[k, 0]
            out_normal[q, 1] = -normal[k, 1]
        else:
            lo[q], hi[q], row_lo[q], row_hi[q] = a, b, i, j
            out_normal[q, 0] = normal[k, 0]
            out_normal[q, 1] = normal[k, 1]
        out_depth[q] = depth[k]
        out_key[q] = keys[k]
    return lo, hi, row_lo, row_hi, out_normal, out_depth, out_key
