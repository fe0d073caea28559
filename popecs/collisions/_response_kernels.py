"""The compiled loop of the iterated collision response (see :mod:`popecs.collisions.response`).

One kernel, :func:`solve_contacts`, does the whole response of a step:
gather the constraints (body-body contacts, wall planes given by the caller,
border-edge planes it finds itself), then velocity passes (sequential
impulses) and position passes (projection), each pass alternating its
direction over the constraint list. Everything is plain IEEE arithmetic in
a fixed order, so the result depends only on the inputs.

Constraint ``k`` joins body ``a[k]`` to body ``b[k]`` (``b[k] < 0``: a static
obstacle, a wall face or a border edge, at rest and of infinite mass) along
the unit normal ``n[k]`` from a to b. ``u = (v_a - v_b) . n`` is the
approach speed, ``depth`` the overlap.
"""
from __future__ import annotations

import numpy as np

from popecs.accel import kernel

#: a pass stops the iteration when its largest change is below this fraction of the step's scale
TOLERANCE = 1e-9
#: a resting contact whose normal is steeper than this (cosine to the acceleration) has a lower body
SHOCK_SLOPE = 0.2
#: how many times the shock sweep may revisit one body's supports (a ball wedged against a wall)
SHOCK_PASSES = 8


@kernel
def solve_contacts(pos: np.ndarray, vel: np.ndarray, mass: np.ndarray, bounce: np.ndarray, immovable: np.ndarray,
                   solid: np.ndarray, acc: np.ndarray, force_acc: np.ndarray,
                   ci: np.ndarray, cj: np.ndarray, cn: np.ndarray, cdepth: np.ndarray,
                   prow: np.ndarray, pn: np.ndarray, pdepth: np.ndarray, pbounce: np.ndarray,
                   bounds: np.ndarray, edge_x: np.ndarray, edge_y: np.ndarray, edge_bounce: np.ndarray,
                   radius: np.ndarray, margin: float, dt: float, rest_steps: float, separation: float,
                   velocity_iterations: int, position_iterations: int, plane_held: np.ndarray) -> int:
    """Solve the step's contacts in place on ``pos`` and ``vel``; returns the number of physical body contacts.

    Body contacts ``ci, cj, cn, cdepth`` take part when both rows are
    ``solid``, at least one can move and they overlap (depth > 0) or come
    within ``margin`` (then only so the solve cannot push one into the
    other unseen; the count returned is of overlapping ones). Wall planes
    ``prow, pn, pdepth, pbounce`` (one per body and wall face, normal from
    the body into the wall) are given by the caller; ``plane_held[p]`` is set
    to the deepest overlap plane ``p`` held back (0: it only stopped an
    approach), or -1 where it did nothing. Border-edge planes are found here,
    for the rows of the physical contacts within a radius of an edge whose
    code has a finite ``edge_bounce`` (``bounds``: xmin, xmax, ymin, ymax).
    ``acc``/``force_acc`` (empty: none) give each body's acceleration, for the
    rest speed ``rest_steps * dt * |a|`` under which a contact does not bounce.
    """
    n_body = len(ci)
    n_wall = len(prow)
    # -- which body contacts take part -------------------------------------------------
    use = np.zeros(n_body, dtype=np.bool_)
    physical = 0
    for k in range(n_body):
        i = ci[k]
        j = cj[k]
        if not (solid[i] and solid[j]):
            continue
        if cdepth[k] > 0.0:
            physical += 1
        if cdepth[k] > -margin and not (immovable[i] and immovable[j]):
            use[k] = True
    n_use = 0
    for k in range(n_body):
        if use[k]:
            n_use += 1
    # -- border-edge planes for the rows in those contacts, one per (row, side) ---------------
    keys = np.empty(2 * n_use * 4, dtype=np.int64)
    n_keys = 0
    has_edges = len(edge_x) > 0
    for k in range(n_body):
        if not (use[k] and has_edges):
            continue
        for side_of_pair in range(2):
            row = ci[k] if side_of_pair == 0 else cj[k]
            if immovable[row]:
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
                p = pos[row, axis]
                if p - lo < r:
                    keys[n_keys] = row * 4 + axis * 2
                    n_keys += 1
                if hi - p < r:
                    keys[n_keys] = row * 4 + axis * 2 + 1
                    n_keys += 1
    edge_keys = np.unique(keys[:n_keys])
    n_edge = len(edge_keys)

    # -- the constraint table ------------------------------------------------------------------
    m = n_use + n_wall + n_edge
    a = np.empty(m, dtype=np.intp)
    b = np.empty(m, dtype=np.intp)
    nx = np.empty(m)
    ny = np.empty(m)
    depth0 = np.empty(m)
    e = np.empty(m)
    wa = np.empty(m)
    wb = np.empty(m)
    start = np.empty(m)   # (p_b - p_a) . n at the start (p_b = 0 for obstacles)
    target = np.empty(m)  # the approach speed u may not exceed this after the velocity passes
    resid = np.empty(m)   # the overlap the position passes leave
    lam = np.zeros(m)     # accumulated normal impulse (>= 0)
    has_acc = len(acc) > 0
    c = 0
    for k in range(n_body):
        if not use[k]:
            continue
        a[c] = ci[k]
        b[c] = cj[k]
        nx[c] = cn[k, 0]
        ny[c] = cn[k, 1]
        depth0[c] = cdepth[k]
        e[c] = bounce[ci[k]] * bounce[cj[k]]
        c += 1
    for k in range(n_wall):
        a[c] = prow[k]
        b[c] = -1
        nx[c] = pn[k, 0]
        ny[c] = pn[k, 1]
        depth0[c] = pdepth[k]
        e[c] = pbounce[k] * bounce[prow[k]]
        c += 1
    for k in range(n_edge):
        key = edge_keys[k]
        row = key // 4
        axis = (key // 2) % 2
        high = key % 2
        r = radius[row]
        code = edge_x[row] if axis == 0 else edge_y[row]
        a[c] = row
        b[c] = -1
        nx[c] = 0.0
        ny[c] = 0.0
        if high == 1:
            depth0[c] = pos[row, axis] - (bounds[2 * axis + 1] - r)
            if axis == 0:
                nx[c] = 1.0
            else:
                ny[c] = 1.0
        else:
            depth0[c] = (bounds[2 * axis] + r) - pos[row, axis]
            if axis == 0:
                nx[c] = -1.0
            else:
                ny[c] = -1.0
        e[c] = edge_bounce[code] * bounce[row]
        c += 1

    vscale = 0.0
    pscale = 0.0
    for k in range(m):
        i = a[k]
        j = b[k]
        wa[k] = 0.0 if immovable[i] else 1.0 / mass[i]
        ax = 0.0
        ay = 0.0
        if has_acc:
            ax = acc[i, 0] + force_acc[i, 0]
            ay = acc[i, 1] + force_acc[i, 1]
        a_mag = np.sqrt(ax * ax + ay * ay)
        if j >= 0:
            wb[k] = 0.0 if immovable[j] else 1.0 / mass[j]
            u0 = (vel[i, 0] - vel[j, 0]) * nx[k] + (vel[i, 1] - vel[j, 1]) * ny[k]
            start[k] = (pos[j, 0] - pos[i, 0]) * nx[k] + (pos[j, 1] - pos[i, 1]) * ny[k]
            if has_acc:
                bx = acc[j, 0] + force_acc[j, 0]
                by = acc[j, 1] + force_acc[j, 1]
                a_mag = max(a_mag, np.sqrt(bx * bx + by * by))
        else:
            wb[k] = 0.0
            u0 = vel[i, 0] * nx[k] + vel[i, 1] * ny[k]
            start[k] = -(pos[i, 0] * nx[k] + pos[i, 1] * ny[k])
        rest = rest_steps * dt * a_mag
        if depth0[k] > 0.0:
            # overlapping: stop the approach, bouncing back e * u0 when it came in faster than the rest speed
            target[k] = -e[k] * u0 if u0 > rest else 0.0
            resid[k] = (1.0 - separation) * depth0[k]
        elif rest == 0.0:
            # ballistic bodies (no acceleration), not touching: no velocity constraint (they bounce when they
            # meet); only the position passes keep the solve from pushing one into the other unseen
            target[k] = np.inf
            resid[k] = 0.0
        elif j < 0:
            # a wall or edge not touched: the body keeps its own approach (the wall or edge bounces it), but
            # the solve may not drive it in (its gap is only the mirrored overshoot of its last bounce)
            target[k] = max(u0, 0.0)
            resid[k] = 0.0
        else:
            # accelerating bodies within the margin: one that will meet the other this step, faster than
            # the rest speed, bounces now; otherwise the solve may close the gap but leave no approach
            gap_speed = -depth0[k] / dt if dt > 0.0 else 0.0
            target[k] = -e[k] * u0 if u0 > max(rest, gap_speed) else gap_speed
            resid[k] = 0.0
        vscale = max(vscale, abs(u0), rest)
        pscale = max(pscale, abs(depth0[k]))
    vtol = TOLERANCE * vscale
    ptol = TOLERANCE * pscale
    for p in range(n_wall):
        plane_held[p] = -1.0

    # -- shock propagation: which side holds the other up, and the order from the bottom up ---------------
    # A resting contact under acceleration (no bounce) whose normal runs along the acceleration has a
    # lower body; one last sweep, from the bottom up, lets each lower body hold the one above as if it
    # were immovable, so a pile's weight reaches the floor in one sweep instead of many passes.
    sa = wa.copy()
    sb = wb.copy()
    mover = np.full(m, -1, dtype=np.intp)
    height = np.zeros(m)
    any_shock = False
    for k in range(m):
        i = a[k]
        j = b[k]
        if not has_acc or target[k] < 0.0:
            continue  # no acceleration, or an impact that bounces: both bodies take their share
        gx = acc[i, 0] + force_acc[i, 0]
        gy = acc[i, 1] + force_acc[i, 1]
        if j >= 0:
            gx += acc[j, 0] + force_acc[j, 0]
            gy += acc[j, 1] + force_acc[j, 1]
        g = np.sqrt(gx * gx + gy * gy)
        if g == 0.0:
            continue
        down = (gx * nx[k] + gy * ny[k]) / g  # > 0: b is below a
        if j < 0:
            if wa[k] > 0.0:
                mover[k] = i
        elif down > SHOCK_SLOPE and wb[k] > 0.0 and wa[k] > 0.0:
            sb[k] = 0.0
            mover[k] = i
        elif down < -SHOCK_SLOPE and wa[k] > 0.0 and wb[k] > 0.0:
            sa[k] = 0.0
            mover[k] = j
        if mover[k] >= 0:
            q = mover[k]
            height[k] = -(gx * pos[q, 0] + gy * pos[q, 1]) / g  # lower along the acceleration: smaller
            any_shock = True
    if any_shock:
        # bottom up by the moving body's height; one body's constraints together (ties: by body)
        by_body = np.argsort(mover, kind="mergesort")
        order = by_body[np.argsort(height[by_body], kind="mergesort")]
        shock = order[mover[order] >= 0]
    forward = np.arange(m)
    backward = forward[::-1].copy()

    # -- velocity passes: sequential impulses, accumulated impulse clamped >= 0 ----------------
    for it in range(velocity_iterations):
        if _velocity_sweep(forward if it % 2 == 0 else backward, a, b, nx, ny, wa, wb, target, lam, vel) <= vtol:
            break
    if any_shock:
        for group in _groups(shock, mover):
            for _ in range(SHOCK_PASSES):
                if _velocity_sweep(group, a, b, nx, ny, sa, sb, target, lam, vel) <= vtol:
                    break

    # -- position passes: project overlaps apart by inverse mass -----------------------------------
    for it in range(position_iterations):
        if _position_sweep(forward if it % 2 == 0 else backward, a, b, nx, ny, wa, wb, depth0, start, resid, pos,
                           n_use, plane_held) <= ptol:
            break
    if any_shock:
        for group in _groups(shock, mover):
            for _ in range(SHOCK_PASSES):
                if _position_sweep(group, a, b, nx, ny, sa, sb, depth0, start, resid, pos, n_use,
                                   plane_held) <= ptol:
                    break
    for p in range(n_wall):
        if lam[n_use + p] > 0.0 and plane_held[p] < 0.0:
            plane_held[p] = 0.0
    return physical


@kernel
def _velocity_sweep(order: np.ndarray, a: np.ndarray, b: np.ndarray, nx: np.ndarray, ny: np.ndarray,
                    wa: np.ndarray, wb: np.ndarray, target: np.ndarray, lam: np.ndarray, vel: np.ndarray) -> float:
    """One Gauss-Seidel pass of the velocity constraints in ``order``; returns the largest velocity change."""
    biggest = 0.0
    for k in order:
        i = a[k]
        j = b[k]
        w = wa[k] + wb[k]
        if w == 0.0:
            continue  # an immovable body against a static obstacle
        if j >= 0:
            u = (vel[i, 0] - vel[j, 0]) * nx[k] + (vel[i, 1] - vel[j, 1]) * ny[k]
        else:
            u = vel[i, 0] * nx[k] + vel[i, 1] * ny[k]
        new = max(lam[k] + (u - target[k]) / w, 0.0)
        d = new - lam[k]
        if d == 0.0:
            continue
        lam[k] = new
        vel[i, 0] -= d * wa[k] * nx[k]
        vel[i, 1] -= d * wa[k] * ny[k]
        if j >= 0:
            vel[j, 0] += d * wb[k] * nx[k]
            vel[j, 1] += d * wb[k] * ny[k]
        biggest = max(biggest, abs(d) * w)
    return biggest


@kernel
def _position_sweep(order: np.ndarray, a: np.ndarray, b: np.ndarray, nx: np.ndarray, ny: np.ndarray,
                    wa: np.ndarray, wb: np.ndarray, depth0: np.ndarray, start: np.ndarray, resid: np.ndarray,
                    pos: np.ndarray, n_use: int, plane_held: np.ndarray) -> float:
    """One projection pass of the overlaps in ``order``; returns the largest push."""
    biggest = 0.0
    n_wall = len(plane_held)
    for k in order:
        i = a[k]
        j = b[k]
        if j >= 0:
            now = (pos[j, 0] - pos[i, 0]) * nx[k] + (pos[j, 1] - pos[i, 1]) * ny[k]
        else:
            now = -(pos[i, 0] * nx[k] + pos[i, 1] * ny[k])
        over = depth0[k] - (now - start[k])
        push = over - resid[k]
        w = wa[k] + wb[k]
        if push <= 0.0 or w == 0.0:
            continue
        pos[i, 0] -= push * (wa[k] / w) * nx[k]
        pos[i, 1] -= push * (wa[k] / w) * ny[k]
        if j >= 0:
            pos[j, 0] += push * (wb[k] / w) * nx[k]
            pos[j, 1] += push * (wb[k] / w) * ny[k]
        if n_use <= k < n_use + n_wall:
            plane_held[k - n_use] = max(plane_held[k - n_use], over)
        biggest = max(biggest, push)
    return biggest


@kernel
def _groups(order: np.ndarray, mover: np.ndarray) -> list[np.ndarray]:
    """``order`` cut into runs of constraints that move the same body."""
    out = []
    start = 0
    for k in range(1, len(order) + 1):
        if k == len(order) or mover[order[k]] != mover[order[start]]:
            out.append(order[start:k])
            start = k
    return out
