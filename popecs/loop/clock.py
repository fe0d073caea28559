"""The fixed-step clock: an accumulator that turns frame time into whole simulation steps."""
from __future__ import annotations

from dataclasses import dataclass

from popecs.ecs import validate as v


@dataclass
class FixedStepClock:
    """Turns variable frame times into a whole number of fixed steps plus a leftover fraction.

    Frame times are clamped to ``max_frame`` (no spiral of death); ``speed``
    scales game time (0.5 = slow motion); ``paused`` stops the simulation.
    ``alpha`` is how far the leftover reaches into the next step, for
    interpolated drawing.
    """

    step: float = 1.0 / 120.0
    max_frame: float = 0.25
    speed: float = 1.0
    paused: bool = False
    accumulator: float = 0.0

    def __post_init__(self) -> None:
        self.step = v.positive("clock.step", self.step)
        self.max_frame = v.positive("clock.max_frame", self.max_frame)
        self.speed = v.non_negative("clock.speed", self.speed)

    def steps_for(self, frame_dt: float) -> int:
        """Add a frame's time and return how many fixed steps are due now."""
        frame_dt = min(max(0.0, v.finite_scalar("frame_dt", frame_dt)), self.max_frame)
        if self.paused:
            return 0
        self.accumulator += frame_dt * self.speed
        steps = int(self.accumulator / self.step)
        self.accumulator -= steps * self.step
        return steps

    @property
    def alpha(self) -> float:
        """Interpolation factor in [0, 1) between the last two simulated states."""
        return min(max(self.accumulator / self.step, 0.0), 1.0)
