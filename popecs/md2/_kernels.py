"""The MD2 reader's compiled kernel: one walk over the GL command stream.

The stream is sequential by nature (each command's count says where the
next one starts), so whole-array numpy cannot walk it; this loop does, in
two passes over the words: check and count, then copy every vertex into
flat arrays. :mod:`popecs.md2.reader` turns a failure code into the
:class:`~popecs.md2.errors.MD2Error` naming the word, offset and value.
"""
from __future__ import annotations

import numpy as np

from popecs.accel import kernel

#: status codes of :func:`walk_glcmds` (``status[0]``)
GLCMDS_OK = 0
GLCMDS_NO_END = 1  # no terminating 0 within the words
GLCMDS_OVERRUN = 2  # a command's vertices run past the words; status[1] = its word, status[3] = its count
GLCMDS_BAD_INDEX = 3  # a vertex index outside 0..num_xyz-1; status[1] = word, [2] = vertex, [3] = index


@kernel
def walk_glcmds(words: np.ndarray, floats: np.ndarray,
                num_xyz: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Decode an MD2 GL command stream: (counts int32 (C,), texcoords float32 (V, 2), indices int32 (V,), status).

    ``words`` are the section's int32 words and ``floats`` the same bytes as
    float32. A command is a signed vertex count (> 0 strip, < 0 fan) followed
    by (s, t, vertex index) per vertex; a count of 0 ends the stream.
    ``status`` (int64 (4,)) is ``[GLCMDS_OK, 0, 0, 0]``, or the first
    failure (see the ``GLCMDS_*`` codes); the arrays then hold the commands
    before it.
    """
    n_words = words.shape[0]
    status = np.zeros(4, np.int64)
    pos = 0
    n_cmds = 0
    n_verts = 0
    while True:  # pass 1: check every command, count commands and vertices
        if pos >= n_words:
            status[0] = GLCMDS_NO_END
            break
        count = np.int64(words[pos])
        if count == 0:
            break
        n = abs(count)
        stop = pos + 1 + 3 * n
        if stop > n_words:
            status[0], status[1], status[3] = GLCMDS_OVERRUN, pos, n
            break
        for k in range(n):
            index = words[pos + 3 + 3 * k]
            if index < 0 or index >= num_xyz:
                status[0], status[1], status[2], status[3] = GLCMDS_BAD_INDEX, pos, k, index
                break
        if status[0] != GLCMDS_OK:
            break
        n_cmds += 1
        n_verts += n
        pos = stop
    counts = np.empty(n_cmds, np.int32)
    texcoords = np.empty((n_verts, 2), np.float32)
    indices = np.empty(n_verts, np.int32)
    pos = 0
    v = 0
    for c in range(n_cmds):  # pass 2: copy the checked commands
        count = np.int64(words[pos])
        counts[c] = count
        for k in range(abs(count)):
            w = pos + 1 + 3 * k
            texcoords[v, 0] = floats[w]
            texcoords[v, 1] = floats[w + 1]
            indices[v] = words[w + 2]
            v += 1
        pos += 1 + 3 * abs(count)
    return counts, texcoords, indices, status
