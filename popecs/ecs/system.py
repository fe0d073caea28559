"""System: an esper Processor bound to one World, run by the game loop in priority order."""
from __future__ import annotations

from typing import TYPE_CHECKING

import esper

if TYPE_CHECKING:
    from popecs.ecs.world import World


class System(esper.Processor):
    """Behaviour over a world's data, run once per fixed step.

    Higher ``priority`` runs earlier (esper's convention). The standard
    order of concerns (Pop's step) is given by the constants in
    :mod:`popecs.ecs.priorities`. Subclasses implement ``process(dt)``.
    """

    priority: int = 0
    name: str = ""
    #: True: gets the real step even while the game is over (view-side clocks such as animation)
    keeps_time: bool = False

    def __init__(self, world: "World") -> None:
        self.world = world
        if not self.name:
            self.name = type(self).__name__

    def process(self, dt: float) -> None:  # pragma: no cover - interface
        """Advance this system's concern by ``dt`` seconds."""
        raise NotImplementedError
