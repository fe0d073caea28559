"""System: an esper Processor bound to one World, run by the game loop in priority order."""
from __future__ import annotations

from typing import TYPE_CHECKING

import esper

if TYPE_CHECKING:
    from popecs.ecs.world import World


class System(esper.Processor):
    """Behaviour over a world's data, run once per fixed step.

    A subclass takes the world first and calls ``super().__init__(world)``
    (which sets ``self.world`` and ``self.name``); its other constructor
    arguments are its own. ``process(dt)`` does one step (``dt`` seconds,
    the game's fixed step). Higher ``priority`` runs earlier (esper's
    convention); the standard order of concerns (Pop's step: input,
    listeners, forces, integrate, collisions, rules, lifecycle, animation)
    is given by the constants in :mod:`popecs.ecs.priorities`. Add one with
    ``game.add_system(system)``. Work on whole numpy columns
    (``self.world.columns.pos[rows]``), not entity by entity::

        class Drift(System):
            priority = priorities.FORCES + 10          # just before the forces

            def __init__(self, world, speed):
                super().__init__(world)
                self.speed = speed

            def process(self, dt):
                self.world.columns.vel[:, 0] += self.speed * dt   # every body at once
    """

    priority: int = 0
    name: str = ""
    #: True: gets the real step even while the game is over (view-side clocks such as animation)
    keeps_time: bool = False

    def __init__(self, world: World) -> None:
        self.world = world
        if not self.name:
            self.name = type(self).__name__

    def process(self, dt: float) -> None:  # pragma: no cover - interface
        """Advance this system's concern by ``dt`` seconds."""
        raise NotImplementedError
