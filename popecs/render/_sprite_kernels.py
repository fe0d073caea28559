"""Compiled kernel for the composite sprites' per-frame expansion (see :mod:`popecs.accel`).

:func:`expand_parts` writes, body after body, one 12-float row per part of
the body's composite: the part's centre turned with the body's heading and
scaled by its drawn radius, its half extents, angle, colour (the body's
where the part has none), shape, width and sides. It does in one pass what
the numpy form in :func:`popecs.render.sprite_book.expand_parts_reference`
does with a dozen gathers (the tests hold the two to the same rows).
"""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel


@kernel
def expand_parts(start: np.ndarray, count: np.ndarray, center: np.ndarray, half: np.ndarray, angle: np.ndarray,
                 shape: np.ndarray, width: np.ndarray, sides: np.ndarray, color: np.ndarray, tint: np.ndarray,
                 layer: np.ndarray, pos: np.ndarray, size: np.ndarray, rot: np.ndarray, colors: np.ndarray,
                 out: np.ndarray) -> int:
    """Fill ``out`` with the part rows of bodies ``0..len(layer)-1``; returns how many rows it wrote."""
    k = 0
    for i in range(len(layer)):
        c = layer[i]
        s = size[i]
        turn = rot[i]
        cs = math.cos(turn)
        sn = math.sin(turn)
        px = pos[i, 0]
        py = pos[i, 1]
        for p in range(start[c], start[c] + count[c]):
            lx = center[p, 0] * s
            ly = center[p, 1] * s
            out[k, 0] = px + cs * lx - sn * ly
            out[k, 1] = py + sn * lx + cs * ly
            out[k, 2] = half[p, 0] * s
            out[k, 3] = half[p, 1] * s
            out[k, 4] = turn + angle[p]
            for j in range(4):
                out[k, 5 + j] = colors[i, j] if tint[p] else color[p, j]
            out[k, 9] = shape[p]
            out[k, 10] = width[p] * s
            out[k, 11] = sides[p]
            k += 1
    return k
