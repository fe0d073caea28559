"""Compiled kernels for the armed system (:mod:`popecs.combat.system`).

- :func:`steer`: each missile's acceleration toward its target (Pop's seek)
  and its heading along its velocity, in one pass over the missiles;
  :func:`steer_nearest` finds each missile's nearest target and steers it
  in the same pass over the shot column.
- :func:`shot_contacts`: the step's touching contacts that involve a shot,
  and the shots they stop, in one pass over the contacts.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel


@kernel
def steer(rows: np.ndarray, target: np.ndarray, target_pos: np.ndarray, pos: np.ndarray, vel: np.ndarray,
          acc: np.ndarray, heading: np.ndarray, max_speed: np.ndarray, fallback_speed: float,
          homing: float) -> None:
    """Missile rows ``rows`` seek ``target_pos[target[k]]`` (-1: no target, no push).

    The push is Pop's ObjectSeek: the change ``top * dir - v`` from the
    velocity to full speed toward the target, rescaled to length
    ``homing``, written to ``acc``; ``top`` is the missile's ``max_speed``
    (or, where that is infinite, the larger of its speed and
    ``fallback_speed``). A moving missile's heading turns along its velocity.
    """
    for k in range(len(rows)):
        r = rows[k]
        vx, vy = vel[r, 0], vel[r, 1]
        speed = math.sqrt(vx * vx + vy * vy)
        ax = 0.0
        ay = 0.0
        t = target[k]
        if t >= 0:
            dx = target_pos[t, 0] - pos[r, 0]
            dy = target_pos[t, 1] - pos[r, 1]
            dist = math.sqrt(dx * dx + dy * dy)
            if dist > 0.0:
                top = max_speed[r]
                if not math.isfinite(top):
                    top = max(speed, fallback_speed)
                wx = dx / dist * top - vx
                wy = dy / dist * top - vy
                size = math.sqrt(wx * wx + wy * wy)
                if size > 0.0:
                    ax = wx * (homing / size)
                    ay = wy * (homing / size)
        acc[r, 0] = ax
        acc[r, 1] = ay
        if speed > 0.0:
            heading[r] = math.atan2(vy, vx)


@kernel
def shots_of(shooter: np.ndarray, weapon: np.ndarray, index: int, firing: np.ndarray) -> np.ndarray:
    """The rows whose ``weapon`` is ``index`` and whose ``shooter`` is in ``firing`` (sorted ids), ascending."""
    out = np.empty(len(shooter), dtype=np.intp)
    count = 0
    m = len(firing)
    if m == 0:
        return out[:0]
    for r in range(len(shooter)):
        if weapon[r] != index:
            continue
        s = shooter[r]
        lo, hi = 0, m
        while lo < hi:  # binary search of the firing shooters
            mid = (lo + hi) >> 1
            if firing[mid] < s:
                lo = mid + 1
            else:
                hi = mid
        if lo < m and firing[lo] == s:
            out[count] = r
            count += 1
    return out[:count]


@kernel
def nearest_few(rows: np.ndarray, pos: np.ndarray, target_pos: np.ndarray, max_d2: float,
                exclude: np.ndarray) -> np.ndarray:
    """For each of ``rows``, the index of the nearest of a few ``target_pos`` within ``max_d2`` (-1: none).

    Every pair is compared (rows x targets): for a handful of targets this
    beats a sorted sweep. Equal distances go to the lowest target index,
    as :func:`popecs.physics.targets.nearest` does. ``exclude[k]`` is a
    target index row ``k`` must not get (-1: none; an empty array: none for all).
    """
    out = np.full(len(rows), -1, dtype=np.intp)
    skip_any = len(exclude) > 0
    for k in range(len(rows)):
        r = rows[k]
        best = max_d2
        skip = exclude[k] if skip_any else -1
        for t in range(len(target_pos)):
            if t == skip:
                continue
            dx = target_pos[t, 0] - pos[r, 0]
            dy = target_pos[t, 1] - pos[r, 1]
            d2 = dx * dx + dy * dy
            if d2 < best or (d2 == best and out[k] < 0):
                best = d2
                out[k] = t
    return out


@kernel
def shot_contacts(i: np.ndarray, j: np.ndarray, depth: np.ndarray, shot: np.ndarray, solid: np.ndarray,
                  plain: int, missile: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The touching contacts (``depth > 0``) that involve a shot, in one pass over the contacts.

    Returns ``(a, b, stops)``: ``a[k]`` a shot row touching row ``b[k]``
    (first every contact whose ``i`` is a shot, as (i, j), then every one
    whose ``j`` is, as (j, i), each in contact order: numpy's
    ``concatenate([i[si], j[sj]])``), and the shot rows that stop there
    (a ``plain`` or ``missile`` shot touching a ``solid`` body or another
    shot; a row may appear more than once).
    """
    n = len(i)
    a = np.empty(2 * n, dtype=np.intp)
    b = np.empty(2 * n, dtype=np.intp)
    stops = np.empty(2 * n, dtype=np.intp)
    count = 0
    n_stops = 0
    for side in range(2):
        for k in range(n):
            if not depth[k] > 0.0:
                continue
            me, other = (i[k], j[k]) if side == 0 else (j[k], i[k])
            kind = shot[me]
            if kind <= 0:
                continue
            a[count] = me
            b[count] = other
            count += 1
            if kind in (plain, missile) and (solid[other] or shot[other] > 0):
                stops[n_stops] = me
                n_stops += 1
    return a[:count], b[:count], stops[:n_stops]


@kernel
def steer_nearest(shot: np.ndarray, shot_weapon: np.ndarray, missile: int, index: int, target_pos: np.ndarray,
                  max_d2: float, pos: np.ndarray, vel: np.ndarray, acc: np.ndarray, heading: np.ndarray,
                  max_speed: np.ndarray, fallback_speed: float, homing: float) -> int:
    """:func:`nearest_few` then :func:`steer` for every ``missile`` row of weapon ``index`` (-1: any), in one pass.

    The rows are found by scanning ``shot`` (no row array is gathered); the
    arithmetic is theirs, so the result is the same bit for bit. Returns
    how many missiles it steered.
    """
    rows = np.empty(1, dtype=np.intp)
    target = np.empty(1, dtype=np.intp)
    steered = 0
    for r in range(len(shot)):
        if shot[r] != missile or (index >= 0 and shot_weapon[r] != index):
            continue
        best = max_d2
        found = -1
        for t in range(len(target_pos)):
            dx = target_pos[t, 0] - pos[r, 0]
            dy = target_pos[t, 1] - pos[r, 1]
            d2 = dx * dx + dy * dy
            if d2 < best or (d2 == best and found < 0):
                best = d2
                found = t
        rows[0] = r
        target[0] = found
        steer(rows, target, target_pos, pos, vel, acc, heading, max_speed, fallback_speed, homing)
        steered += 1
    return steered



@kernel
def shot_hits(ea: np.ndarray, eb: np.ndarray, kind: np.ndarray, rubber: int,
              active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Which shot-target pairs (shot ids ``ea``, target ids ``eb``, shot kinds ``kind``) hit this step.

    Each pair's key is ``(ea << 32) | eb``. A non-``rubber`` shot hits the
    target of its lowest key (its lowest-id target); a rubber pair hits
    when its key is not in ``active`` (the sorted keys of the rubber pairs
    touching last step). Returns the hits (indices into the pairs, one per
    key, in key order) and the sorted unique keys of this step's rubber
    pairs (the next ``active``).
    """
    n = len(ea)
    keys = (ea << 32) | eb
    order = np.argsort(keys, kind="mergesort")
    hits = np.empty(n, dtype=np.intp)
    touching = np.empty(n, dtype=np.int64)
    n_hits = 0
    n_touching = 0
    m = len(active)
    for s in range(n):
        k = order[s]
        key = keys[k]
        if s > 0 and keys[order[s - 1]] == key:
            continue  # the same pair again (only its first contact counts)
        if kind[k] == rubber:
            touching[n_touching] = key
            n_touching += 1
            lo, hi = 0, m
            while lo < hi:  # binary search of last step's touching pairs
                mid = (lo + hi) >> 1
                if active[mid] < key:
                    lo = mid + 1
                else:
                    hi = mid
            if not (lo < m and active[lo] == key):
                hits[n_hits] = k
                n_hits += 1
        elif s == 0 or ea[order[s - 1]] != ea[k]:  # a shot's pairs are together in key order: its first one
            hits[n_hits] = k
            n_hits += 1
    return hits[:n_hits], touching[:n_touching]


@kernel
def tick_reload(armed: np.ndarray, shooters: np.ndarray, reload: np.ndarray, team: np.ndarray,
                loadout_team: np.ndarray, first_weapon: np.ndarray, n_weapons: np.ndarray, wait: np.ndarray,
                firing: np.ndarray, dt: float) -> tuple[bool, np.ndarray, np.ndarray]:
    """One step of every shooter's weapon waits; the ready shots, in one pass per weapon.

    ``shooters`` (ascending) carry loadout ``armed[s]`` (1-based; others
    are skipped). A shooter on no team joins its loadout's. Weapon
    ``first_weapon[k] + slot`` of loadout ``k`` waits ``reload[s, slot]``:
    where it ``firing`` and its wait is over it fires (the wait grows by
    ``wait``), then the wait falls by ``dt`` (down to ``-dt`` while firing,
    to 0 otherwise), numpy's ``maximum`` exactly. Returns (done, rows,
    weapons): the firing rows and their weapon indices, by loadout, slot
    and row; ``done`` is False, and nothing is changed, when a used wait
    is still unset (NaN: the caller draws the first waits).
    """
    n_loadouts = len(loadout_team)
    for s in shooters:
        k = armed[s]
        if 1 <= k <= n_loadouts:
            for slot in range(n_weapons[k - 1]):
                if math.isnan(reload[s, slot]):
                    return False, np.empty(0, dtype=np.intp), np.empty(0, dtype=np.intp)
    total = 0
    for k in range(n_loadouts):
        total += n_weapons[k]
    rows = np.empty(len(shooters) * max(total, 1), dtype=np.intp)
    weapons = np.empty(len(rows), dtype=np.intp)
    count = 0
    for k in range(1, n_loadouts + 1):
        for s in shooters:
            if armed[s] == k and team[s] == 0:
                team[s] = loadout_team[k - 1]
        for slot in range(n_weapons[k - 1]):
            index = first_weapon[k - 1] + slot
            for s in shooters:
                if armed[s] != k:
                    continue
                r = reload[s, slot]
                if firing[index]:
                    if r <= 1e-9:
                        r += wait[index]
                        rows[count] = s
                        weapons[count] = index
                        count += 1
                    r = r - dt
                    r = r if r >= -dt else -dt
                else:
                    r = r - dt
                    r = r if r >= 0.0 else 0.0
                reload[s, slot] = r
    return True, rows[:count], weapons[:count]


@kernel
def oldest_shots(mine: np.ndarray, entity: np.ndarray, pending: np.ndarray, owner_col: np.ndarray,
                 age_col: np.ndarray, cap: int) -> np.ndarray:
    """Of shot rows ``mine`` not queued for deletion (``pending``: sorted ids), those past each shooter's ``cap - 1``.

    Each shooter (``owner_col``) keeps its ``cap - 1`` youngest shots
    (``age_col``); the others are returned in numpy's
    ``lexsort((age, owner))`` order (by shooter, the youngest first; ties
    in row order). Fewer than ``cap`` such shots in all: none.
    """
    m = len(pending)
    keep = np.empty(len(mine), dtype=np.intp)
    n = 0
    for k in range(len(mine)):
        e = entity[mine[k]]
        lo, hi = 0, m
        while lo < hi:  # binary search of the pending deletes
            mid = (lo + hi) >> 1
            if pending[mid] < e:
                lo = mid + 1
            else:
                hi = mid
        if not (lo < m and pending[lo] == e):
            keep[n] = mine[k]
            n += 1
    if n < cap:
        return keep[:0]
    rows = keep[:n]
    age = np.empty(n)
    owner = np.empty(n, dtype=np.int64)
    for k in range(n):
        age[k] = age_col[rows[k]]
        owner[k] = owner_col[rows[k]]
    by_age = np.argsort(age, kind="mergesort")
    order = by_age[np.argsort(owner[by_age], kind="mergesort")]  # stable twice: lexsort((age, owner))
    out = np.empty(n, dtype=np.intp)
    count = 0
    rank = 0
    for s in range(n):
        k = order[s]
        rank = rank + 1 if s > 0 and owner[k] == owner[order[s - 1]] else 0
        if rank >= cap - 1:
            out[count] = rows[k]
            count += 1
    return out[:count]
