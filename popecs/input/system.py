"""InputSystem: samples the current source once per fixed step into the world's InputState."""
from __future__ import annotations

from typing import Any

from popecs.ecs import priorities
from popecs.ecs.system import System
from popecs.input.state import InputSample, InputState


class InputSystem(System):
    """Runs first in every step (priorities.INPUT): asks ``source`` for this step's sample.

    Because the sample is taken at a fixed point of every fixed step (never
    per rendered frame), a recorded sequence of samples replays to the same
    simulation. ``source`` may be swapped at any time (keyboard <-> autopilot);
    ``source=None`` means nothing is pressed.
    """

    priority = priorities.INPUT

    def __init__(self, world: Any, source: Any = None) -> None:
        super().__init__(world)
        self.source = source
        self.last_sample = InputSample()

    @property
    def state(self) -> InputState:
        """The world's input state (as of the latest step)."""
        return InputState.of(self.world)

    def process(self, dt: float) -> None:
        sample = self.source.sample(self.world) if self.source is not None else InputSample()
        self.last_sample = sample
        InputState.of(self.world).update(sample, self.world.time)
