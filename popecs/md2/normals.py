"""The 162 vertex normals of Quake II, indexed by an MD2 vertex's fourth byte.

The table is the project's own data file ``anorms.txt`` beside this module.
"""
from __future__ import annotations

from importlib import resources

import numpy as np

from popecs.md2.format import NUM_NORMALS


def _load_table() -> np.ndarray:
    text = resources.files("popecs.md2").joinpath("anorms.txt").read_text(encoding="ascii")
    table = np.array([[float(x) for x in line.split()] for line in text.splitlines() if line.strip()],
                     dtype=np.float32)
    if table.shape != (NUM_NORMALS, 3):  # a broken install, not a user error
        raise RuntimeError(f"popecs/md2/anorms.txt holds {table.shape}, expected ({NUM_NORMALS}, 3)")
    table.setflags(write=False)
    return table


_CHUNK = 16384

#: float32 (162, 3), read-only.
NORMALS: np.ndarray = _load_table()


def nearest_normal_indices(vectors: np.ndarray) -> np.ndarray:
    """The index of the table normal closest in direction to each vector (..., 3) -> uint8 (...).

    Zero vectors get the index whose dot product is largest with (0, 0, 0),
    i.e. 0; callers that care should pass non-zero vectors.
    """
    v = np.asarray(vectors, dtype=np.float32)
    flat = v.reshape(-1, 3)
    best = np.empty(len(flat), dtype=np.uint8)
    for start in range(0, len(flat), _CHUNK):  # bounded (chunk, 162) temporaries
        stop = start + _CHUNK
        best[start:stop] = np.argmax(flat[start:stop] @ NORMALS.T, axis=1)
    return best.reshape(v.shape[:-1])
