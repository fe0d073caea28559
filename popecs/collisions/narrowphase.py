"""Narrowphase: which candidate pairs of discs actually touch, with contact normal and depth.

For each candidate pair (i, j) the contact normal is the unit vector from
centre i to centre j and the depth is ``r_i + r_j - distance`` (positive
when the discs overlap). Coincident centres (distance 0) get the normal
``COINCIDENT_NORMAL`` (+x), so no NaN ever leaves this module.
"""
from __future__ import annotations

from dataclasses import dataclass
from collections.abc import Callable

import numpy as np

from popecs.collisions import _kernels

#: the normal given to a pair whose centres coincide exactly
COINCIDENT_NORMAL = (1.0, 0.0)

_NO_EDGES = np.zeros(0, dtype=np.int8)


@dataclass
class Contacts:
    """Contacts between pairs of rows, all arrays of equal length.

    ``i``, ``j``: row indices (i < j as the broadphase gives them);
    ``normal``: (K, 2) unit vectors from i towards j; ``depth``: overlap,
    ``r_i + r_j - distance`` (> 0 overlapping; between ``-skin`` and 0 for
    pairs kept only because they are within the contact skin).
    """

    i: np.ndarray
    j: np.ndarray
    normal: np.ndarray
    depth: np.ndarray

    def __len__(self) -> int:
        return len(self.i)

    def select(self, keep: np.ndarray) -> Contacts:
        """The contacts where boolean or index array ``keep`` selects."""
        idx = np.flatnonzero(keep) if keep.dtype == np.bool_ else keep
        return Contacts(self.i[idx], self.j[idx], np.take(self.normal, idx, axis=0), self.depth[idx])

    @classmethod
    def empty(cls) -> Contacts:
        """No contacts."""
        e = np.empty(0, dtype=np.intp)
        return cls(e, e, np.empty((0, 2)), np.empty(0))


def circle_contacts(pos: np.ndarray, radius: np.ndarray, i: np.ndarray, j: np.ndarray,
                    *, skin: float = 0.0, shorten: Callable[[np.ndarray, np.ndarray, np.ndarray], None] | None = None
                    ) -> Contacts:
    """The pairs among (i, j) whose discs overlap, or come within ``skin`` of touching.

    ``pos`` is (N, 2) and ``radius`` (N,); ``i`` and ``j`` index rows.
    Touching exactly (distance == r_i + r_j) is not overlapping.
    ``shorten(d, i, j)``, when given, may change the deltas ``pos[j] - pos[i]``
    in place (pairs across a wrapping edge measure the short way round).
    One compiled pass (:func:`popecs.collisions._kernels.circle_contacts`)
    without ``shorten``; with it, :func:`circle_contacts_reference`.
    """
    if len(i) == 0:
        return Contacts.empty()
    if shorten is not None:
        return circle_contacts_reference(pos, radius, i, j, skin=skin, shorten=shorten)
    ci, cj, normal, depth, _ = _kernels.circle_contacts(
        np.ascontiguousarray(pos, dtype=np.float64), np.ascontiguousarray(radius, dtype=np.float64),
        np.ascontiguousarray(i, dtype=np.intp), np.ascontiguousarray(j, dtype=np.intp), float(skin),
        False, _NO_EDGES, _NO_EDGES, 0, 1.0, 1.0)
    return Contacts(ci, cj, normal, depth)


def circle_contacts_reference(pos: np.ndarray, radius: np.ndarray, i: np.ndarray, j: np.ndarray,
                    *, skin: float = 0.0, shorten: Callable[[np.ndarray, np.ndarray, np.ndarray], None] | None = None
                    ) -> Contacts:
    """:func:`circle_contacts` in plain numpy (the reference the kernel is tested against; also any ``shorten``).

    ``pos`` is (N, 2) and ``radius`` (N,); ``i`` and ``j`` index rows.
    Touching exactly (distance == r_i + r_j) is not overlapping.
    ``shorten(d, i, j)``, when given, may change the deltas ``pos[j] - pos[i]``
    in place (pairs across a wrapping edge measure the short way round).
    """
    if len(i) == 0:
        return Contacts.empty()
    d = np.take(pos, j, axis=0)  # np.take: much faster than pos[j] for (N, 2) rows
    d -= np.take(pos, i, axis=0)
    if shorten is not None:
        shorten(d, i, j)
    dist2 = np.einsum("ij,ij->i", d, d)
    reach = radius[i] + radius[j]
    limit = reach + skin if skin > 0 else reach
    near = dist2 < limit * limit
    if not near.all():
        idx = np.flatnonzero(near)
        i, j, d, dist2, reach = i[idx], j[idx], np.take(d, idx, axis=0), dist2[idx], reach[idx]
    dist = np.sqrt(dist2)
    zero = dist == 0.0
    if zero.any():
        d[zero] = COINCIDENT_NORMAL
        dist = np.where(zero, 1.0, dist)
        normal = d / dist[:, None]
        dist = np.where(zero, 0.0, dist)
    else:
        normal = d / dist[:, None]
    return Contacts(i, j, normal, reach - dist)
