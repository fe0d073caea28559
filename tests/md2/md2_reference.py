"""The MD2 reader's former per-item code, kept as the reference its bulk replacements are tested against.

:func:`glcmds_per_command` is the GL command walk as it was (one numpy
record view and ``np.stack`` per command); :func:`derive_per_frame` the
animation derivation (one regex per frame name). Both are deliberately the
slow, obvious forms.
"""
from __future__ import annotations

from typing import cast

import numpy as np

from popecs.md2 import format as fmt
from popecs.md2.animations import split_frame_name
from popecs.md2.errors import MD2Error
from popecs.md2.model import GLCommand


def glcmds_per_command(data: bytes, h: dict[str, int]) -> list[GLCommand]:
    """Decode the strip/fan stream one command at a time (the reader's former ``_read_glcmds``)."""
    n_words = h["num_glcmds"]
    if not n_words:
        return []
    ofs = h["ofs_glcmds"]
    words = np.frombuffer(data, dtype="<i4", count=n_words, offset=ofs)
    commands: list[GLCommand] = []
    pos = 0
    while True:
        if pos >= n_words:
            raise MD2Error(f"glcmds: no terminating 0 within num_glcmds ({n_words}) words "
                           f"(section at offset {ofs})")
        count = int(words[pos])
        if count == 0:
            return commands
        n = abs(count)
        stop = pos + 1 + 3 * n
        if stop > n_words:
            raise MD2Error(f"glcmds: command at word {pos} (offset {ofs + 4 * pos}) has {n} vertices, "
                           f"running past the section's {n_words} words")
        run = np.frombuffer(data, dtype=fmt.GLCMD_VERTEX_DTYPE, count=n, offset=ofs + 4 * (pos + 1))
        indices = run["index"].astype(np.int32)
        bad = (indices < 0) | (indices >= h["num_xyz"])
        if bad.any():
            k = int(np.argmax(bad))
            raise MD2Error(f"glcmds: command at word {pos} (offset {ofs + 4 * pos}) vertex {k}: "
                           f"index {indices[k]} out of range (num_xyz is {h['num_xyz']})")
        texcoords = np.stack([run["s"], run["t"]], axis=1).astype(np.float32)
        commands.append(GLCommand("strip" if count > 0 else "fan", texcoords, indices))
        pos = stop


def derive_per_frame(frame_names: list[str]) -> dict[str, tuple[int, int]]:
    """The animations of ``frame_names``, one regex split per frame (the former ``derive_animations``)."""
    animations: dict[str, tuple[int, int]] = {}
    runs: list[tuple[str, int, int]] = []
    for index, name in enumerate(frame_names):
        prefix = split_frame_name(name)[0] or "frames"
        if runs and runs[-1][0] == prefix:
            runs[-1] = (prefix, runs[-1][1], index)
        else:
            runs.append((prefix, index, index))
    seen: dict[str, int] = {}
    for prefix, first, last in runs:
        seen[prefix] = seen.get(prefix, 0) + 1
        name = prefix if seen[prefix] == 1 else f"{prefix}_{seen[prefix]}"
        animations[name] = (first, last)
        for sub, (a, b) in _hundreds_per_frame(frame_names, first, last).items():
            animations.setdefault(f"{name}{sub}", (a, b))
    return animations


def _hundreds_per_frame(frame_names: list[str], first: int, last: int) -> dict[int, tuple[int, int]]:
    numbers = [split_frame_name(frame_names[i])[1] for i in range(first, last + 1)]
    if any(n is None or n < 100 or n > 999 for n in numbers):
        return {}
    groups: dict[int, tuple[int, int]] = {}
    for offset, n in enumerate(cast("list[int]", numbers)):
        group = n // 100
        if group in groups:
            if groups[group][1] != first + offset - 1:
                return {}
            groups[group] = (groups[group][0], first + offset)
        else:
            groups[group] = (first + offset, first + offset)
    return groups if len(groups) >= 2 else {}
