"""Animation ranges: the standard Quake II player table and ranges derived from frame names.

Most MD2 files name their frames ``stand01..stand40``, ``run1..run6``, and
Quake's own tools number sub-animations in hundreds (``pain101..pain104``,
``pain201..``), so a frame name is a prefix plus a number. Runs of
consecutive frames with the same prefix become one animation.
:func:`split_frame_names` splits every name of a model at once (one compiled pass);
:func:`split_frame_name` is the same rule for one name.
"""
from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from popecs.md2._kernels import split_names

#: name -> (first frame, last frame, frames per second), Quake II player models.
STANDARD_ANIMATIONS: dict[str, tuple[int, int, int]] = {
    "stand": (0, 39, 9),
    "run": (40, 45, 10),
    "attack": (46, 53, 10),
    "pain_a": (54, 57, 7),
    "pain_b": (58, 61, 7),
    "pain_c": (62, 65, 7),
    "jump": (66, 71, 7),
    "flip": (72, 83, 7),
    "salute": (84, 94, 7),
    "fallback": (95, 111, 10),
    "wave": (112, 122, 7),
    "point": (123, 134, 6),
    "crouch_stand": (135, 153, 10),
    "crouch_walk": (154, 159, 7),
    "crouch_attack": (160, 168, 10),
    "crouch_pain": (169, 172, 7),
    "crouch_death": (173, 177, 5),
    "death_fallback": (178, 183, 7),
    "death_fallforward": (184, 189, 7),
    "death_fallbackslow": (190, 197, 7),
}

#: Frames per second for an animation the standard table does not know.
DEFAULT_FPS = 9

#: Names real files give their frames -> the standard animation they are.
ALIASES: dict[str, str] = {
    "pain1": "pain_a", "pain2": "pain_b", "pain3": "pain_c", "pain": "pain_a",
    "flipoff": "flip", "taunt": "fallback",
    "crstnd": "crouch_stand", "crstand": "crouch_stand",
    "crwalk": "crouch_walk", "crattak": "crouch_attack", "crattack": "crouch_attack",
    "crpain": "crouch_pain", "crdeath": "crouch_death", "crdeth": "crouch_death",
    "death1": "death_fallback", "death2": "death_fallforward", "death3": "death_fallbackslow",
    "deatha": "death_fallback", "deathb": "death_fallforward", "deathc": "death_fallbackslow",
    "death": "death_fallback",
}

_NAME = re.compile(r"^(.*?)(\d*)$", re.DOTALL)


def split_frame_name(name: str) -> tuple[str, int | None]:
    """Split ``"stand01"`` into ``("stand", 1)``; a name without digits gives ``(name, None)``.

    Separators left at the end of the prefix (``"walk_01"``) are dropped.
    """
    match = _NAME.match(name.strip())
    assert match is not None, "_NAME matches every string"
    prefix, digits = match.groups()
    prefix = prefix.rstrip(" _-.")
    return prefix, (int(digits) if digits else None)


#: code points below 256 that ``str.strip()`` removes (``str.isspace``)
_SPACES = np.zeros(256, bool)
_SPACES[[0x09, 0x0A, 0x0B, 0x0C, 0x0D, 0x1C, 0x1D, 0x1E, 0x1F, 0x20, 0x85, 0xA0]] = True


def split_frame_names(names: Sequence[str]) -> tuple[list[str], np.ndarray]:
    """:func:`split_frame_name` of every name at once: (prefixes, numbers int64 (N,), -1 where no digits).

    Names of code points 1..255 (every name read from a file) are split by
    one compiled pass over all of them; any other name, and a number of more
    than 18 digits (kept as 2**63 - 1), by :func:`split_frame_name` itself.
    """
    split = _split_codes(names)
    return split.prefixes_at(np.arange(len(names))), split.numbers


@dataclass(frozen=True)
class _Split:
    """Names split in bulk: prefixes as zero-padded code points (N, W) with their lengths, and numbers."""

    codes: np.ndarray  # uint32 (N, W)
    lengths: np.ndarray  # int64 (N,)
    numbers: np.ndarray  # int64 (N,), -1: no digits
    exact: dict[int, str]  # the prefixes split one by one (a U array would drop their trailing NULs)

    def same_as_previous(self) -> np.ndarray:
        """bool (N,): whether each prefix equals the one before it (False for the first)."""
        same = np.zeros(len(self.lengths), bool)
        same[1:] = (self.codes[1:] == self.codes[:-1]).all(axis=1) & (self.lengths[1:] == self.lengths[:-1])
        return same

    def prefixes_at(self, rows: np.ndarray) -> list[str]:
        """The prefixes of names ``rows`` (ascending row numbers)."""
        picked = self.codes[rows]
        prefixes: list[str] = picked.view(f"<U{picked.shape[1]}").ravel().tolist()
        if self.exact:
            exact_rows = np.fromiter(self.exact, np.int64, len(self.exact))
            at = np.minimum(np.searchsorted(rows, exact_rows), max(len(rows) - 1, 0))
            for row, k in zip(exact_rows.tolist(), at.tolist(), strict=True):  # the few names split one by one
                if len(rows) and rows[k] == row:
                    prefixes[k] = self.exact[row]
        return prefixes


def _split_codes(names: Sequence[str]) -> _Split:
    n = len(names)
    if "\0" in "".join(names):  # numpy's str arrays drop trailing NULs: no bulk form for such names
        codes = np.zeros((n, 1), np.uint32)
        slow = np.ones(n, bool)
    else:
        arr = np.array(names, dtype="<U1" if n == 0 else str)
        codes = arr.view(np.uint32).reshape(n, max(arr.dtype.itemsize // 4, 1))
        slow = np.zeros(n, bool)
    prefixes, lengths, numbers, slow_kernel = split_names(codes, _SPACES)
    exact: dict[int, str] = {}
    for i in np.flatnonzero(slow | slow_kernel).tolist():  # only names no file holds: not a load's per-frame loop
        prefix, number = split_frame_name(names[i])
        row = np.frombuffer(prefix.encode("utf-32-le"), np.uint32)
        if len(row) > prefixes.shape[1]:
            prefixes = np.pad(prefixes, ((0, 0), (0, len(row) - prefixes.shape[1])))
        prefixes[i] = 0
        prefixes[i, :len(row)] = row
        lengths[i] = len(row)
        numbers[i] = -1 if number is None else min(number, 2**63 - 1)
        exact[i] = prefix
    return _Split(prefixes, lengths, numbers, exact)


def derive_animations(frame_names: Sequence[str]) -> dict[str, tuple[int, int]]:
    """Animation name -> (first, last) inclusive frame indices, derived from frame names.

    Consecutive frames sharing a prefix form one animation named by that
    prefix (a prefix that comes back later gets ``_2``, ``_3``...). When the
    numbers inside such a run restart in hundreds (``death101..death106,
    death201..``), each hundred is also listed as ``death1``, ``death2``...
    so both the whole run and its parts can be played. Frames with no
    letters at all are named ``frames``. The names are split in bulk
    (:func:`split_frame_names`) and the hundreds found in whole-array numpy;
    the loop is over runs, not frames.
    """
    if not len(frame_names):
        return {}
    split = _split_codes(frame_names)
    starts = np.flatnonzero(~split.same_as_previous())
    keys = [prefix or "frames" for prefix in split.prefixes_at(starts)]
    keep = [0] + [k for k in range(1, len(keys)) if keys[k] != keys[k - 1]]  # "123" then "frames01": one run
    firsts = starts[keep]
    lasts = np.concatenate((firsts[1:] - 1, [len(frame_names) - 1]))
    animations: dict[str, tuple[int, int]] = {}
    seen: dict[str, int] = {}
    runs = zip([keys[k] for k in keep], firsts.tolist(), lasts.tolist(), _hundreds(split.numbers, firsts, lasts),
               strict=True)
    for prefix, first, last, parts in runs:
        seen[prefix] = seen.get(prefix, 0) + 1
        name = prefix if seen[prefix] == 1 else f"{prefix}_{seen[prefix]}"
        animations[name] = (first, last)
        for sub, (a, b) in parts.items():
            animations.setdefault(f"{name}{sub}", (a, b))
    return animations


def _hundreds(numbers: np.ndarray, firsts: np.ndarray, lasts: np.ndarray) -> list[dict[int, tuple[int, int]]]:
    """Per run of frames ``firsts[r]..lasts[r]``, its sub-ranges numbered ``N01, N02, ... M01, ...``.

    A run has them when every frame's number (``numbers``, -1: none) is in
    100..999 and its hundreds make two or more blocks of consecutive frames,
    no hundred coming back (that is not this numbering scheme); the others
    get ``{}``.
    """
    n_runs = len(firsts)
    out: list[dict[int, tuple[int, int]]] = [{} for _ in range(n_runs)]
    numbered = np.logical_and.reduceat((numbers >= 100) & (numbers <= 999), firsts)
    if not numbered.any():  # most files: no run is numbered in hundreds
        return out
    run_of = np.repeat(np.arange(n_runs), lasts - firsts + 1)
    groups = numbers // 100
    block = np.ones(len(numbers), bool)
    block[1:] = (groups[1:] != groups[:-1]) | (run_of[1:] != run_of[:-1])
    block_starts = np.flatnonzero(block)
    block_stops = np.concatenate((block_starts[1:] - 1, [len(numbers) - 1]))
    block_run, block_group = run_of[block_starts], groups[block_starts]
    order = np.lexsort((block_group, block_run))
    again = (block_run[order][1:] == block_run[order][:-1]) & (block_group[order][1:] == block_group[order][:-1])
    comes_back = np.zeros(n_runs, bool)
    comes_back[block_run[order][1:][again]] = True
    good = numbered & (np.bincount(block_run, minlength=n_runs) >= 2) & ~comes_back
    chosen = good[block_run]  # only the blocks of runs that have sub-ranges
    for r, g, a, b in zip(block_run[chosen].tolist(), block_group[chosen].tolist(),
                          block_starts[chosen].tolist(), block_stops[chosen].tolist(), strict=True):
        out[r][g] = (a, b)
    return out


def standard_name(name: str) -> str | None:
    """The standard-table name an animation corresponds to, or None if unknown."""
    if name in STANDARD_ANIMATIONS:
        return name
    return ALIASES.get(name)


def animation_fps(name: str, default: float = DEFAULT_FPS) -> float:
    """Frames per second for an animation: the standard table's, by name or alias, else ``default``."""
    std = standard_name(name)
    return float(STANDARD_ANIMATIONS[std][2]) if std is not None else float(default)
