"""Frame-level commands (pause, quit, fullscreen, screenshot, zoom ...), seen even while the simulation is paused.

Movement is sampled inside the fixed step; but a paused game runs no
steps, so "pause" again could never be seen there. The frame loop asks a
:class:`CommandWatcher` once per rendered frame instead, and it calls the
handler of each command action that went down since the previous frame.
"""
from __future__ import annotations

from collections import Counter
from typing import Any
from collections.abc import Callable, Iterable, Mapping

from popecs.input.bindings import COMMAND_ACTIONS


class CommandWatcher:
    """Calls ``handlers[action]()`` once per press of a command action, polled once per frame.

    ``source`` is any input source (usually the same keyboard the game
    uses); ``actions`` limits which actions count as commands.
    """

    def __init__(self, source: Any, handlers: Mapping[str, Callable[[], Any]] | None = None, *,
                 actions: Iterable[str] = COMMAND_ACTIONS) -> None:
        self.source = source
        self.handlers = dict(handlers or {})
        self.actions = frozenset(actions)
        self._down: frozenset[str] = frozenset()

    def poll(self, world: Any) -> list[str]:
        """Run and return (sorted) the command actions pressed since the last poll, once per press.

        A source that reports its press events (``take_presses()``, the glfw
        keyboard) has every press counted, so pressing "+" five times in one
        slow frame zooms five times; for the others (a gamepad) an action that
        went down since the last poll counts once.
        """
        peek = getattr(self.source, "peek", None)  # a peek leaves latched taps and clicks to the fixed step
        sample = peek(world) if peek is not None else self.source.sample(world)
        down = frozenset(sample.actions) & self.actions
        counts = Counter(a for a in getattr(self.source, "take_presses", list)() if a in self.actions)
        for action in down - self._down:
            counts[action] = max(counts[action], 1)
        self._down = down
        pressed = sorted(counts.elements())
        for action in pressed:
            handler = self.handlers.get(action)
            if handler is not None:
                handler()
        return pressed
