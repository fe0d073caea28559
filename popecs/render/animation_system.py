"""MD2AnimationSystem: advances every MD2 critter's frame clock and picks its animation from how it moves.

Runs in the fixed step (priorities.ANIMATION), on the ``anim_state`` and
``anim_time`` columns, so animation is part of the simulation state (and of
save files and digests); drawing only turns the clocks into frame pairs.
The motion policy follows Pop's cSpriteQuake states: death when health is
zero (held on its last frame), pain just after a hit, jump while off the
ground, run while moving sideways, otherwise stand. Critters face the way
they walk.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from popecs.ecs import priorities
from popecs.ecs.components import Health
from popecs.ecs.system import System
from popecs.render.animation import AnimationSet
from popecs.render.components import KIND_CODES

if TYPE_CHECKING:
    from popecs.ecs.world import World

MD2 = KIND_CODES["md2"]


class MD2AnimationSystem(System):
    """Frame clocks and motion-driven animation states for every MD2 sprite.

    ``animation_sets[i]`` is the AnimationSet of model index ``i`` (the
    ``sprite_layer`` column). ``auto`` turns the motion policy off (rules
    then set states with :meth:`set_state`).
    """

    priority = priorities.ANIMATION
    keeps_time = True  # a death plays out while the game is over

    def __init__(self, world: World, animation_sets: list[AnimationSet], *, auto: bool = True,
                 run_speed: float = 0.2, ground_gap: float = 0.05, pain_time: float = 0.3) -> None:
        super().__init__(world)
        self.animation_sets = animation_sets
        self.auto = auto
        self.run_speed, self.ground_gap, self.pain_time = run_speed, ground_gap, pain_time

    def set_state(self, entity: int, state: str) -> None:
        """Put ``entity`` into animation ``state`` (its clock restarts only if the state changes)."""
        cols = self.world.columns
        row = self.world.row_of(entity)
        anims = self.animation_sets[int(cols.sprite_layer[row])]
        sid = anims.index(state)
        if cols.anim_state[row] != sid:
            cols.anim_state[row] = sid
            cols.anim_time[row] = 0.0

    def _state_for(self, entity: int, row: int, anims: AnimationSet) -> str:
        cols, world = self.world.columns, self.world
        health = world.try_component(entity, Health)
        if health is not None and health.dead and "death" in anims:
            return "death"
        if health is not None and world.time - health.last_hit < self.pain_time and "pain" in anims:
            return "pain"
        floor = world.border.ymin + cols.radius[row]
        if cols.pos[row, 1] - floor > self.ground_gap and "jump" in anims:
            return "jump"
        if abs(cols.vel[row, 0]) > self.run_speed and "run" in anims:
            return "run"
        return "stand"

    def process(self, dt: float) -> None:
        cols = self.world.columns
        if len(cols) == 0:
            return
        rows = np.flatnonzero(cols.sprite_kind == MD2)
        if len(rows) == 0:
            return
        cols.anim_time[rows] += dt
        if not self.auto:
            return
        # few MD2 critters (the player, a hoop): per-entity policy is cheap and readable
        for row in rows.tolist():
            entity = int(cols.entity[row])
            anims = self.animation_sets[int(cols.sprite_layer[row])]
            if dt > 0:
                vx = cols.vel[row, 0]
                if vx > self.run_speed:
                    cols.heading[row] = 0.0
                elif vx < -self.run_speed:
                    cols.heading[row] = math.pi
            state = self._state_for(entity, row, anims)
            if state in anims:
                sid = anims.index(state)
                if cols.anim_state[row] != sid:
                    cols.anim_state[row] = sid
                    cols.anim_time[row] = 0.0
