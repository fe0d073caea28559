"""MD3AnimationSystem: the legs and torso clocks of every MD3 player, picked from how it moves and shoots.

Runs in the fixed step (priorities.ANIMATION, after the armed system), on
columns, so both clocks are simulation state (saved, in digests):

- the legs play ``anim_state`` / ``anim_time`` (the MD2 clock columns; an MD3
  row's ``anim_state`` is an id of its player's
  :class:`~popecs.render.md3_rig.PlayerAnimations`);
- the torso plays ``md3_torso_state`` / ``md3_torso_time``;
- ``md3_reload_seen`` keeps the sum of the row's weapon waits last step: a
  rise means it just fired (the armed system adds a weapon's wait when it shoots).

The policy (all rows at once, numpy): health zero -> BOTH_DEATH1 on both
clocks (held on its last frame); legs LEGS_JUMP while off the ground, LEGS_RUN
while moving sideways faster than ``run_speed``, LEGS_IDLE otherwise; torso
TORSO_ATTACK when the critter fires (played to its end, restarted by each
shot), TORSO_STAND otherwise. Players face the way they walk. Per-player state
ids come from tables built once (:class:`MD3StateTable`). The one Python
loop is over the entities holding :class:`~popecs.ecs.components.Health`
(esper objects), bounded by those holders, not by the players.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from operator import itemgetter
from typing import TYPE_CHECKING, Any

import numpy as np

from popecs.ecs import priorities
from popecs.ecs.columns import ColumnSpec
from popecs.ecs.components import Health
from popecs.ecs.system import System
from popecs.render.components import KIND_CODES
from popecs.render.md3_rig import PlayerAnimations

if TYPE_CHECKING:
    from popecs.ecs.world import World

MD3 = KIND_CODES["md3"]
TORSO_STATE, TORSO_TIME, RELOAD_SEEN = "md3_torso_state", "md3_torso_time", "md3_reload_seen"
MD3_COLUMNS: dict[str, ColumnSpec] = {
    TORSO_STATE: ColumnSpec(np.int16, (), 0),
    TORSO_TIME: ColumnSpec(np.float64, (), 0.0),
    RELOAD_SEEN: ColumnSpec(np.float64, (), 0.0),
}

#: policy state -> animation.cfg names to try, in order (the first the player has is used)
STATE_NAMES: dict[str, tuple[str, ...]] = {
    "death": ("BOTH_DEATH1", "BOTH_DEATH2", "BOTH_DEATH3"),
    "jump": ("LEGS_JUMP", "LEGS_JUMPB"),
    "run": ("LEGS_RUN", "LEGS_WALK"),
    "idle": ("LEGS_IDLE", "LEGS_WALK", "LEGS_RUN"),
    "attack": ("TORSO_ATTACK", "TORSO_ATTACK2", "TORSO_GESTURE"),
    "stand": ("TORSO_STAND", "TORSO_STAND2", "TORSO_GESTURE"),
}


def add_md3_columns(world: World) -> None:
    """Give ``world`` the torso clock columns (idempotent; only games with MD3 players have them)."""
    for name, spec in MD3_COLUMNS.items():
        world.add_column(name, spec)


@dataclass(frozen=True)
class MD3StateTable:
    """``ids[state][player]``: each player's animation id for each policy state (-1 where it has none)."""

    ids: dict[str, np.ndarray]
    lengths: np.ndarray  # (players, animations) seconds of one play, 0-padded

    @classmethod
    def for_sets(cls, sets: list[PlayerAnimations]) -> MD3StateTable:
        """The table of ``sets`` (player index i = ``sets[i]``)."""
        ids = {s: np.array([a.pick(*names) for a in sets] or [-1], dtype=np.int64) for s, names in STATE_NAMES.items()}
        width = max([len(a.names) for a in sets] or [1])
        lengths = np.zeros((max(len(sets), 1), width))
        for i, a in enumerate(sets):  # once, at start: bounded by the players
            lengths[i, : len(a.names)] = a.length
        return cls(ids, lengths)


def health_flags(world: World, rows: np.ndarray, key: Any) -> np.ndarray:
    """Which of ``rows`` hold a Health at zero (bounded by the Health holders: sorted search, no per-row Python)."""
    dead = np.zeros(len(rows), dtype=bool)

    def holders() -> tuple[np.ndarray, list[Any]]:
        found = sorted(world.query(Health), key=itemgetter(0))
        return np.array([e for e, _ in found], dtype=np.int64), [h for _, h in found]

    ents, comps = world.cached(("md3-health", key), holders)
    if not len(ents):
        return dead
    zero = np.array([h.value <= 0 for h in comps], dtype=bool)
    mine = world.columns.entity[rows].astype(np.int64)
    at = np.clip(np.searchsorted(ents, mine), 0, len(ents) - 1)
    has = ents[at] == mine
    dead[has] = zero[at[has]]
    return dead


class MD3AnimationSystem(System):
    """Legs and torso clocks and motion-driven states for every MD3 sprite (``sprite_layer`` = player index).

    ``auto`` False leaves the states to the rules (:meth:`set_states`); the clocks still run.
    """

    priority = priorities.ANIMATION
    keeps_time = True  # a death plays out while the game is over

    def __init__(self, world: World, animation_sets: list[PlayerAnimations], *, auto: bool = True,
                 run_speed: float = 0.2, ground_gap: float = 0.05) -> None:
        super().__init__(world)
        add_md3_columns(world)
        self.animation_sets = animation_sets
        self.table = MD3StateTable.for_sets(animation_sets)
        self.auto, self.run_speed, self.ground_gap = auto, run_speed, ground_gap

    def set_states(self, rows: np.ndarray, name: str, part: str = "both") -> None:
        """Play animation ``name`` on the ``rows``' legs, torso or both (clocks restart only where it changes)."""
        cols = self.world.columns
        rows = np.asarray(rows, dtype=np.intp)
        if not len(rows):
            return
        layers = cols.sprite_layer[rows]
        ids = np.empty(len(rows), dtype=np.int64)
        for layer in np.unique(layers).tolist():  # one lookup per player, not per row
            ids[layers == layer] = self.animation_sets[int(layer)].index(name)
        clocks = [("anim_state", "anim_time")] if part == "legs" else [(TORSO_STATE, TORSO_TIME)] \
            if part == "torso" else [("anim_state", "anim_time"), (TORSO_STATE, TORSO_TIME)]
        for state_col, time_col in clocks:
            state, clock = cols.column(state_col), cols.column(time_col)
            changed = rows[state[rows] != ids]
            state[changed] = ids[state[rows] != ids]
            clock[changed] = 0.0

    def process(self, dt: float) -> None:
        cols = self.world.columns
        if len(cols) == 0:
            return
        rows = np.flatnonzero(cols.sprite_kind == MD3)
        if len(rows) == 0:
            return
        speed = cols.column("anim_speed")[rows] if "anim_speed" in cols.names else 1.0
        legs_state, legs_time = cols.anim_state, cols.anim_time
        torso_state, torso_time = cols.column(TORSO_STATE), cols.column(TORSO_TIME)
        legs_time[rows] += dt * speed
        torso_time[rows] += dt * speed
        fired = self._fired(rows)
        if not self.auto:
            return
        vx = cols.vel[rows, 0]
        if dt > 0:
            cols.heading[rows[vx > self.run_speed]] = 0.0
            cols.heading[rows[vx < -self.run_speed]] = math.pi
        layer = cols.sprite_layer[rows].astype(np.intp)
        ids = {s: v[np.clip(layer, 0, len(v) - 1)] for s, v in self.table.ids.items()}
        dead = health_flags(self.world, rows, id(self)) & (ids["death"] >= 0)
        floor = self.world.border.ymin + cols.radius[rows]
        airborne = cols.pos[rows, 1] - floor > self.ground_gap
        moving = np.abs(vx) > self.run_speed
        legs = np.select([dead, airborne & (ids["jump"] >= 0), moving & (ids["run"] >= 0)],
                         [ids["death"], ids["jump"], ids["run"]], default=ids["idle"])
        now = torso_state[rows].astype(np.intp)
        lengths = self.table.lengths[np.clip(layer, 0, len(self.table.lengths) - 1), np.maximum(now, 0)]
        attacking = (now == ids["attack"]) & (torso_time[rows] < lengths)
        torso = np.select([dead, fired & (ids["attack"] >= 0), attacking], [ids["death"], ids["attack"], now],
                          default=ids["stand"])
        restart = fired & ~dead & (ids["attack"] >= 0)  # every shot starts the attack over
        clocks = ((legs_state, legs_time, legs, None), (torso_state, torso_time, torso, restart))
        for state, clock, new, again in clocks:
            changed = (new >= 0) & (state[rows] != new)
            if again is not None:
                changed |= again
            sel = rows[changed]
            state[sel] = new[changed]
            clock[sel] = 0.0

    def _fired(self, rows: np.ndarray) -> np.ndarray:
        """Which rows fired since the last step: their weapons' summed waits rose (False without combat)."""
        cols = self.world.columns
        if "reload" not in cols.names:
            return np.zeros(len(rows), dtype=bool)
        waits = np.nan_to_num(cols.column("reload")[rows], nan=0.0)
        total = waits.sum(axis=1) if waits.ndim == 2 else waits
        seen = cols.column(RELOAD_SEEN)
        fired: np.ndarray = total > seen[rows] + 1e-9
        seen[rows] = total
        return fired
