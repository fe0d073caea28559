"""Animation ranges: the standard Quake II player table and ranges derived from frame names.

Most MD2 files name their frames ``stand01..stand40``, ``run1..run6``, and
Quake's own tools number sub-animations in hundreds (``pain101..pain104``,
``pain201..``), so a frame name is a prefix plus a number. Runs of
consecutive frames with the same prefix become one animation.
"""
from __future__ import annotations

from typing import cast

import re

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


def derive_animations(frame_names: list[str]) -> dict[str, tuple[int, int]]:
    """Animation name -> (first, last) inclusive frame indices, derived from frame names.

    Consecutive frames sharing a prefix form one animation named by that
    prefix (a prefix that comes back later gets ``_2``, ``_3``...). When the
    numbers inside such a run restart in hundreds (``death101..death106,
    death201..``), each hundred is also listed as ``death1``, ``death2``...
    so both the whole run and its parts can be played. Frames with no
    letters at all are named ``frames``.
    """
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
        for sub, (a, b) in _hundreds(frame_names, first, last).items():
            animations.setdefault(f"{name}{sub}", (a, b))
    return animations


def _hundreds(frame_names: list[str], first: int, last: int) -> dict[int, tuple[int, int]]:
    """Sub-ranges of a run numbered ``N01, N02, ... M01, ...``; empty unless there are two or more."""
    numbers = [split_frame_name(frame_names[i])[1] for i in range(first, last + 1)]
    if any(n is None or n < 100 or n > 999 for n in numbers):
        return {}
    groups: dict[int, tuple[int, int]] = {}
    for offset, n in enumerate(cast("list[int]", numbers)):  # all whole numbers: checked above
        group = n // 100
        if group in groups:
            if groups[group][1] != first + offset - 1:
                return {}  # a hundred that comes back is not this numbering scheme
            groups[group] = (groups[group][0], first + offset)
        else:
            groups[group] = (first + offset, first + offset)
    return groups if len(groups) >= 2 else {}


def standard_name(name: str) -> str | None:
    """The standard-table name an animation corresponds to, or None if unknown."""
    if name in STANDARD_ANIMATIONS:
        return name
    return ALIASES.get(name)


def animation_fps(name: str, default: float = DEFAULT_FPS) -> float:
    """Frames per second for an animation: the standard table's, by name or alias, else ``default``."""
    std = standard_name(name)
    return float(STANDARD_ANIMATIONS[std][2]) if std is not None else float(default)
