"""Animation ranges: the standard Quake II player table and ranges derived from frame names.

Most MD2 files name their frames ``stand01..stand40``, ``run1..run6``, and
Quake's own tools number sub-animations in hundreds (``pain101..pain104``,
``pain201..``), so a frame name is a prefix plus a number. Runs of
consecutive frames with the same prefix become one animation.
:func:`split_frame_names` splits every name of a model at once, in numpy;
:func:`split_frame_name` is the same rule for one name.
"""
from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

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
#: code points split_frame_name drops from the end of a prefix
_SEPARATORS = np.array([ord(c) for c in " _-."], np.uint32)
#: the most trailing digits an int64 holds exactly
_MAX_DIGITS = 18
_POW10 = 10 ** np.arange(_MAX_DIGITS + 1, dtype=np.int64)


def split_frame_names(names: Sequence[str]) -> tuple[list[str], np.ndarray]:
    """:func:`split_frame_name` of every name at once: (prefixes, numbers int64 (N,), -1 where no digits).

    Names of code points 1..255 (every name read from a file) are split in
    whole-array numpy; any other name, and a number of more than 18 digits
    (kept as 2**63 - 1), by :func:`split_frame_name` itself.
    """
    split = _split_codes(names)
    prefixes: list[str] = split.codes.view(f"<U{split.codes.shape[1]}").ravel().tolist()
    for i, prefix in split.exact.items():
        prefixes[i] = prefix
    return prefixes, split.numbers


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

    def prefix(self, i: int) -> str:
        """Name ``i``'s prefix."""
        return self.exact.get(i) or self.codes[i, :self.lengths[i]].tobytes().decode("utf-32-le")


def _split_codes(names: Sequence[str]) -> _Split:
    n = len(names)
    if "\0" in "".join(names):  # numpy's str arrays drop trailing NULs: no bulk form for such names
        slow = np.ones(n, bool)
        arr = np.array([""] * n, dtype="<U1")
    else:
        arr = np.array(names, dtype="<U1" if n == 0 else str)
        slow = np.zeros(n, bool)
    width = max(arr.dtype.itemsize // 4, 1)
    codes = arr.view(np.uint32).reshape(n, width)
    cols = np.arange(width)
    valid = codes != 0
    slow |= (codes >= 256).any(axis=1)
    text = ~_SPACES[np.minimum(codes, 255)] & valid
    has_text = text.any(axis=1)
    start = np.where(has_text, np.argmax(text, axis=1), 0)
    end = np.where(has_text, width - np.argmax(text[:, ::-1], axis=1), 0)  # one past the last non-space
    inside = (cols >= start[:, None]) & (cols < end[:, None])
    digit = (codes >= 48) & (codes <= 57)
    digits_at = np.maximum(_last(inside & ~digit) + 1, start)  # where the trailing run of digits begins
    n_digits = end - digits_at
    slow |= n_digits > _MAX_DIGITS
    in_number = (cols >= digits_at[:, None]) & (cols < end[:, None])
    power = np.clip(end[:, None] - 1 - cols, 0, _MAX_DIGITS)
    values = np.where(in_number, (codes.astype(np.int64) - 48) * _POW10[power], 0).sum(axis=1)
    numbers = np.where(n_digits > 0, values, -1).astype(np.int64)
    kept = (cols >= start[:, None]) & (cols < digits_at[:, None]) & ~np.isin(codes, _SEPARATORS)
    lengths = (np.maximum(_last(kept) + 1, start) - start).astype(np.int64)
    take = np.minimum(start[:, None] + cols, width - 1)
    prefixes = np.where(cols < lengths[:, None], np.take_along_axis(codes, take, axis=1), 0).astype(np.uint32)
    exact: dict[int, str] = {}
    for i in np.flatnonzero(slow).tolist():  # only names no file holds: not a per-frame loop of a load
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


def _last(mask: np.ndarray) -> np.ndarray:
    """Per row, the last column where ``mask`` is true, or -1."""
    width = mask.shape[1]
    found = mask.any(axis=1)
    last: np.ndarray = np.where(found, width - 1 - np.argmax(mask[:, ::-1], axis=1), -1)
    return last


def derive_animations(frame_names: Sequence[str]) -> dict[str, tuple[int, int]]:
    """Animation name -> (first, last) inclusive frame indices, derived from frame names.

    Consecutive frames sharing a prefix form one animation named by that
    prefix (a prefix that comes back later gets ``_2``, ``_3``...). When the
    numbers inside such a run restart in hundreds (``death101..death106,
    death201..``), each hundred is also listed as ``death1``, ``death2``...
    so both the whole run and its parts can be played. Frames with no
    letters at all are named ``frames``. The names are split in bulk
    (:func:`split_frame_names`); the loop is over runs, not frames.
    """
    if not len(frame_names):
        return {}
    split = _split_codes(frame_names)
    firsts = np.flatnonzero(~split.same_as_previous())
    lasts = np.append(firsts[1:] - 1, len(frame_names) - 1)
    animations: dict[str, tuple[int, int]] = {}
    seen: dict[str, int] = {}
    runs: list[tuple[str, int, int]] = []
    for first, last in zip(firsts.tolist(), lasts.tolist(), strict=True):
        prefix = split.prefix(first) or "frames"
        if runs and runs[-1][0] == prefix:  # "123" (unnamed: "frames") then "frames01": one run
            runs[-1] = (prefix, runs[-1][1], last)
        else:
            runs.append((prefix, first, last))
    for prefix, first, last in runs:
        seen[prefix] = seen.get(prefix, 0) + 1
        name = prefix if seen[prefix] == 1 else f"{prefix}_{seen[prefix]}"
        animations[name] = (first, last)
        for sub, (a, b) in _hundreds(split.numbers[first:last + 1], first).items():
            animations.setdefault(f"{name}{sub}", (a, b))
    return animations


def _hundreds(numbers: np.ndarray, first: int) -> dict[int, tuple[int, int]]:
    """Sub-ranges of a run numbered ``N01, N02, ... M01, ...``; empty unless there are two or more.

    ``numbers`` are the run's frame numbers (-1: none) and ``first`` the
    run's first frame. Each hundred must be one block of consecutive frames
    (a hundred that comes back is not this numbering scheme).
    """
    if len(numbers) == 0 or numbers.min() < 100 or numbers.max() > 999:
        return {}
    groups = numbers // 100
    starts = np.flatnonzero(np.append(True, groups[1:] != groups[:-1]))
    if len(starts) < 2 or len(np.unique(groups[starts])) != len(starts):
        return {}
    stops = np.append(starts[1:] - 1, len(numbers) - 1)
    return {g: (first + a, first + b) for g, a, b in zip(groups[starts].tolist(), starts.tolist(), stops.tolist(),
                                                         strict=True)}


def standard_name(name: str) -> str | None:
    """The standard-table name an animation corresponds to, or None if unknown."""
    if name in STANDARD_ANIMATIONS:
        return name
    return ALIASES.get(name)


def animation_fps(name: str, default: float = DEFAULT_FPS) -> float:
    """Frames per second for an animation: the standard table's, by name or alias, else ``default``."""
    std = standard_name(name)
    return float(STANDARD_ANIMATIONS[std][2]) if std is not None else float(default)
