"""The event queue of a world: batches of one step, the subscribers, :func:`emit` (see :mod:`popecs.events`)."""
from __future__ import annotations

import weakref
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from popecs.ecs.system import System

#: the events popecs itself raises, or reserves for its plugins: name -> what raises it
GAME_EVENTS: dict[str, str] = {
    "hop": "a hopper started a hop (every hop, in mid-air too)",
    "jump": "a hopper left the ground (the first hop of a flight; each is a hop too)",
    "score": "a player's score went up (once per player and step)",
    "hit": "a player lost health (once per player and step)",
    "bump": "two kinds of body touched: raised by [events.contacts] pairs",
    "pickup": "something was picked up: raised by [events.contacts] pairs or by the rules",
    "fire": "shots were fired (the shooting plugin's total of shots rose; once per step, with the count)",
    "explode": "shots killed something (the shooting plugin's total of kills rose)",
    "game_over": "the player's health reached zero: the game is over",
    "restart": "the game started over (restart after game over)",
}


@dataclass(frozen=True)
class EventBatch:
    """``count`` events ``name`` raised in step ``step``; ``positions`` (count, 2) where they happened, or None."""

    name: str
    count: int
    step: int
    positions: np.ndarray | None = None


#: a subscriber: called at the end of every step with that step's batches in the order raised (often none)
Subscriber = Callable[[list[EventBatch]], object]


class EventQueue:
    """One world's events: the current step's batches, the subscribers, and the totals per name so far."""

    def __init__(self) -> None:
        self._pending: list[EventBatch] = []
        self._subscribers: list[Subscriber] = []
        #: events raised so far, per name (for statistics; never part of the simulation state)
        self.totals: Counter[str] = Counter()
        #: the batches of the last step that ended (what the subscribers got)
        self.last_step: list[EventBatch] = []

    def emit(self, name: str, count: int = 1, positions: Any = None, *, step: int = 0) -> None:
        """Queue ``count`` events ``name`` of step ``step`` (see :func:`emit`)."""
        if not isinstance(name, str) or not name:
            raise ValueError(f"an event name must be a non-empty string, got {name!r}")
        if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
            raise ValueError(f"event {name!r}: count must be a whole number >= 0, got {count!r}")
        count = int(count)
        if count == 0:
            return
        xy = None
        if positions is not None:
            xy = np.array(positions, dtype=np.float64).reshape(-1, 2)
            if len(xy) != count:
                raise ValueError(f"event {name!r}: {len(xy)} positions for {count} events; give one (x, y) each")
            xy.flags.writeable = False
        self._pending.append(EventBatch(name, count, int(step), xy))

    def pending(self) -> tuple[EventBatch, ...]:
        """The batches raised so far in this step, oldest first."""
        return tuple(self._pending)

    def count(self, name: str) -> int:
        """How many events ``name`` were raised so far in this step."""
        return sum(b.count for b in self._pending if b.name == name)  # bounded by the step's batches

    def drain(self) -> list[EventBatch]:
        """Take every pending batch (the queue is empty afterwards); subscribers do not see them."""
        batches, self._pending = self._pending, []
        return batches

    def subscribe(self, fn: Subscriber) -> Subscriber:
        """Call ``fn(batches)`` at the end of every step (``batches`` may be empty); returns ``fn``."""
        if not callable(fn):
            raise TypeError(f"an event subscriber must be callable, got {fn!r}")
        self._subscribers.append(fn)
        return fn

    def unsubscribe(self, fn: Subscriber) -> None:
        """Stop calling ``fn``."""
        self._subscribers = [s for s in self._subscribers if s is not fn]

    def end_step(self) -> list[EventBatch]:
        """Hand this step's batches to the subscribers, add them to the totals, empty the queue; returns them."""
        batches = self.drain()
        self.last_step = batches
        for batch in batches:  # bounded by the step's batches (one per name and emitter)
            self.totals[batch.name] += batch.count
        for fn in self._subscribers:  # bounded by the subscribers (the mixer, a HUD ...)
            fn(batches)
        return batches


_QUEUES: weakref.WeakKeyDictionary[Any, EventQueue] = weakref.WeakKeyDictionary()


def queue_of(world: Any, *, create: bool = False) -> EventQueue | None:
    """The world's event queue; None when it has none (``create=True`` makes one)."""
    found = _QUEUES.get(world)
    if found is None and create:
        found = _QUEUES[world] = EventQueue()
    return found


def emit(world: Any, name: str, count: int = 1, positions: Any = None) -> None:
    """Raise ``count`` events ``name`` in the world's current step, at ``positions`` ((count, 2), optional).

    One call for all of a step's events of one name (10,000 bumps are one
    call and one batch). Without a queue on the world (nothing listens)
    this does nothing.
    """
    found = _QUEUES.get(world)
    if found is not None:
        found.emit(name, count, positions, step=int(world.step_count))


class EventSystem(System):
    """Ends each step's events: runs after every other system and hands the batches to the subscribers."""

    priority = -(10**9)  # after every other system, the game's own (default priority 0) included
    keeps_time = True

    def __init__(self, world: Any, queue: EventQueue) -> None:
        super().__init__(world)
        self.queue = queue

    def process(self, dt: float) -> None:
        self.queue.end_step()


def events_plugin(game: Any) -> EventQueue:
    """Give ``game``'s world an event queue and the system that ends each step's events; returns the queue.

    Calling it again returns the same queue (the system is added once).
    """
    queue = queue_of(game.world, create=True)
    assert queue is not None
    if game.get_system(EventSystem) is None:
        game.add_system(EventSystem(game.world, queue))
    return queue

