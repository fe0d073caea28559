"""The compiled loops of the iterated collision response (see :mod:`popecs.collisions.response`).

:func:`solve_contacts` does the whole response of a step:

1. solve at once, on the columns, every contact alone in its island (a lone
   pair: one pass meets its one constraint; the same arithmetic as below);
   gather the other constraints: body-body contacts, the wall planes the
   caller gives, and border-edge planes it finds itself for their bodies;
2. copy the bodies they touch into a small local table (in row order, so
   the copies read memory in order), so the passes read memory that sits together;
3. split the constraints into islands (bodies linked by contacts; immovable
   bodies and obstacles link nothing) and, per island, run velocity passes
   (sequential impulses) then, once every island is done, position passes
   (projection), alternating direction, until a pass changes less than
   the tolerance or the pass limit is reached;
4. shock propagation for resting contacts under acceleration (see below);
5. write the local table back.

Constraint ``k`` joins local body ``a[k]`` to local body ``b[k]`` (``b[k] <
0``: a static obstacle, a wall face or a border edge, at rest and of
infinite mass) along the unit normal ``n[k]`` from a to b; ``u = (v_a - v_b)
. n`` is the approach speed, ``depth`` the overlap. Islands do not interact,
so solving them one after the other gives the same result as any other
order; inside an island the order is the constraint order. Everything is
plain IEEE arithmetic in a fixed order: the result depends only on the
inputs.

Shock propagation (Guendelman, Bridson and Fedkiw 2003): a resting contact
(no bounce this step) between accelerating bodies whose normal runs along
their acceleration has a lower body. After the velocity passes, and again
after the position passes, one sweep visits those contacts from the bottom
up (by height along the acceleration) and lets each lower body hold the one
above as if it were immovable, revisiting one body's supports up to
``SHOCK_PASSES`` times (a ball wedged between a wall and a neighbour). A
pile's weight then reaches the floor in one sweep instead of the many passes
plain Gauss-Seidel needs. Impacts, bodies with no acceleration and contacts
across the acceleration take no part, so the two-body laws are untouched.
"""
from __future__ import annotations

import numpy as np

from popecs.accel import kernel
from popecs.physics._kernels import DIE, _edge

#: a pass stops an island's iteration when its largest change is below this fraction of the step's scale
#: (the largest approach speed, or overlap, of the step's constraints)
TOLERANCE = 1e-2
#: a resting contact whose normal is steeper than this (cosine to the acceleration) has a lower body
SHOCK_SLOPE = 0.2
#: how many times the shock sweep may revisit one body's supports (a ball wedged against a wall)
SHOCK_PASSES = 8
#: islands with at most this many shock contacts are ordered by insertion sort
SMALL_SORT = 32


@kernel
def solve_contacts(pos: np.ndarray, vel: np.ndarray, mass: np.ndarray, bounce: np.ndarray, fixed: np.ndarray,
                   absorber: np.ndarray, solid: np.ndarray, acc: np.ndarray, force_acc: np.ndarray,
                   ci: np.ndarray, cj: np.ndarray, cn: np.ndarray, cdepth: np.ndarray,
                   prow: np.ndarray, pn: np.ndarray, pdepth: np.ndarray, pbounce: np.ndarray,
                   bounds: tuple[float, float, float, float], edge_x: np.ndarray, edge_y: np.ndarray,
                   edge_bounce: np.ndarray,
                   radius: np.ndarray, margin: float, dt: float, rest_steps: float, separation: float,
                   velocity_iterations: int, position_iterations: int, plane_held: np.ndarray) -> int:
    """Solve the step's contacts in place on ``pos`` and ``vel``; returns how many physical body contacts there were.

    ``fixed`` and ``absorber`` rows are immovable (infinite mass).
    Body contacts ``ci, cj, cn, cdepth`` take part when both rows are
    ``solid``, at least one can move and they overlap (depth > 0) or come
    within ``margin`` (then only so the solve cannot push one into the
    other unseen; the count returned is of overlapping ones). Wall planes
    ``prow, pn, pdepth, pbounce`` (one per body and wall face, normal from
    the body into the wall) are given by the caller; ``plane_held[p]`` is set
    to the deepest overlap plane ``p`` held back (0: it only stopped an
    approach), or -1 where it did nothing. Border-edge planes are found here,
    for the movable bodies of the used contacts within a radius of an edge
    whose code has a finite ``edge_bounce`` (``bounds``: xmin, xmax, ymin,
    ymax; ``edge_x`` empty: no edges). ``acc``/``force_acc`` (empty: none)
    give each body's acceleration, for the rest speed ``rest_steps * dt *
    |a|`` under which a contact does not bounce.
    """
    n_body = len(ci)
    n_wall = len(prow)
    has_acc = len(acc) > 0
    for p in range(n_wall):
        plane_held[p] = -1.0
    if n_body == 0 and n_wall == 0:
        return 0
    has_edges = len(edge_x) > 0

    # -- which contacts take part (both solid, one movable, overlapping or within the margin), and how many
    # constraints each movable row is in: a contact alone in its island is solved at once, on the columns
    degree = np.zeros(len(pos), dtype=np.int32)
    taking = np.zeros(n_body, dtype=np.uint8)  # 0: not taking part; else 4 + 1 (row i movable) + 2 (row j movable)
    physical = 0
    for k in range(n_body):
        i = ci[k]
        j = cj[k]
        if not (solid[i] and solid[j]):
            continue
        if cdepth[k] > 0.0:
            physical += 1
        free_i = not (fixed[i] or absorber[i])
        free_j = not (fixed[j] or absorber[j])
        if cdepth[k] > -margin and (free_i or free_j):
            taking[k] = 4 + (1 if free_i else 0) + (2 if free_j else 0)
            if free_i:
                degree[i] += 1
            if free_j:
                degree[j] += 1
    for k in range(n_wall):
        degree[prow[k]] += 1
    vscale = 0.0
    pscale = 0.0
    n_rest = 0
    for k in range(n_body):
        code = taking[k]
        if code == 0:
            continue
        i = ci[k]
        j = cj[k]
        free_i = (code & 1) != 0
        free_j = (code & 2) != 0
        if ((free_i and (degree[i] != 1 or (has_edges and _near_edge(i, pos, radius, edge_x, edge_y, edge_bounce,
                                                                        bounds))))
                or (free_j and (degree[j] != 1 or (has_edges and _near_edge(j, pos, radius, edge_x, edge_y,
                                                                               edge_bounce, bounds))))):
            n_rest += 1
            continue
        # alone in its island: its one pass now (the same arithmetic the passes below would do)
        taking[k] = 0
        wi = 1.0 / mass[i] if free_i else 0.0
        wj = 1.0 / mass[j] if free_j else 0.0
        nxk = cn[k, 0]
        nyk = cn[k, 1]
        u0 = (vel[i, 0] - vel[j, 0]) * nxk + (vel[i, 1] - vel[j, 1]) * nyk
        start_k = (pos[j, 0] - pos[i, 0]) * nxk + (pos[j, 1] - pos[i, 1]) * nyk
        a_mag = 0.0
        if has_acc:
            gx = acc[i, 0] + force_acc[i, 0]
            gy = acc[i, 1] + force_acc[i, 1]
            hx = acc[j, 0] + force_acc[j, 0]
            hy = acc[j, 1] + force_acc[j, 1]
            a_mag = max(np.sqrt(gx * gx + gy * gy), np.sqrt(hx * hx + hy * hy))
        rest = rest_steps * dt * a_mag
        target_k, resid_k = _target(u0, cdepth[k], bounce[i] * bounce[j], rest, False, dt, separation)
        vscale = max(vscale, abs(u0), rest)
        pscale = max(pscale, abs(cdepth[k]))
        w = wi + wj
        _impulse(i, j, nxk, nyk, wi, wj, 1.0 / w, target_k, 0.0, vel)
        _push(i, j, nxk, nyk, wi / w, wj / w, cdepth[k], start_k, resid_k, pos)
    if n_rest == 0 and n_wall == 0:
        return physical
    # the rest (contacts in clusters, bodies on walls and edges) through the islands below
    keep = np.empty(n_rest, dtype=np.intp)
    c = 0
    for k in range(n_body):
        if taking[k] != 0:
            keep[c] = k
            c += 1
    ci = ci[keep]
    cj = cj[keep]
    cn = cn[keep]
    cdepth = cdepth[keep]
    n_body = n_rest

    # -- the local table: every body of those contacts and planes, gathered once, in row order --------------
    rows, li, lj, lp = _local_rows(ci, cj, prow, degree)  # degree is not needed any more: its table is reused
    n_loc = len(rows)
    lpos = np.empty((n_loc, 2))
    lvel = np.empty((n_loc, 2))
    lw = np.empty(n_loc)
    lbounce = np.empty(n_loc)
    lsolid = np.empty(n_loc, dtype=np.bool_)
    lacc = np.zeros((n_loc, 2))
    for q in range(n_loc):
        row = rows[q]
        lpos[q, 0] = pos[row, 0]
        lpos[q, 1] = pos[row, 1]
        lvel[q, 0] = vel[row, 0]
        lvel[q, 1] = vel[row, 1]
        lw[q] = 0.0 if (fixed[row] or absorber[row]) else 1.0 / mass[row]
        lbounce[q] = bounce[row]
        lsolid[q] = solid[row]
        if has_acc:
            lacc[q, 0] = acc[row, 0] + force_acc[row, 0]
            lacc[q, 1] = acc[row, 1] + force_acc[row, 1]

    use = np.ones(n_body, dtype=np.bool_)
    n_use = n_body

    # -- how many constraints each movable body is in (a contact alone in its island is solved at once) -----
    ldegree = np.zeros(n_loc, dtype=np.intp)
    for k in range(n_body):
        if use[k]:
            if lw[li[k]] > 0.0:
                ldegree[li[k]] += 1
            if lw[lj[k]] > 0.0:
                ldegree[lj[k]] += 1
    for k in range(n_wall):
        ldegree[lp[k]] += 1

    # -- border-edge planes: one per movable body of the used contacts and side within a radius of it -------
    n_edge = 0
    edge_of = np.empty(4 * n_loc if has_edges else 0, dtype=np.intp)  # local body * 4 + axis * 2 + high
    for q in range(n_loc if has_edges else 0):
        row = rows[q]
        if lw[q] == 0.0 or ldegree[q] == 0:
            continue
        r = radius[row]
        for axis in range(2):
            code = edge_x[row] if axis == 0 else edge_y[row]
            if not np.isfinite(edge_bounce[code]):
                continue
            lo = bounds[2 * axis] + r
            hi = bounds[2 * axis + 1] - r
            if lo > hi:
                continue  # a body wider than the border: left to the edge strategies
            if lpos[q, axis] - lo < r:
                edge_of[n_edge] = q * 4 + axis * 2
                n_edge += 1
                ldegree[q] += 1
            if hi - lpos[q, axis] < r:
                edge_of[n_edge] = q * 4 + axis * 2 + 1
                n_edge += 1
                ldegree[q] += 1

    # -- the constraint table -----------------------------------------------------------------------------
    m = n_use + n_wall + n_edge
    a = np.empty(m, dtype=np.intp)
    b = np.empty(m, dtype=np.intp)
    nx = np.zeros(m)
    ny = np.zeros(m)
    depth0 = np.empty(m)
    e = np.empty(m)
    c = 0
    for k in range(n_body):
        if use[k]:
            a[c] = li[k]
            b[c] = lj[k]
            nx[c] = cn[k, 0]
            ny[c] = cn[k, 1]
            depth0[c] = cdepth[k]
            e[c] = lbounce[a[c]] * lbounce[b[c]]
            c += 1
    for k in range(n_wall):
        a[c] = lp[k]
        b[c] = -1
        nx[c] = pn[k, 0]
        ny[c] = pn[k, 1]
        depth0[c] = pdepth[k]
        e[c] = pbounce[k] * lbounce[a[c]]
        c += 1
    for k in range(n_edge):
        q = edge_of[k] // 4
        axis = (edge_of[k] // 2) % 2
        high = edge_of[k] % 2
        row = rows[q]
        r = radius[row]
        code = edge_x[row] if axis == 0 else edge_y[row]
        a[c] = q
        b[c] = -1
        sign = 1.0 if high == 1 else -1.0
        if axis == 0:
            nx[c] = sign
        else:
            ny[c] = sign
        if high == 1:
            depth0[c] = lpos[q, axis] - (bounds[2 * axis + 1] - r)
        else:
            depth0[c] = (bounds[2 * axis] + r) - lpos[q, axis]
        e[c] = edge_bounce[code] * lbounce[q]
        c += 1

    # -- islands: constraints linked through movable bodies, each solved on its own ---------------------
    parent = np.arange(n_loc)
    for k in range(m):
        i = a[k]
        j = b[k]
        if j >= 0 and lw[i] > 0.0 and lw[j] > 0.0:
            ri = _root(parent, i)
            rj = _root(parent, j)
            if ri != rj:
                parent[max(ri, rj)] = min(ri, rj)
    island = np.empty(m, dtype=np.intp)
    for k in range(m):
        island[k] = _root(parent, a[k] if (lw[a[k]] > 0.0 or b[k] < 0) else b[k])
    first, members = _by_island(island, n_loc)
    # the constraints laid out island by island, the bodies in order of first use: the passes read in order
    a = a[members]
    b = b[members]
    nx = nx[members]
    ny = ny[members]
    depth0 = depth0[members]
    e = e[members]
    island = island[members]
    wall_of = np.full(m, -1, dtype=np.intp)  # which wall plane each constraint is (-1: none)
    for k in range(m):
        if n_use <= members[k] < n_use + n_wall:
            wall_of[k] = members[k] - n_use
    renum = np.full(n_loc, -1, dtype=np.intp)
    old = np.empty(n_loc, dtype=np.intp)
    q = 0
    for k in range(m):
        for body in (a[k], b[k]):
            if body >= 0 and renum[body] < 0:
                renum[body] = q
                old[q] = body
                q += 1
    for body in range(n_loc):
        if renum[body] < 0:
            renum[body] = q
            old[q] = body
            q += 1
    for k in range(m):
        a[k] = renum[a[k]]
        if b[k] >= 0:
            b[k] = renum[b[k]]
    lpos = lpos[old]
    lvel = lvel[old]
    lw = lw[old]
    lacc = lacc[old]
    rows = rows[old]
    in_order = np.arange(m)

    # -- targets: the approach speed each constraint may keep, and the overlap it may leave ----------------
    wa = np.empty(m)
    wb = np.zeros(m)
    start = np.empty(m)   # (p_b - p_a) . n at the start (p_b = 0 for obstacles)
    target = np.empty(m)  # the approach speed u may not exceed this after the velocity passes
    resid = np.zeros(m)   # the overlap the position passes leave
    lam = np.zeros(m)     # accumulated normal impulse (>= 0)
    for k in range(m):
        i = a[k]
        j = b[k]
        wa[k] = lw[i]
        if j >= 0:
            wb[k] = lw[j]
        a_mag = np.sqrt(lacc[i, 0] * lacc[i, 0] + lacc[i, 1] * lacc[i, 1])
        if j >= 0:
            u0 = (lvel[i, 0] - lvel[j, 0]) * nx[k] + (lvel[i, 1] - lvel[j, 1]) * ny[k]
            start[k] = (lpos[j, 0] - lpos[i, 0]) * nx[k] + (lpos[j, 1] - lpos[i, 1]) * ny[k]
            a_mag = max(a_mag, np.sqrt(lacc[j, 0] * lacc[j, 0] + lacc[j, 1] * lacc[j, 1]))
        else:
            u0 = lvel[i, 0] * nx[k] + lvel[i, 1] * ny[k]
            start[k] = -(lpos[i, 0] * nx[k] + lpos[i, 1] * ny[k])
        rest = rest_steps * dt * a_mag
        target[k], resid[k] = _target(u0, depth0[k], e[k], rest, j < 0, dt, separation)
        vscale = max(vscale, abs(u0), rest)
        pscale = max(pscale, abs(depth0[k]))
    vtol = TOLERANCE * vscale
    ptol = TOLERANCE * pscale
    iw, fa, fb = _shares(wa, wb)

    # -- velocity passes (sequential impulses), then the shock sweep ----------------------------------------
    _velocity_passes(in_order, first, velocity_iterations, True, a, b, nx, ny, wa, wb, iw, target, lam, lvel, vtol)
    sa, sb, shock, groups = _shock_order(a, b, nx, ny, wa, wb, target, lacc, lpos, island, first, has_acc)
    siw, sfa, sfb = _shares(sa, sb)
    _velocity_passes(shock, groups, SHOCK_PASSES, False, a, b, nx, ny, sa, sb, siw, target, lam, lvel, vtol)

    # -- position passes (projection by inverse mass), then the shock sweep --------------------------------
    _position_passes(in_order, first, position_iterations, True, a, b, nx, ny, fa, fb, depth0, start, resid, lpos,
                     wall_of, plane_held, ptol)
    _position_passes(shock, groups, SHOCK_PASSES, False, a, b, nx, ny, sfa, sfb, depth0, start, resid, lpos,
                     wall_of, plane_held, ptol)

    for k in range(m):
        if wall_of[k] >= 0 and lam[k] > 0.0 and plane_held[wall_of[k]] < 0.0:
            plane_held[wall_of[k]] = 0.0
    for q in range(n_loc):
        if lw[q] > 0.0:
            row = rows[q]
            pos[row, 0] = lpos[q, 0]
            pos[row, 1] = lpos[q, 1]
            vel[row, 0] = lvel[q, 0]
            vel[row, 1] = lvel[q, 1]
    return physical


@kernel
def _near_edge(row: int, pos: np.ndarray, radius: np.ndarray, edge_x: np.ndarray, edge_y: np.ndarray,
               edge_bounce: np.ndarray, bounds: tuple[float, float, float, float]) -> bool:
    """Whether ``row`` is within its radius of a border edge that holds it (an edge plane of the solve)."""
    r = radius[row]
    for axis in range(2):
        code = edge_x[row] if axis == 0 else edge_y[row]
        if not np.isfinite(edge_bounce[code]):
            continue
        lo = bounds[2 * axis] + r
        hi = bounds[2 * axis + 1] - r
        if lo > hi:
            continue
        if pos[row, axis] - lo < r or hi - pos[row, axis] < r:
            return True
    return False


@kernel
def _local_rows(ci: np.ndarray, cj: np.ndarray, prow: np.ndarray,
                table: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(rows, li, lj, lp): the distinct rows of ``ci``, ``cj`` and ``prow`` in row order, and each one's index there.

    Few rows against many: a sort of the rows named; otherwise a mark in
    ``table`` (one int32 entry per row, every entry >= 0; overwritten) and
    one scan in row order (no sort). Both give the same answer; the gathers
    that follow then read memory in order.
    """
    n_rows = len(table)
    n = 2 * len(ci) + len(prow)
    named = np.empty(n, dtype=np.intp)
    named[0:len(ci)] = ci
    named[len(ci):2 * len(ci)] = cj
    named[2 * len(ci):] = prow
    if n * max(1.0, np.log2(n + 1.0)) * 4.0 < n_rows:
        ordered = np.sort(named)
        count = 0
        for k in range(n):
            if k == 0 or ordered[k] != ordered[k - 1]:
                ordered[count] = ordered[k]
                count += 1
        rows = ordered[:count].copy()
        at = np.searchsorted(rows, named)
    else:
        count = 0
        for k in range(n):
            if table[named[k]] >= 0:
                table[named[k]] = -1  # named (every other entry stays >= 0)
                count += 1
        rows = np.empty(count, dtype=np.intp)
        q = 0
        for row in range(n_rows):
            if table[row] < 0:
                table[row] = q
                rows[q] = row
                q += 1
        at = np.empty(n, dtype=np.intp)
        for k in range(n):
            at[k] = table[named[k]]
    return rows, at[0:len(ci)], at[len(ci):2 * len(ci)], at[2 * len(ci):]


@kernel
def _root(parent: np.ndarray, q: int) -> int:
    """The island root of local body ``q`` (union-find, with path halving)."""
    while parent[q] != q:
        parent[q] = parent[parent[q]]
        q = parent[q]
    return q


@kernel
def _by_island(island: np.ndarray, n_islands: int) -> tuple[np.ndarray, np.ndarray]:
    """(first, members): constraint indices grouped by island, in constraint order within each (a counting sort).

    Island ``s`` owns ``members[first[s]:first[s + 1]]``.
    """
    first = np.zeros(n_islands + 1, dtype=np.intp)
    for k in range(len(island)):
        first[island[k] + 1] += 1
    for s in range(n_islands):
        first[s + 1] += first[s]
    fill = first[:-1].copy()
    members = np.empty(len(island), dtype=np.intp)
    for k in range(len(island)):
        members[fill[island[k]]] = k
        fill[island[k]] += 1
    return first, members


@kernel
def _shock_order(a: np.ndarray, b: np.ndarray, nx: np.ndarray, ny: np.ndarray, wa: np.ndarray, wb: np.ndarray,
                 target: np.ndarray, lacc: np.ndarray, lpos: np.ndarray, island: np.ndarray, first: np.ndarray,
                 has_acc: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(sa, sb, shock, groups): the shock sweep's inverse masses (the lower body's set to 0), its constraints
    (island by island, bottom up by the moving body's height, ties by body, then constraint order) and the
    bounds of each run of constraints that move one body (``shock[groups[g]:groups[g + 1]]``).

    Only islands of two or more constraints take part (one constraint is
    met exactly by its one pass), and only with accelerations (``has_acc``).
    """
    m = len(a) if has_acc else 0
    n_islands = len(first) - 1
    sa = wa.copy()
    sb = wb.copy()
    mover = np.full(m, -1, dtype=np.intp)
    height = np.zeros(m)
    count = 0
    for k in range(m):
        i = a[k]
        j = b[k]
        if target[k] < 0.0 or wa[k] + wb[k] == 0.0:
            continue  # an impact that bounces (both bodies take their share), or nothing to move
        if first[island[k] + 1] - first[island[k]] < 2:
            continue  # alone in its island
        gx = lacc[i, 0]
        gy = lacc[i, 1]
        if j >= 0:
            gx += lacc[j, 0]
            gy += lacc[j, 1]
        g = np.sqrt(gx * gx + gy * gy)
        if g == 0.0:
            continue  # no acceleration: no up or down
        down = (gx * nx[k] + gy * ny[k]) / g  # > 0: b is below a
        if j < 0 or wb[k] == 0.0:
            mover[k] = i  # an obstacle or an immovable body: a support of body a, whatever its slope
        elif wa[k] == 0.0:
            mover[k] = j
        elif down > SHOCK_SLOPE and wa[k] > 0.0 and wb[k] > 0.0:
            sb[k] = 0.0
            mover[k] = i
        elif down < -SHOCK_SLOPE and wa[k] > 0.0 and wb[k] > 0.0:
            sa[k] = 0.0
            mover[k] = j
        if mover[k] >= 0:
            q = mover[k]
            height[k] = -(gx * lpos[q, 0] + gy * lpos[q, 1]) / g  # lower along the acceleration: smaller
            count += 1
    picked = np.empty(count, dtype=np.intp)
    where = np.empty(count, dtype=np.intp)
    c = 0
    for k in range(m):
        if mover[k] >= 0:
            picked[c] = k
            where[c] = island[k]
            c += 1
    starts, order = _by_island(where, n_islands)
    shock = picked[order]
    for s in range(n_islands):
        lo, hi = starts[s], starts[s + 1]
        if hi - lo > 1:
            _sort_bottom_up(shock, lo, hi, height, mover)
    groups = np.empty(count + 1, dtype=np.intp)
    n_groups = 0
    for c in range(count):
        if c == 0 or mover[shock[c]] != mover[shock[c - 1]]:
            groups[n_groups] = c
            n_groups += 1
    groups[n_groups] = count
    return sa, sb, shock, groups[:n_groups + 1]


@kernel
def _sort_bottom_up(shock: np.ndarray, lo: int, hi: int, height: np.ndarray, mover: np.ndarray) -> None:
    """Sort ``shock[lo:hi]`` stably by (height, mover) of its constraints."""
    n = hi - lo
    if n <= SMALL_SORT:
        for x in range(lo + 1, hi):
            k = shock[x]
            y = x - 1
            while y >= lo and (height[shock[y]] > height[k]
                               or (height[shock[y]] == height[k] and mover[shock[y]] > mover[k])):
                shock[y + 1] = shock[y]
                y -= 1
            shock[y + 1] = k
        return
    part = shock[lo:hi].copy()
    part = part[np.argsort(mover[part], kind="mergesort")]
    part = part[np.argsort(height[part], kind="mergesort")]
    shock[lo:hi] = part


@kernel
def _target(u0: float, depth0: float, e: float, rest: float, obstacle: bool, dt: float,
            separation: float) -> tuple[float, float]:
    """(target, resid): the approach speed a constraint may keep after the velocity passes, the overlap it may keep.

    ``u0`` is its approach speed at the start, ``rest`` its rest speed,
    ``obstacle`` whether the other side is a wall or edge.
    """
    if depth0 > 0.0:
        # overlapping: stop the approach, bouncing back e * u0 when it came in faster than the rest speed
        return (-e * u0 if u0 > rest else 0.0), (1.0 - separation) * depth0
    if rest == 0.0:
        # ballistic bodies (no acceleration), not touching: no velocity constraint (they bounce when they
        # meet); only the position passes keep the solve from pushing one into the other unseen
        return np.inf, 0.0
    if obstacle:
        # a wall or edge not touched: the body keeps its own approach (the wall or edge bounces it), but
        # the solve may not drive it in (its gap is only the mirrored overshoot of its last bounce)
        return max(u0, 0.0), 0.0
    # accelerating bodies within the margin: one that will meet the other this step, faster than the rest
    # speed, bounces now; otherwise the solve may close the gap but leave no approach
    gap_speed = -depth0 / dt if dt > 0.0 else 0.0
    return (-e * u0 if u0 > max(rest, gap_speed) else gap_speed), 0.0


@kernel
def _shares(wa: np.ndarray, wb: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(iw, fa, fb) per constraint: ``1 / (wa + wb)`` and each side's share ``wa / (wa + wb)``, ``wb / (wa + wb)``.

    All 0 where neither side can move. Computed once per step, so the passes
    multiply instead of dividing (a division is the slow step of a pass).
    """
    m = len(wa)
    iw = np.zeros(m)
    fa = np.zeros(m)
    fb = np.zeros(m)
    for k in range(m):
        w = wa[k] + wb[k]
        if w > 0.0:
            iw[k] = 1.0 / w
            fa[k] = wa[k] / w
            fb[k] = wb[k] / w
    return iw, fa, fb


@kernel
def _impulse(i: int, j: int, nx: float, ny: float, wa: float, wb: float, iw: float, target: float, lam: float,
             vel: np.ndarray) -> float:
    """One constraint's sequential impulse: the accumulated ``lam`` moved towards ``target``; returns the new one.

    ``iw`` is ``1 / (wa + wb)`` (0: neither side can move).
    """
    if iw == 0.0:
        return lam  # an immovable body against a static obstacle
    u = (vel[i, 0] - vel[j, 0]) * nx + (vel[i, 1] - vel[j, 1]) * ny if j >= 0 else vel[i, 0] * nx + vel[i, 1] * ny
    new: float = max(lam + (u - target) * iw, 0.0)
    d = new - lam
    if d != 0.0:
        vel[i, 0] -= d * wa * nx
        vel[i, 1] -= d * wa * ny
        if j >= 0:
            vel[j, 0] += d * wb * nx
            vel[j, 1] += d * wb * ny
    return new


@kernel
def _push(i: int, j: int, nx: float, ny: float, fa: float, fb: float, depth0: float, start: float, resid: float,
          pos: np.ndarray) -> float:
    """One constraint's projection: the overlap left pushed down to ``resid``; returns the overlap before (or -1).

    ``fa``, ``fb``: each side's share of the push (``wa / (wa + wb)``; both 0: neither can move).
    """
    if fa == 0.0 and fb == 0.0:
        return -1.0
    now = (pos[j, 0] - pos[i, 0]) * nx + (pos[j, 1] - pos[i, 1]) * ny if j >= 0 else -(pos[i, 0] * nx + pos[i, 1] * ny)
    over: float = depth0 - (now - start)
    push = over - resid
    if push <= 0.0:
        return -1.0
    pos[i, 0] -= push * fa * nx
    pos[i, 1] -= push * fa * ny
    if j >= 0:
        pos[j, 0] += push * fb * nx
        pos[j, 1] += push * fb * ny
    return over


@kernel
def _velocity_passes(order: np.ndarray, first: np.ndarray, iterations: int, alternate: bool, a: np.ndarray,
                     b: np.ndarray, nx: np.ndarray, ny: np.ndarray, wa: np.ndarray, wb: np.ndarray, iw: np.ndarray,
                     target: np.ndarray, lam: np.ndarray, vel: np.ndarray, tol: float) -> None:
    """Gauss-Seidel passes over the velocity constraints, group by group (``order[first[s]:first[s + 1]]``).

    Each group gets up to ``iterations`` passes (every other one backward
    when ``alternate`` and the group has more than two: with two, a backward
    pass would begin by repeating the visit just made; with more, each pass
    after the first leaves out its first visit, the one the last pass ended
    on, which would change nothing), stopping after one whose largest velocity change is
    at most ``tol``; a group of one constraint gets one pass (it is met).
    """
    for s in range(len(first) - 1):
        lo = first[s]
        hi = first[s + 1]
        for it in range(iterations if hi - lo > 1 else hi - lo):  # one constraint: met in one pass
            backward = alternate and it % 2 == 1 and hi - lo > 2  # two: forward only (no visit repeated)
            turned = alternate and it > 0 and hi - lo > 2  # this pass begins where the last one ended: skip it
            biggest = 0.0
            for step in range(1 if turned else 0, hi - lo):
                k = order[hi - 1 - step] if backward else order[lo + step]
                new = _impulse(a[k], b[k], nx[k], ny[k], wa[k], wb[k], iw[k], target[k], lam[k], vel)
                biggest = max(biggest, abs(new - lam[k]) * (wa[k] + wb[k]))
                lam[k] = new
            if biggest <= tol:
                break


@kernel
def _position_passes(order: np.ndarray, first: np.ndarray, iterations: int, alternate: bool, a: np.ndarray,
                     b: np.ndarray, nx: np.ndarray, ny: np.ndarray, fa: np.ndarray, fb: np.ndarray,
                     depth0: np.ndarray, start: np.ndarray, resid: np.ndarray, pos: np.ndarray, wall_of: np.ndarray,
                     plane_held: np.ndarray, tol: float) -> None:
    """Projection passes over the overlaps, group by group, as :func:`_velocity_passes` does for velocities.

    Each constraint measures the overlap the earlier pushes left (its depth
    at the start less how far its bodies moved apart along its normal) and
    pushes it down to its residual, shared by inverse mass.
    """
    for s in range(len(first) - 1):
        lo = first[s]
        hi = first[s + 1]
        for it in range(iterations if hi - lo > 1 else hi - lo):  # one constraint: met in one pass
            backward = alternate and it % 2 == 1 and hi - lo > 2  # two: forward only (no visit repeated)
            turned = alternate and it > 0 and hi - lo > 2  # this pass begins where the last one ended: skip it
            biggest = 0.0
            for step in range(1 if turned else 0, hi - lo):
                k = order[hi - 1 - step] if backward else order[lo + step]
                over = _push(a[k], b[k], nx[k], ny[k], fa[k], fb[k], depth0[k], start[k], resid[k], pos)
                if over < 0.0:
                    continue
                if wall_of[k] >= 0:
                    plane_held[wall_of[k]] = max(plane_held[wall_of[k]], over)
                biggest = max(biggest, over - resid[k])
            if biggest <= tol:
                break


@kernel
def _edges_of_movable(pos: np.ndarray, vel: np.ndarray, radius: np.ndarray, bounciness: np.ndarray,
                      edge_x: np.ndarray, edge_y: np.ndarray, fixed: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """:func:`popecs.physics._kernels.edges` on the rows that are not ``fixed`` (those keep pos and vel, never die)."""
    n = len(radius)
    xmin, xmax, ymin, ymax, x_top, y_top = bounds[0], bounds[1], bounds[2], bounds[3], bounds[4], bounds[5]
    dead = np.empty(n, dtype=np.intp)
    n_dead = 0
    for k in range(n):
        if fixed[k]:
            continue
        r, b = radius[k], bounciness[k]
        px, vx, hit_x = _edge(pos[k, 0], vel[k, 0], r, edge_x[k], b, xmin, xmax, x_top)
        py, vy, hit_y = _edge(pos[k, 1], vel[k, 1], r, edge_y[k], b, ymin, ymax, y_top)
        if hit_x:
            pos[k, 0] = px
            vel[k, 0] = vx
        if hit_y:
            pos[k, 1] = py
            vel[k, 1] = vy
        if (hit_x and edge_x[k] == DIE) or (hit_y and edge_y[k] == DIE):
            dead[n_dead] = k
            n_dead += 1
    return dead[:n_dead]


@kernel
def solve_then_edges(pos: np.ndarray, vel: np.ndarray, mass: np.ndarray, bounce: np.ndarray, fixed: np.ndarray,
                     absorber: np.ndarray, solid: np.ndarray, acc: np.ndarray, force_acc: np.ndarray,
                     ci: np.ndarray, cj: np.ndarray, cn: np.ndarray, cdepth: np.ndarray,
                     solve_bounds: tuple[float, float, float, float], edge_x: np.ndarray, edge_y: np.ndarray,
                     edge_bounce: np.ndarray, radius: np.ndarray, margin: float, dt: float, rest_steps: float,
                     separation: float, velocity_iterations: int, position_iterations: int,
                     edge_bounds: np.ndarray) -> tuple[int, np.ndarray]:
    """A step's response without walls, in one call: :func:`solve_contacts`, then (if a contact was physical) the
    border's edge strategies on the movable rows; returns (physical contacts, rows that hit a ``die`` edge).

    Exactly what the collision system's response does with no walls (see
    :func:`popecs.collisions.response.respond`), without the round trips.
    """
    no_rows = np.empty(0, dtype=np.intp)
    no_values = np.empty(0)
    physical = solve_contacts(pos, vel, mass, bounce, fixed, absorber, solid, acc, force_acc, ci, cj, cn, cdepth,
                              no_rows, np.empty((0, 2)), no_values, no_values, solve_bounds, edge_x, edge_y,
                              edge_bounce, radius, margin, dt, rest_steps, separation, velocity_iterations,
                              position_iterations, no_values)
    if physical == 0:
        return physical, no_rows
    return physical, _edges_of_movable(pos, vel, radius, bounce, edge_x, edge_y, fixed, edge_bounds)
