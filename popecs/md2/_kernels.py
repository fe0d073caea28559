"""The MD2 reader's compiled kernels: the GL command walk, the frame decode and the frame-name split.

The GL command stream is sequential by nature (each command's count says
where the next one starts), so whole-array numpy cannot walk it;
:func:`walk_glcmds` does, in two passes over the words: check and count,
then copy every vertex into flat arrays. :func:`decode_frames` turns every
frame's packed vertices into positions, normals and normal indices in one
pass (numpy needs a strided pass per axis and another for the table);
:func:`split_names` splits all frame names in one pass. The reader turns a
failure code into the :class:`~popecs.md2.errors.MD2Error` naming the word,
offset and value.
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
        count = np.int64(words[pos])  # int64 first: abs(-2**31) overflows an int32
        if count == 0:
            break
        n = int(abs(count))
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
        counts[c] = words[pos]
        size = int(abs(np.int64(words[pos])))
        for k in range(size):
            w = pos + 1 + 3 * k
            texcoords[v, 0] = floats[w]
            texcoords[v, 1] = floats[w + 1]
            indices[v] = words[w + 2]
            v += 1
        pos += 1 + 3 * size
    return counts, texcoords, indices, status


@kernel
def decode_frames(section: np.ndarray, framesize: int, scale: np.ndarray, translate: np.ndarray,
                  table: np.ndarray, positions: np.ndarray, normals: np.ndarray,
                  normal_indices: np.ndarray) -> np.ndarray:
    """Decode every frame's packed vertices in one pass; returns int64 (2,): the first bad (frame, vertex) or -1s.

    ``section`` uint8 is the frames section (``framesize`` bytes a frame, its
    vertices from byte 40: x, y, z, normal index). Fills ``positions``
    float32 (F, V, 3) with ``byte * scale + translate`` (float32: multiply,
    round, add, round, as numpy does it), ``normals`` float32 (F, V, 3) with
    the ``table`` rows and ``normal_indices`` uint8 (F, V). Stops at the
    first normal index outside the table and returns its (frame, vertex);
    the outputs are then incomplete.
    """
    bad = np.full(2, -1, np.int64)
    n_normals = table.shape[0]
    for f in range(positions.shape[0]):
        sx, sy, sz = scale[f, 0], scale[f, 1], scale[f, 2]
        tx, ty, tz = translate[f, 0], translate[f, 1], translate[f, 2]
        at = f * framesize + 40
        for v in range(positions.shape[1]):
            n = section[at + 3]
            if n >= n_normals:
                bad[0], bad[1] = f, v
                return bad
            positions[f, v, 0] = np.float32(section[at]) * sx + tx
            positions[f, v, 1] = np.float32(section[at + 1]) * sy + ty
            positions[f, v, 2] = np.float32(section[at + 2]) * sz + tz
            normals[f, v, 0] = table[n, 0]
            normals[f, v, 1] = table[n, 1]
            normals[f, v, 2] = table[n, 2]
            normal_indices[f, v] = n
            at += 4
    return bad


@kernel
def split_names(codes: np.ndarray, spaces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Split frame names into prefix and number: (prefixes uint32 (N, W), lengths, numbers, slow) in one pass.

    ``codes`` uint32 (N, W) are the names' code points, zero-padded (no
    name holds a NUL); ``spaces`` bool (256,) marks what ``str.strip()``
    removes. Per name, as :func:`popecs.md2.animations.split_frame_name`:
    strip spaces, take the trailing run of digits as the number (-1: none),
    drop spaces, ``_``, ``-`` and ``.`` from the end of the rest, which is
    the prefix (left-aligned in ``prefixes``, ``lengths`` long). ``slow`` marks the names this cannot
    split exactly (a code point >= 256, or more than 18 digits).
    """
    n, width = codes.shape
    prefixes = np.zeros((n, width), np.uint32)
    lengths = np.zeros(n, np.int64)
    numbers = np.full(n, -1, np.int64)
    slow = np.zeros(n, np.bool_)
    for i in range(n):
        end = 0
        while end < width and codes[i, end] != 0:
            if codes[i, end] >= 256:
                slow[i] = True
            end += 1
        if slow[i]:
            continue
        start = 0
        while start < end and spaces[codes[i, start]]:
            start += 1
        while end > start and spaces[codes[i, end - 1]]:
            end -= 1
        digits = end
        while digits > start and 48 <= codes[i, digits - 1] <= 57:
            digits -= 1
        if end - digits > 18:
            slow[i] = True
            continue
        if end > digits:
            value = 0
            for k in range(digits, end):
                value = value * 10 + int(np.int64(codes[i, k]) - 48)
            numbers[i] = value
        stop = digits
        while stop > start and (codes[i, stop - 1] == 32 or codes[i, stop - 1] == 95
                                or codes[i, stop - 1] == 45 or codes[i, stop - 1] == 46):
            stop -= 1
        for k in range(start, stop):
            prefixes[i, k - start] = codes[i, k]
        lengths[i] = stop - start
    return prefixes, lengths, numbers, slow
