"""Compiled loops of the columns (see :mod:`popecs.accel`): moving rows at a flush."""
from __future__ import annotations

import numpy as np

from popecs.accel import kernel


@kernel
def move_rows(block: np.ndarray, holes: np.ndarray, movers: np.ndarray) -> None:  # pragma: no cover - compiled
    """``block[holes[k]] = block[movers[k]]`` for each k, on a column seen as bytes (rows x row bytes).

    One compiled signature serves every numeric column (uint8 rows of any
    width); numpy's ``arr[holes] = arr[movers]`` does the same through a
    temporary, about three times slower per column at a thousand rows.
    """
    width = block.shape[1]
    for k in range(holes.shape[0]):
        src = movers[k]
        dst = holes[k]
        for b in range(width):
            block[dst, b] = block[src, b]
