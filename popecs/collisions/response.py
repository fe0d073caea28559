"""Pop's collision response for every physical contact of a step at once.

For a contact with unit normal ``n`` (from i to j) the velocities along
``n`` are exchanged as in an impact with restitution ``e = b_i * b_j``
(the product of the two bounciness values: two bouncy balls stay bouncy, a
dead one kills the bounce). With inverse masses ``w_i``, ``w_j`` and the
approach speed ``u = (v_i - v_j) . n > 0``::

    v_i -= (1 + e) u  w_i / (w_i + w_j)  n
    v_j += (1 + e) u  w_j / (w_i + w_j)  n

Equal masses with ``e = 1`` swap their normal velocities, and momentum is
conserved for free pairs. Fixed and absorber bodies count as infinite mass
(``w = 0``): they keep their velocity and the other body reflects off them;
two such bodies do nothing to each other. Pairs already separating along
``n`` get no impulse (so a resting pair does not jitter).

Then overlapping pairs are pushed apart along ``n`` by their depth (times
``separation``), shared by inverse mass; fixed and absorber bodies do not move.

A body in several contacts gets the sum of the changes each contact asks
for, all computed from the velocities and positions at the start of the
response (Jacobi-style accumulation with ``np.add.at``), so the result
does not depend on the order of the pairs. Nothing is written until every
change is computed.
"""
from __future__ import annotations

import numpy as np

from popecs.collisions.narrowphase import Contacts


def inverse_mass(mass: np.ndarray, immovable: np.ndarray) -> np.ndarray:
    """1/mass per row, 0 for rows that collisions cannot move (fixed or absorber)."""
    inv = 1.0 / mass
    if immovable.any():
        inv[immovable] = 0.0
    return inv


def scatter_add(target: np.ndarray, rows: np.ndarray, delta: np.ndarray) -> None:
    """``target[rows[k]] += delta[k]`` for (N, 2) ``target``, summing repeated rows (unbuffered ``np.add.at``).

    On a C-contiguous target this is one ``np.add.at`` on the flat view,
    which touches only the rows named and makes no N-sized temporaries.
    """
    if len(rows) == 0:
        return
    if target.flags.c_contiguous:
        flat_rows = np.empty(2 * len(rows), dtype=np.intp)
        flat_rows[0::2] = rows
        flat_rows[0::2] *= 2
        flat_rows[1::2] = flat_rows[0::2]
        flat_rows[1::2] += 1
        np.add.at(target.reshape(-1), flat_rows, np.ascontiguousarray(delta).reshape(-1))
    else:
        np.add.at(target, rows, delta)


def resolve(pos: np.ndarray, vel: np.ndarray, mass: np.ndarray, bounciness: np.ndarray,
            immovable: np.ndarray, contacts: Contacts, *, separation: float = 1.0) -> None:
    """Apply the velocity exchange and the push-apart of ``contacts`` to ``vel`` and ``pos`` in place.

    ``immovable`` marks rows (fixed or absorber) that keep their velocity and
    position. ``separation`` is the fraction of each overlap removed this
    step (1: all of it).
    """
    if len(contacts) == 0:
        return
    if not 0.0 <= separation <= 1.0:
        raise ValueError(f"separation must be in [0, 1], got {separation!r}")
    i, j, normal, depth = contacts.i, contacts.j, contacts.normal, contacts.depth
    inv = inverse_mass(mass, immovable)
    wi, wj = inv[i], inv[j]
    wsum = wi + wj
    movable = wsum > 0
    if not movable.all():
        keep = np.flatnonzero(movable)
        i, j, depth, wi, wj, wsum = i[keep], j[keep], depth[keep], wi[keep], wj[keep], wsum[keep]
        normal = np.take(normal, keep, axis=0)
        if len(i) == 0:
            return
    share_i = wi / wsum
    share_j = wj / wsum

    # velocity exchange along the normal, for approaching pairs only
    rel = np.take(vel, i, axis=0)  # np.take: much faster than vel[i] for (N, 2) rows
    rel -= np.take(vel, j, axis=0)
    u = np.einsum("ij,ij->i", rel, normal)
    impulse = np.where(u > 0, (1.0 + bounciness[i] * bounciness[j]) * u, 0.0)
    # push-apart along the normal, for overlapping pairs only
    push = np.maximum(depth, 0.0) * separation

    rows = np.concatenate((i, j))
    dvel = np.concatenate((-impulse * share_i, impulse * share_j))[:, None] * np.concatenate((normal, normal))
    dpos = np.concatenate((-push * share_i, push * share_j))[:, None] * np.concatenate((normal, normal))
    scatter_add(vel, rows, dvel)
    scatter_add(pos, rows, dpos)
