"""Weapons: what one ``armed = { ... }`` table says (Pop's cCritterArmed), checked once.

A :class:`Weapon` names the bullet it fires and how: the action that fires
it (or ``auto``, Pop's cCritterArmedRobot), the wait between shots, the
muzzle speed added to the shooter's velocity along the aim, the shots'
lifetime and damage, the aim (along the heading, at the cursor, at the
nearest body of a tag) and the bullet kind:

- ``plain``: dies on its first hit (a body or a wall) and at the world's edge;
- ``rubber``: bounces off walls and edges and lives its whole lifetime;
- ``missile``: accelerates toward the nearest body of ``target`` (Pop's
  SilverMissile: acceleration 20), dies on its first hit, keeps its own edge.

An :class:`Armed` is a shooter's weapons and the team its shooters are on.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any

#: bullet kinds, as the ``shot`` column codes them (0: not a shot)
KINDS: tuple[str, ...] = ("plain", "rubber", "missile")
PLAIN, RUBBER, MISSILE = 1, 2, 3
KIND_CODES: dict[str, int] = {"plain": PLAIN, "rubber": RUBBER, "missile": MISSILE}
#: where a weapon aims
AIMS: tuple[str, ...] = ("heading", "cursor", "nearest")
#: the most weapons one shooter carries (the ``reload`` column holds one timer each)
MAX_WEAPONS = 4

#: Pop's figures (critterarmed.cpp): waitshoot 0.06 s, bullet speed 10, life 3 s, 8 bullets a shooter, missile accel 20
POP_WAIT = 0.06
POP_MUZZLE_SPEED = 10.0
POP_LIFETIME = 3.0
POP_MAX_BULLETS = 8
POP_HOMING = 20.0


@dataclass(frozen=True)
class Weapon:
    """One gun: the bullet it fires, when, how fast, where to, and what its shots do.

    ``bullet`` is a bullet name the armed system knows (a prefab in a
    configured game). ``fire`` is the action that fires it while held;
    ``auto`` fires on its own every ``wait`` seconds (from a random phase).
    ``wait`` is the least time between shots (at most one shot a step).
    A shot leaves at the shooter's velocity plus ``muzzle_speed`` along
    the aim, from just outside the shooter, and lives ``lifetime``
    seconds. ``damage`` is what it takes from a Health it hits.
    ``aim``: ``heading``, ``cursor`` (the mouse's world position while it
    is over the window, else the heading) or ``nearest`` (the nearest body
    tagged ``target`` within ``range``, else the heading). A missile homes
    on the nearest ``target`` within ``range`` with acceleration
    ``homing``. ``max_bullets`` (0: no limit) caps a shooter's live shots of
    this weapon: a new shot past it removes the oldest. A kill adds
    ``kill_score`` to a shooter's Score.
    """

    bullet: str
    kind: str = "plain"
    fire: str = "fire"
    auto: bool = False
    wait: float = POP_WAIT
    muzzle_speed: float = POP_MUZZLE_SPEED
    lifetime: float = POP_LIFETIME
    damage: float = 1.0
    aim: str = "heading"
    target: str = ""
    range: float = math.inf
    max_bullets: int = POP_MAX_BULLETS
    homing: float = POP_HOMING
    kill_score: int = 1

    def __post_init__(self) -> None:
        problem = weapon_problem(vars(self))
        if problem is not None:
            key, text = problem
            raise ValueError(f"Weapon {key} {text}")

    @property
    def code(self) -> int:
        """The bullet kind's ``shot`` column code."""
        return KIND_CODES[self.kind]


def _finite_nonneg(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) and x >= 0


def weapon_problem(values: Mapping[str, Any]) -> tuple[str, str] | None:
    """The first thing wrong with a weapon's settings (its fields by name) as (key, what was expected), or None."""
    w = SimpleNamespace(**values)
    if not isinstance(w.bullet, str) or not w.bullet:
        return "bullet", f"must name a bullet, got {w.bullet!r}"
    if w.kind not in KINDS:
        return "kind", f"must be one of {', '.join(KINDS)}, got {w.kind!r}"
    if w.aim not in AIMS:
        return "aim", f"must be one of {', '.join(AIMS)}, got {w.aim!r}"
    if not w.auto and not w.fire:
        return "fire", "must name the action that fires it (or set auto = true)"
    for key in ("wait", "muzzle_speed", "damage", "homing"):
        if not _finite_nonneg(getattr(w, key)):
            return key, f"must be a finite number >= 0, got {getattr(w, key)!r}"
    if not (isinstance(w.lifetime, (int, float)) and w.lifetime > 0):
        return "lifetime", f"must be a number > 0 (or inf), got {w.lifetime!r}"
    if not (isinstance(w.range, (int, float)) and w.range > 0):
        return "range", f"must be a number > 0 (or inf), got {w.range!r}"
    if isinstance(w.max_bullets, bool) or not isinstance(w.max_bullets, int) or w.max_bullets < 0:
        return "max_bullets", f"must be a whole number >= 0 (0: no limit), got {w.max_bullets!r}"
    if isinstance(w.kill_score, bool) or not isinstance(w.kill_score, int):
        return "kill_score", f"must be a whole number, got {w.kill_score!r}"
    needs_target = w.aim == "nearest" or w.kind == "missile"
    if needs_target and not w.target:
        why = "aim = \"nearest\"" if w.aim == "nearest" else "a missile"
        return "target", f"must name the tag to aim or home at (needed by {why})"
    if w.target and not w.target.isidentifier():
        return "target", f"must be a tag name (an identifier), got {w.target!r}"
    return None


@dataclass(frozen=True)
class Armed:
    """A shooter's loadout: its weapons (1 to MAX_WEAPONS) and the team (>= 1) a shooter on no team joins."""

    weapons: tuple[Weapon, ...]
    team: int

    def __post_init__(self) -> None:
        if not 1 <= len(self.weapons) <= MAX_WEAPONS:
            raise ValueError(f"Armed needs 1 to {MAX_WEAPONS} weapons, got {len(self.weapons)}")
        if isinstance(self.team, bool) or not isinstance(self.team, int) or not 1 <= self.team < 2**31:
            raise ValueError(f"Armed.team must be a whole number >= 1, got {self.team!r}")
