"""The game loop: fixed-step clock, the Game runner, the per-system profiler."""
from popecs.loop.clock import FixedStepClock
from popecs.loop.game import Game
from popecs.loop.profiler import SystemProfiler

__all__ = ["FixedStepClock", "Game", "SystemProfiler"]
