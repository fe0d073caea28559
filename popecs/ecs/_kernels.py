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


#: how many columns one :func:`move_rows_of` call moves (a flush moves every column's rows in a few calls)
MOVE_BATCH = 8


@kernel
def move_rows_of(holes: np.ndarray, movers: np.ndarray, count: int, b0: np.ndarray, b1: np.ndarray,
                 b2: np.ndarray, b3: np.ndarray, b4: np.ndarray, b5: np.ndarray, b6: np.ndarray,
                 b7: np.ndarray) -> None:  # pragma: no cover - compiled
    """:func:`move_rows` on the first ``count`` of the blocks ``b0..b7`` (the rest are placeholders), in one call."""
    if count > 0:
        move_rows(b0, holes, movers)
    if count > 1:
        move_rows(b1, holes, movers)
    if count > 2:
        move_rows(b2, holes, movers)
    if count > 3:
        move_rows(b3, holes, movers)
    if count > 4:
        move_rows(b4, holes, movers)
    if count > 5:
        move_rows(b5, holes, movers)
    if count > 6:
        move_rows(b6, holes, movers)
    if count > 7:
        move_rows(b7, holes, movers)
