"""Quake III ``animation.cfg``: the keywords, then the ``BOTH_``, ``TORSO_`` and ``LEGS_`` animation list.

Two layouts exist. Quake III's own (``cg_players.c``) is *positional*:
optional keywords (``sex``, ``headoffset x y z``, ``footsteps``,
``fixedlegs``, ``fixedtorso``) until the first line starting with a digit,
then four numbers per animation (first frame, frame count, looping frames,
frames per second) in the order of :data:`PLAYER_ANIMATIONS`, optionally
followed by Team Arena's six :data:`TEAM_ARENA_ANIMATIONS` (which otherwise
copy TORSO_GESTURE). Spearmint games (Turtle Arena) write *named* lines,
``LEGS_WALK 277 12 12 19``, in any order and with extra names.

Both number the frames as if lower.md3 held the torso-only animations too;
it does not, so Quake III subtracts ``first(LEGS_WALKCR) - first(TORSO_GESTURE)``
(:attr:`AnimationConfig.legs_skip`) from every ``LEGS_*`` first frame, giving
frame numbers in lower.md3's own numbering. A negative count means the
animation plays backwards; fps 0 reads as 1.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from popecs.md3.errors import MD3Error, warn

#: The 25 animations every Quake III player's animation.cfg lists, in file order (bg_public.h).
PLAYER_ANIMATIONS: tuple[str, ...] = (
    "BOTH_DEATH1", "BOTH_DEAD1", "BOTH_DEATH2", "BOTH_DEAD2", "BOTH_DEATH3", "BOTH_DEAD3",
    "TORSO_GESTURE", "TORSO_ATTACK", "TORSO_ATTACK2", "TORSO_DROP", "TORSO_RAISE", "TORSO_STAND", "TORSO_STAND2",
    "LEGS_WALKCR", "LEGS_WALK", "LEGS_RUN", "LEGS_BACK", "LEGS_SWIM", "LEGS_JUMP", "LEGS_LAND", "LEGS_JUMPB",
    "LEGS_LANDB", "LEGS_IDLE", "LEGS_IDLECR", "LEGS_TURN",
)
#: Team Arena's optional six, after the 25; when absent each is a copy of TORSO_GESTURE.
TEAM_ARENA_ANIMATIONS: tuple[str, ...] = (
    "TORSO_GETFLAG", "TORSO_GUARDBASE", "TORSO_PATROL", "TORSO_FOLLOWME", "TORSO_AFFIRMATIVE", "TORSO_NEGATIVE",
)
#: Frame numbers at or beyond this (an int32's range) are refused, with a warning, as no model has them.
FRAME_LIMIT = 2**31 - 1
#: Keywords Quake III reads before the numbers.
PLAYER_KEYWORDS = ("footsteps", "headoffset", "sex", "fixedlegs", "fixedtorso")

_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)$")
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9]*(_[A-Za-z0-9]+)+$")
_COMMENT_NAME = re.compile(r"^\s*([A-Z][A-Z0-9]*(?:_[A-Z0-9]+)*)\b")


@dataclass(frozen=True)
class Animation:
    """One animation: ``count`` frames from ``first`` (in the part's own model numbering), at ``fps``.

    ``looping`` is how many of the last frames loop (0: play once and hold);
    ``reversed`` plays it backwards (a negative count in the file).
    """

    name: str
    first: int
    count: int
    looping: int
    fps: float
    reversed: bool = False

    @property
    def last(self) -> int:
        """The last frame the animation shows."""
        return self.first + max(self.count, 1) - 1

    @property
    def part(self) -> str:
        """Which model it animates: "legs" (lower.md3), "torso" (upper.md3) or "both"."""
        prefix = self.name.split("_", 1)[0].upper()
        return {"LEGS": "legs", "TORSO": "torso"}.get(prefix, "both")


@dataclass
class AnimationConfig:
    """An animation.cfg as read: its animations (legs already offset) and its keywords.

    ``missing`` lists the standard player animations the file lacks,
    ``extra`` the names it has beyond them (named layout), ``copied`` the
    Team Arena animations filled in from TORSO_GESTURE; ``keywords`` holds
    every keyword line Quake III does not know (Spearmint's
    ``default_weapon``, ``speed``, ...) with its values.
    """

    animations: dict[str, Animation]
    layout: str  # "positional" or "named"
    legs_skip: int = 0
    sex: str | None = None
    footsteps: str | None = None
    headoffset: tuple[float, float, float] | None = None
    fixedlegs: bool = False
    fixedtorso: bool = False
    keywords: dict[str, list[str]] = field(default_factory=dict)
    missing: list[str] = field(default_factory=list)
    extra: list[str] = field(default_factory=list)
    copied: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    def __getitem__(self, name: str) -> Animation:
        return self.animations[name]

    def __contains__(self, name: object) -> bool:
        return name in self.animations

    def last_frames(self) -> dict[str, int]:
        """The last frame used of each model: {"legs": lower.md3's, "torso": upper.md3's} (-1: none)."""
        out = {"legs": -1, "torso": -1}
        for a in self.animations.values():
            for part in (("legs", "torso") if a.part == "both" else (a.part,)):
                out[part] = max(out[part], a.last)
        return out

    def check_frames(self, legs_frames: int | None, torso_frames: int | None) -> list[str]:
        """Problems: each animation whose frames do not fit lower.md3 / upper.md3 (``None``: not checked)."""
        problems = []
        for a in self.animations.values():
            for part, have in (("legs", legs_frames), ("torso", torso_frames)):
                if have is None or a.part not in (part, "both"):
                    continue
                if a.first < 0 or a.last >= have:
                    model = "lower.md3" if part == "legs" else "upper.md3"
                    problems.append(f"{a.name} uses frames {a.first}..{a.last}, but {model} has {have} frames")
        return problems


def load_animation_cfg(path: str | os.PathLike[str], names: tuple[str, ...] | None = None) -> AnimationConfig:
    """Read the animation.cfg at ``path`` (see :func:`parse_animation_cfg`); MD3Error when unreadable."""
    try:
        text = Path(path).read_bytes().decode("latin-1")
    except OSError as exc:
        raise MD3Error(f"cannot read animation.cfg {os.fspath(path)!r}: {exc.strerror or exc}") from exc
    return parse_animation_cfg(text, names)


def _lines(text: str) -> list[tuple[int, list[str], str]]:
    """(line number, tokens, the line's // comment) for each line, block comments removed."""
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    out = []
    for number, line in enumerate(text.splitlines(), 1):
        code, _, comment = line.partition("//")
        out.append((number, code.split(), comment))
    return out


def parse_animation_cfg(text: str, names: tuple[str, ...] | None = None) -> AnimationConfig:
    """Parse animation.cfg text, positional or named.

    ``names`` are the slots of a positional file (default: Quake III's 25
    player animations then Team Arena's six; a Tremulous weapon's file has
    its own list). Problems that Quake III would survive (unknown keywords,
    a short list, comments naming another slot) become warnings; a named
    animation without four numbers is skipped with a warning.
    """
    player = names is None
    slots = (*PLAYER_ANIMATIONS, *TEAM_ARENA_ANIMATIONS) if names is None else tuple(names)
    required = PLAYER_ANIMATIONS if player else slots
    notes: list[str] = []
    cfg = AnimationConfig(animations={}, layout="positional", warnings=notes)
    raw: dict[str, tuple[int, int, int, float, int]] = {}  # name -> file numbers and line
    numbers: list[tuple[str, int, str]] = []  # positional tokens with their line and comment
    in_numbers = False
    for line, tokens, comment in _lines(text):
        if not tokens:
            continue
        head = tokens[0]
        if _NUMBER.match(head) and (in_numbers or head[0].isdigit()):
            in_numbers = True
            for tok in tokens:
                if _NUMBER.match(tok):
                    numbers.append((tok, line, comment))
                else:
                    warn(notes, f"line {line}: {tok!r} is not a number (ignored)")
            continue
        if _NAME.match(head) and head.split("_", 1)[0].upper() in ("BOTH", "TORSO", "LEGS") and len(tokens) < 5:
            warn(notes, f"line {line}: {head} needs four numbers (first, count, looping, fps), has "
                        f"{len(tokens) - 1} (ignored)")
            continue
        if len(tokens) >= 5 and _NAME.match(head) and all(_NUMBER.match(t) for t in tokens[1:5]):
            cfg.layout = "named"
            first, count, looping, fps = (float(t) for t in tokens[1:5])
            raw[head.upper()] = (int(first), int(count), int(looping), fps, line)
            if len(tokens) > 5:
                warn(notes, f"line {line}: {head}: {len(tokens) - 5} extra value(s) ignored")
            continue
        if in_numbers:
            warn(notes, f"line {line}: {' '.join(tokens)!r} among the animation numbers ignored")
            continue
        _keyword(cfg, head, tokens[1:], line)
    if numbers:
        _positional(numbers, slots, raw, notes)
    _finish(cfg, raw, required, player, slots)
    return cfg


def _keyword(cfg: AnimationConfig, key: str, values: list[str], line: int) -> None:
    lowered = key.lower()
    if lowered == "headoffset":
        try:
            x, y, z = (float(v) for v in values[:3])
        except ValueError:
            warn(cfg.warnings, f"line {line}: headoffset {' '.join(values)!r}, expected three numbers (ignored)")
        else:
            cfg.headoffset = (x, y, z)
    elif lowered in ("sex", "footsteps"):
        if values:
            setattr(cfg, lowered, values[0].lower() if lowered == "sex" else values[0])
        else:
            warn(cfg.warnings, f"line {line}: {key} without a value (ignored)")
    elif lowered in ("fixedlegs", "fixedtorso"):
        setattr(cfg, lowered, True)
    else:
        cfg.keywords[key] = values


def _positional(numbers: list[tuple[str, int, str]], slots: tuple[str, ...],
                raw: dict[str, tuple[int, int, int, float, int]], notes: list[str]) -> None:
    usable = len(numbers) - len(numbers) % 4
    if usable != len(numbers):
        warn(notes, f"line {numbers[usable][1]}: {len(numbers) - usable} number(s) left over after the last "
                    f"complete animation (ignored)")
    groups = [numbers[i: i + 4] for i in range(0, usable, 4)]
    if len(groups) > len(slots):
        warn(notes, f"line {groups[len(slots)][0][1]}: {len(groups) - len(slots)} animation(s) beyond the "
                    f"{len(slots)} slots (ignored)")
    for slot, group in zip(slots, groups, strict=False):
        (first, line, comment), (count, _, _), (looping, _, _), (fps, _, _) = group
        raw[slot] = (int(float(first)), int(float(count)), int(float(looping)), float(fps), line)
        said = _COMMENT_NAME.match(comment)
        if said and ("_" in said.group(1) or said.group(1) in slots) and said.group(1) != slot:
            warn(notes, f"line {line}: comment names {said.group(1)}, the slot is {slot}")


def _finish(cfg: AnimationConfig, raw: dict[str, tuple[int, int, int, float, int]], required: tuple[str, ...],
            player: bool, slots: tuple[str, ...]) -> None:
    if "LEGS_WALKCR" in raw and "TORSO_GESTURE" in raw:
        skip = raw["LEGS_WALKCR"][0] - raw["TORSO_GESTURE"][0]
        cfg.legs_skip = skip if abs(skip) < FRAME_LIMIT else 0
    for name, (first, count, looping, fps, line) in raw.items():
        if name.startswith("LEGS_"):
            first -= cfg.legs_skip
        if max(abs(first), abs(count), abs(looping)) >= FRAME_LIMIT:
            warn(cfg.warnings, f"line {line}: {name} has frame numbers beyond {FRAME_LIMIT} (ignored)")
            continue
        if fps < 0:
            warn(cfg.warnings, f"line {line}: {name} has fps {fps:g}, expected a positive number (1 used)")
        cfg.animations[name] = Animation(name, first, abs(count), max(looping, 0), fps if fps > 0 else 1.0,
                                         count < 0)
    cfg.missing = [n for n in required if n not in cfg.animations]
    if cfg.missing:
        warn(cfg.warnings, f"{len(cfg.missing)} animation(s) missing: {', '.join(cfg.missing)}")
    cfg.extra = [n for n in cfg.animations if n not in slots]
    if player and "TORSO_GESTURE" in cfg.animations:
        gesture = cfg.animations["TORSO_GESTURE"]
        for name in TEAM_ARENA_ANIMATIONS:
            if name not in cfg.animations:
                cfg.animations[name] = Animation(name, gesture.first, gesture.count, gesture.looping, gesture.fps)
                cfg.copied.append(name)


@dataclass
class AnimationTable:
    """Animations as columns, for playing many players' animations in bulk (see :meth:`frames_at`).

    Built by :meth:`from_config`; row ``i`` is ``names[i]``.
    """

    names: list[str]
    first: np.ndarray  # int64 (A,)
    count: np.ndarray  # int64 (A,), at least 1
    looping: np.ndarray  # int64 (A,), 0..count
    fps: np.ndarray  # float64 (A,), > 0
    reversed: np.ndarray  # bool (A,)

    @classmethod
    def from_config(cls, cfg: AnimationConfig, names: tuple[str, ...] | list[str] | None = None) -> AnimationTable:
        """The table of ``names`` (default: every animation of ``cfg``, in its order); MD3Error for a missing name."""
        chosen = list(cfg.animations) if names is None else list(names)
        missing = [n for n in chosen if n not in cfg.animations]
        if missing:
            raise MD3Error(f"animation.cfg has no {', '.join(missing)}")
        anims = [cfg.animations[n] for n in chosen]
        count = np.array([max(a.count, 1) for a in anims], np.int64)
        return cls(chosen, np.array([a.first for a in anims], np.int64), count,
                   np.clip(np.array([a.looping for a in anims], np.int64), 0, count),
                   np.array([a.fps if a.fps > 0 else 1.0 for a in anims], np.float64),
                   np.array([a.reversed for a in anims], bool))

    def index(self, name: str) -> int:
        """The row of animation ``name``; MD3Error when the table has none."""
        try:
            return self.names.index(name)
        except ValueError:
            raise MD3Error(f"no animation {name!r} in the table (it has {', '.join(self.names)})") from None

    def frame_of(self, ids: np.ndarray, step: np.ndarray) -> np.ndarray:
        """The model frame shown at step ``step`` (0, 1, ... at the animation's fps) of animations ``ids``.

        Quake III's ``CG_RunLerpFrame``: past the end, a looping animation
        cycles its last ``looping`` frames and any other holds its last frame;
        a reversed one counts down from its last frame.
        """
        ids = np.asarray(ids, np.intp)
        f = np.asarray(step, np.int64)
        count, loop = self.count[ids], self.looping[ids]
        past = f - count
        wrapped = np.where(loop > 0, past % np.maximum(loop, 1) + count - loop, count - 1)
        f = np.where(f >= count, wrapped, np.maximum(f, 0))
        frame: np.ndarray = np.where(self.reversed[ids], self.first[ids] + count - 1 - f, self.first[ids] + f)
        return frame

    def frames_at(self, ids: np.ndarray, elapsed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Frame pairs (N, 2) and blends (N,) for N players ``elapsed`` seconds into animations ``ids``.

        The pair is the frame shown at the last whole step and the next one,
        the blend how far between them (the lerp Quake III draws), so it can
        go straight to :func:`popecs.md3.player.pose_players` and a renderer.
        """
        ids = np.asarray(ids, np.intp)
        t = np.maximum(np.asarray(elapsed, np.float64), 0.0) * self.fps[ids]
        t = np.nan_to_num(t, nan=0.0, posinf=2.0**52)  # an absurd fps or time: a finite, whole-number step
        step = np.floor(t)
        k = step.astype(np.int64)
        frames = np.stack([self.frame_of(ids, k), self.frame_of(ids, k + 1)], axis=1)
        return frames, t - step
