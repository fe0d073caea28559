"""MD2AnimationSystem: advances every MD2 critter's frame clock and picks its animation from how it moves.

Runs in the fixed step (priorities.ANIMATION), on the ``anim_state`` and
``anim_time`` columns, so animation is part of the simulation state (and of
save files and digests); drawing only turns the clocks into frame pairs.
The motion policy follows Pop's cSpriteQuake states: death when health is
zero (held on its last frame), pain just after a hit, jump while off the
ground, run while moving sideways, otherwise stand. Critters face the way
they walk.

The whole step is one compiled pass over the rows
(:func:`popecs.render._animation_kernels.animate`): clocks, facing and the
state choice for every critter, with each model's state ids looked up from
per-model tables built once (:class:`StateTable`); :meth:`MD2AnimationSystem.process_reference`
is the same step in whole-array numpy, and the tests hold the two equal. The one Python
loop left is over the entities that hold a :class:`Health` component (an
esper object, not a column; found from the cached index): it is bounded by
the number of Health holders (the player, bosses), not by the number of
critters.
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
from popecs.render._animation_kernels import animate
from popecs.render.animation import AnimationSet
from popecs.render.components import KIND_CODES

if TYPE_CHECKING:
    from popecs.ecs.world import World

MD2 = KIND_CODES["md2"]
_NO_SPEED = np.zeros(0)
_NO_FLAGS = np.zeros(0, dtype=bool)
_NO_IDS = np.zeros(1, dtype=np.int64)

#: The states the motion policy picks from, in priority order (stand is the fallback).
POLICY_STATES = ("death", "pain", "jump", "run", "stand")

#: The optional per-body playback rate column (1: the animation's own fps); see :func:`add_animation_speed`.
ANIM_SPEED = "anim_speed"


def add_animation_speed(world: World) -> None:
    """Give ``world`` an ``anim_speed`` column (default 1.0): each MD2 clock then advances by dt times its speed.

    Opt-in, so save files of games that do not use it keep their columns; a game that adds it
    saves and restores the speeds with the rest of the columns.
    """
    world.add_column(ANIM_SPEED, ColumnSpec(np.float64, (), 1.0))


@dataclass(frozen=True)
class StateTable:
    """Per-model state ids of the policy's states: ``ids[state][model]``, -1 where the model lacks the state."""

    ids: dict[str, np.ndarray]

    @classmethod
    def for_sets(cls, animation_sets: list[AnimationSet]) -> StateTable:
        """The table of ``animation_sets`` (model index i = ``animation_sets[i]``)."""
        return cls({s: np.array([a.index(s) if s in a else -1 for a in animation_sets] or [-1], dtype=np.int64)
                    for s in POLICY_STATES})


class MD2AnimationSystem(System):
    """Frame clocks and motion-driven animation states for every MD2 sprite.

    ``animation_sets[i]`` is the AnimationSet of model index ``i`` (the
    ``sprite_layer`` column). ``auto`` turns the motion policy off (rules
    then set states with :meth:`set_state` / :meth:`set_states`).
    """

    priority = priorities.ANIMATION
    keeps_time = True  # a death plays out while the game is over

    def __init__(self, world: World, animation_sets: list[AnimationSet], *, auto: bool = True,
                 run_speed: float = 0.2, ground_gap: float = 0.05, pain_time: float = 0.3) -> None:
        super().__init__(world)
        self.animation_sets = animation_sets
        self.auto = auto
        self.run_speed, self.ground_gap, self.pain_time = run_speed, ground_gap, pain_time
        self._table: StateTable | None = None
        self._table_key: tuple[int, ...] = ()

    def state_table(self) -> StateTable:
        """The per-model state ids, rebuilt only when ``animation_sets`` changes."""
        key = tuple(id(a) for a in self.animation_sets)
        if self._table is None or key != self._table_key:
            self._table, self._table_key = StateTable.for_sets(self.animation_sets), key
        return self._table

    def set_state(self, entity: int, state: str) -> None:
        """Put ``entity`` into animation ``state`` (its clock restarts only if the state changes)."""
        self.set_states(np.array([self.world.row_of(entity)]), state)

    def set_states(self, rows: np.ndarray, state: str) -> None:
        """Put the column ``rows`` into animation ``state`` at once (clocks restart only where it changes).

        Every row's model must have ``state`` (KeyError naming the model's states otherwise).
        """
        cols = self.world.columns
        rows = np.asarray(rows, dtype=np.intp)
        if not len(rows):
            return
        layers = cols.sprite_layer[rows]
        sids = np.empty(len(rows), dtype=np.int64)
        for layer in np.unique(layers).tolist():  # one lookup per model, not per row
            sids[layers == layer] = self.animation_sets[int(layer)].index(state)
        changed = cols.anim_state[rows] != sids
        cols.anim_state[rows[changed]] = sids[changed]
        cols.anim_time[rows[changed]] = 0.0

    def _health(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(dead, hurt) masks over ``rows``: zero health, and hit within ``pain_time``.

        The Health holders are found once per change of the component index
        and kept (see :meth:`popecs.ecs.World.ids_with`); their flags are read in one
        pass over them (esper keeps Health as objects): bounded by the
        Health holders (the player, bosses), not by the critters.
        """
        world = self.world
        dead = np.zeros(len(rows), dtype=bool)
        hurt = np.zeros(len(rows), dtype=bool)
        def holders() -> tuple[np.ndarray, list[Any]]:  # one pass over the holders, when the index changed
            found = sorted(world.query(Health), key=itemgetter(0))
            return np.array([e for e, _ in found], dtype=np.int64), [h for _, h in found]

        batch = world.batch
        if batch is not None:  # a batch of worlds: the Health holders are its players, each at its world's time
            value = batch.player_values(Health, "value", np.inf)
            last_hit = batch.player_values(Health, "last_hit", -np.inf)
            w = batch.of_rows(rows)
            mine = world.columns.entity[rows] == batch.player_ids[w]
            dead[mine] = value[w[mine]] <= 0
            hurt[mine] = batch.clock[w[mine]] - last_hit[w[mine]] < self.pain_time
            return dead, hurt
        ents, comps = world.cached(("health", id(self)), holders)
        if not len(ents):
            return dead, hurt
        now, pain = world.time, self.pain_time
        flags = np.array([(h.value <= 0, now - h.last_hit < pain) for h in comps], dtype=bool).reshape(-1, 2)
        # match the MD2 rows' entities against the holders (sorted search, no per-row Python)
        mine = world.columns.entity[rows].astype(np.int64)
        at = np.clip(np.searchsorted(ents, mine), 0, len(ents) - 1)
        has = ents[at] == mine
        dead[has] = flags[at[has], 0]
        hurt[has] = flags[at[has], 1]
        return dead, hurt

    def process(self, dt: float) -> None:
        """Advance the MD2 clocks, facing and states in one compiled pass (:func:`animate`)."""
        cols = self.world.columns
        n = len(cols)
        if n == 0:
            return
        speed = cols.column(ANIM_SPEED) if ANIM_SPEED in cols.names else _NO_SPEED
        if self.auto:
            dead, hurt = self._row_flags(n)
            ids = self.state_table().ids
            death, pain, jump, run, stand = (ids[s] for s in POLICY_STATES)
        else:
            dead = hurt = _NO_FLAGS
            death = pain = jump = run = stand = _NO_IDS
        animate(cols.sprite_kind, MD2, cols.anim_time, speed, float(dt), self.auto, cols.vel, cols.heading,
                float(self.run_speed), cols.sprite_layer, death, pain, jump, run, stand, dead, hurt, cols.pos,
                cols.radius, float(self.world.border.ymin), float(self.ground_gap), cols.anim_state)

    def _row_flags(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """(dead, hurt) over all ``n`` rows: :meth:`_health`'s flags, set only at the Health holders' rows.

        In a batch the holders are the players: one gather of each world's
        player row, its Health value and last hit (bounded by the worlds).
        """
        dead = np.zeros(n, dtype=bool)
        hurt = np.zeros(n, dtype=bool)
        batch = self.world.batch
        if batch is not None:
            rows = batch.player_rows_now()
            has = rows >= 0
            value = batch.player_values(Health, "value", np.inf)
            last_hit = batch.player_values(Health, "last_hit", -np.inf)
            at = rows[has]
            dead[at] = value[has] <= 0
            hurt[at] = batch.clock[has] - last_hit[has] < self.pain_time
            return dead, hurt
        rows = np.flatnonzero(self.world.columns.sprite_kind == MD2)
        dead[rows], hurt[rows] = self._health(rows)
        return dead, hurt

    def process_reference(self, dt: float) -> None:
        """:meth:`process` in whole-array numpy over the MD2 rows (the form the kernel replaced; tests compare)."""
        cols = self.world.columns
        if len(cols) == 0:
            return
        rows = np.flatnonzero(cols.sprite_kind == MD2)
        if len(rows) == 0:
            return
        if ANIM_SPEED in cols.names:
            cols.anim_time[rows] += dt * cols.column(ANIM_SPEED)[rows]
        else:
            cols.anim_time[rows] += dt
        if not self.auto:
            return
        vx = cols.vel[rows, 0]
        if dt > 0:
            cols.heading[rows[vx > self.run_speed]] = 0.0
            cols.heading[rows[vx < -self.run_speed]] = math.pi
        ids = self.state_table().ids
        layer = cols.sprite_layer[rows].astype(np.intp)
        death, pain, jump, run, stand = (ids[s][layer] for s in POLICY_STATES)
        dead, hurt = self._health(rows)
        floor = self.world.border.ymin + cols.radius[rows]
        airborne = cols.pos[rows, 1] - floor > self.ground_gap
        moving = np.abs(vx) > self.run_speed
        new = np.select([dead & (death >= 0), hurt & (pain >= 0), airborne & (jump >= 0), moving & (run >= 0)],
                        [death, pain, jump, run], default=stand)
        changed = (new >= 0) & (cols.anim_state[rows] != new)
        if changed.any():
            sel = rows[changed]
            cols.anim_state[sel] = new[changed]
            cols.anim_time[sel] = 0.0
