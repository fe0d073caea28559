"""Game: a World plus its systems, advanced at a fixed step in Pop's order of concerns."""
from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from typing import TypeVar

from popecs.ecs.system import System
from popecs.ecs.world import World
from popecs.loop.clock import FixedStepClock
from popecs.loop.profiler import SystemProfiler
from popecs.physics.systems import physics_systems

#: the type of system :meth:`Game.add_system` was given (and returns)
SystemT = TypeVar("SystemT", bound=System)


class Game:
    """Runs a world's systems at a fixed step; drawing asks it for an interpolation factor.

    ``step()`` advances exactly one fixed step; ``advance(frame_dt)`` feeds
    the clock with a frame's real time and runs the steps due. Systems run
    highest priority first; each one's time goes to ``profiler``.
    ``game_over`` freezes the simulation (Pop sets dt = 0) until restart.
    """

    def __init__(self, world: World, systems: Iterable[System] | None = None, *,
                 step: float = 1.0 / 120.0, max_frame: float = 0.25, with_physics: bool = True) -> None:
        self.world = world
        self.clock = FixedStepClock(step=step, max_frame=max_frame)
        self.profiler = SystemProfiler()
        self.systems: list[System] = []
        self.on_step: list[Callable[[Game], None]] = []
        if with_physics:
            for system in physics_systems(world):
                self.add_system(system)
        for system in systems or ():
            self.add_system(system)

    # -- systems --------------------------------------------------------------
    def add_system(self, system: SystemT, priority: int | None = None) -> SystemT:
        """Add a system (at its class priority unless ``priority`` is given); returns it."""
        if priority is not None:
            system.priority = priority
        if any(type(s) is type(system) and s.name == system.name for s in self.systems):
            raise ValueError(f"a system named {system.name!r} of type {type(system).__name__} is already added")
        self.systems.append(system)
        self.systems.sort(key=lambda s: -s.priority)  # stable: equal priorities keep insertion order
        return system

    def get_system(self, system_type: type[System]) -> System | None:
        """The first added system of ``system_type``, or None."""
        return next((s for s in self.systems if isinstance(s, system_type)), None)

    def remove_system(self, system_type: type[System]) -> None:
        """Remove every system of ``system_type``."""
        self.systems = [s for s in self.systems if not isinstance(s, system_type)]

    # -- game flow (kept in the world, so save files and digests carry it) ------
    @property
    def game_over(self) -> bool:
        """Whether the game is over: the simulation stands still (Pop sets dt = 0) until restart."""
        return bool(self.world.resources.get("game_over", False))

    @game_over.setter
    def game_over(self, value: bool) -> None:
        self.world.resources["game_over"] = bool(value)

    # -- time -----------------------------------------------------------------
    @property
    def dt(self) -> float:
        """The fixed step in seconds."""
        return self.clock.step

    @property
    def paused(self) -> bool:
        """Whether the simulation is paused."""
        return self.clock.paused

    @paused.setter
    def paused(self, value: bool) -> None:
        self.clock.paused = bool(value)

    def step(self) -> None:
        """Advance the simulation by exactly one fixed step.

        While the game is over, systems get dt = 0, except those that keep
        time (``System.keeps_time``: animation, so a death plays out). If a
        system raises, the step is still closed (deferred requests applied,
        clock advanced) before the error goes on, so the world stays consistent.
        """
        world = self.world
        world.activate()
        step = self.clock.step
        dt = 0.0 if self.game_over else step
        record = self.profiler.record
        try:
            for system in self.systems:  # bounded by the systems (a dozen)
                t0 = time.perf_counter()
                system.process(step if system.keeps_time else dt)
                record(system.name, (time.perf_counter() - t0) * 1000.0)
        except Exception:
            world.flush()
            raise
        finally:
            world.time += dt
            world.step_count += 1
        for callback in self.on_step:  # bounded by the callbacks registered (a game's few hooks)
            callback(self)

    def run_steps(self, count: int) -> None:
        """Advance ``count`` fixed steps (headless runs and tests)."""
        for _ in range(int(count)):
            self.step()

    def advance(self, frame_dt: float) -> float:
        """Feed one frame's real time; runs the due steps and returns the interpolation alpha."""
        for _ in range(self.clock.steps_for(frame_dt)):
            self.step()
        return self.clock.alpha
