"""Scripted, human-like Ballworld players, for balancing and for tests.

Each policy is a callable ``policy(world, step) -> set[str]`` of held
actions, the same contract as the autopilot, so it drives the game through
:meth:`popecs.input.ScriptedInput.autopilot` and the engine's own
InputState (nothing is poked into the world). A policy owns a seeded
``numpy`` generator for its human randomness, so a (policy, seed, game
seed) triple always plays the same game. Build a fresh policy per game:
they keep a little memory (when the next tap is due, when the key goes up).

- :class:`Idle`: stands still and never presses anything.
- :class:`RhythmTapper`: holds Right and taps Up every 0.4-0.6 s, blind.
- :class:`ReactiveHuman`: holds Right, sees the nearest incoming ball and
  taps Up when it is about to arrive, after a ~0.2 s reaction delay.
- :class:`ChainHopper`: the abuser: holds Right and re-taps Up every
  0.42 s, holding each tap for the whole hop, to chain hops into flight.
"""
from __future__ import annotations

from typing import Any
from collections.abc import Callable

import numpy as np

from popecs.ecs.components import Player

#: what a policy looks like to the engine
PolicyFn = Callable[[Any, int], set[str]]


def _span(pair: tuple[float, float]) -> tuple[float, float]:
    """A (low, high) pair of floats for ``Generator.uniform``."""
    low, high = pair
    return float(low), float(high)


class Idle:
    """Stands still at the start: the grace period's customer."""

    name = "idle"

    def __init__(self, seed: int = 0) -> None:
        self.seed = seed

    def __call__(self, world: Any, step: int) -> set[str]:
        return set()


class _Tapper:
    """Shared machinery: hold Right, press Up for a tap length, no press before the next tap is allowed."""

    def __init__(self, seed: int = 0, tap: tuple[float, float] = (0.08, 0.15), walk: bool = True) -> None:
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        self.tap = _span(tap)
        self.walk = walk
        self.release_at = -1.0  # the Up key is held until this time

    def _press(self, now: float) -> None:
        self.release_at = now + float(self.rng.uniform(*self.tap))

    def _actions(self, now: float) -> set[str]:
        actions = {"right"} if self.walk else set()
        if now < self.release_at:
            actions.add("hop")
        return actions


class RhythmTapper(_Tapper):
    """Walks right and taps Up every ``interval`` s (uniformly random), each tap ``tap`` s long, without looking."""

    name = "rhythm tapper"

    def __init__(self, seed: int = 0, interval: tuple[float, float] = (0.4, 0.6),
                 tap: tuple[float, float] = (0.08, 0.15)) -> None:
        super().__init__(seed, tap)
        self.interval = _span(interval)
        self.next_tap = float(self.rng.uniform(*self.interval))

    def __call__(self, world: Any, step: int) -> set[str]:
        now = float(world.time)
        if now >= self.next_tap:
            self._press(now)
            self.next_tap = now + float(self.rng.uniform(*self.interval))
        return self._actions(now)


class ReactiveHuman(_Tapper):
    """Walks right and taps Up when the nearest incoming ball is about to arrive, as a person would.

    The player looks at the balls ahead (within ``sight``), guesses the time
    until the nearest one touches (x gap over closing speed, no bounce
    physics) and decides to tap when that guess falls to its aim (``aim`` s,
    random per decision) plus its ``reaction`` delay (0.2 s +- ``jitter``);
    the Up key then goes down ``reaction`` s later, for ``tap`` s. Taps are
    at least ``interval[0]`` s apart (people don't tap faster than that).
    """

    name = "reactive human"

    def __init__(self, seed: int = 0, reaction: float = 0.2, jitter: float = 0.05,
                 aim: tuple[float, float] = (0.25, 0.45), tap: tuple[float, float] = (0.08, 0.15),
                 interval: tuple[float, float] = (0.4, 0.6), sight: float = 12.0) -> None:
        super().__init__(seed, tap)
        self.reaction, self.jitter, self.aim = reaction, jitter, _span(aim)
        self.interval, self.sight = _span(interval), sight
        self.press_at = -1.0  # a decided tap, waiting out the reaction delay
        self.next_allowed = 0.0
        self.this_aim = float(self.rng.uniform(*self.aim))

    def time_to_contact(self, world: Any) -> float:
        """The player's guess of the seconds until the nearest ball ahead touches it (inf: none coming)."""
        player = world.first(Player)
        if player is None:
            return float("inf")
        cols = world.columns
        row = world.row_of(player)
        px, pvx, pr = float(cols.pos[row, 0]), float(cols.vel[row, 0]), float(cols.radius[row])
        gap = cols.pos[:, 0] - px - cols.radius - pr
        closing = pvx - cols.vel[:, 0]
        ahead = (cols.entity != player) & ~cols.fixed & (gap > -pr) & (gap < self.sight) & (closing > 0.1)
        if not ahead.any():
            return float("inf")
        return float(np.min(np.maximum(gap[ahead], 0.0) / closing[ahead]))

    def __call__(self, world: Any, step: int) -> set[str]:
        now = float(world.time)
        if (self.press_at < 0 and now >= self.next_allowed
                and self.time_to_contact(world) <= self.this_aim + self.reaction):
            delay = self.reaction + float(self.rng.uniform(-self.jitter, self.jitter))
            self.press_at = now + max(0.0, delay)
        if self.press_at >= 0 and now >= self.press_at:
            self._press(now)
            self.press_at = -1.0
            self.next_allowed = now + float(self.rng.uniform(*self.interval))
            self.this_aim = float(self.rng.uniform(*self.aim))
        return self._actions(now)


class ChainHopper(_Tapper):
    """The abuser: holds Right and re-taps Up every ``period`` s, each tap held ``hold`` s, to chain hops."""

    name = "chain hopper"

    def __init__(self, seed: int = 0, period: float = 0.42, hold: float = 0.3) -> None:
        super().__init__(seed, (hold, hold))
        self.period = period
        self.next_tap = 0.0

    def __call__(self, world: Any, step: int) -> set[str]:
        now = float(world.time)
        if now >= self.next_tap - 1e-9:
            self._press(now)
            self.next_tap = now + self.period
        return self._actions(now)


#: name -> policy class, for the balance script and tests
POLICIES: dict[str, type] = {cls.name: cls for cls in (Idle, RhythmTapper, ReactiveHuman, ChainHopper)}
