"""Real key presses (xdotool) paced by the simulation's steps, not by the clock.

A window test that sleeps a fixed time between key events asserts how fast
the machine is: on a busy machine fewer steps run in that time (frames are
clamped to ``max_frame``), so the player walks less. :class:`StepKeyScript`
instead wraps the input source the game samples once per fixed step (the
real glfw keyboard) and runs a script written as a generator: it sends key
events with xdotool, then yields a condition, and the script goes on only
once the game has *seen* enough, e.g. ``yield keys.seen("right", 240)``
waits until the keyboard has reported Right down for 240 steps. Whatever
the frame rate, the game then saw the same number of steps of each key.

A stalled script (a key that never arrives) gives up after ``max_steps``
steps, which is a count of simulation work too, and says where it stalled.
"""
from __future__ import annotations

import subprocess
import time
from collections import Counter
from typing import Any
from collections.abc import Callable, Generator, Iterator

Condition = Callable[[], bool]
Script = Callable[["StepKeyScript"], Generator[Condition, None, None]]


class StepKeyScript:
    """An input source that passes ``source``'s samples through while it drives a key script with xdotool.

    ``script(keys)`` is a generator function: it calls :meth:`down` /
    :meth:`up` and yields conditions (:meth:`seen`, :meth:`released`,
    :meth:`steps`, or any ``() -> bool``). ``on_done`` runs once when the
    script ends or stalls (e.g. close the window). ``observe(world, actions)``
    runs every step after sampling.
    """

    def __init__(self, source: Any, script: Script, *, on_done: Callable[[], None] | None = None,
                 observe: Callable[[Any, frozenset], None] | None = None, max_steps: int = 6000) -> None:
        self.source = source
        self.on_done = on_done
        self.observe = observe
        self.max_steps = int(max_steps)
        self.counts: Counter[str] = Counter()   # steps each action was seen down
        self.actions: frozenset = frozenset()   # this step's actions
        self.steps_run = 0
        self.done = False
        self.stalled: str | None = None
        self.stage = "start"
        self._held: set[str] = set()
        self._script: Iterator[Condition] = script(self)
        self._waiting: Condition | None = None

    # -- what scripts call ---------------------------------------------------
    def down(self, key: str) -> None:
        """Press and hold ``key`` (an X keysym name: Right, Up, Escape ...)."""
        self._xdotool("keydown", key)
        self._held.add(key)

    def up(self, key: str) -> None:
        """Release ``key``."""
        self._xdotool("keyup", key)
        self._held.discard(key)

    def seen(self, action: str, steps: int) -> Condition:
        """Wait until ``action`` has been down for ``steps`` steps in all (counted from the start)."""
        self.stage = f"waiting for {action!r} to be seen for {steps} steps"
        return lambda: self.counts[action] >= steps

    def released(self, action: str) -> Condition:
        """Wait for a step in which ``action`` is not down."""
        self.stage = f"waiting for {action!r} to be released"
        return lambda: action not in self.actions

    def steps(self, count: int) -> Condition:
        """Wait ``count`` more steps."""
        until = self.steps_run + int(count)
        self.stage = f"waiting {count} steps"
        return lambda: self.steps_run >= until

    def release_all(self) -> None:
        """Release every key the script still holds (call it when the test ends, whatever happened)."""
        for key in sorted(self._held):
            self._xdotool("keyup", key)
        self._held.clear()

    # -- the input source ----------------------------------------------------
    def sample(self, world: Any) -> Any:
        """The wrapped source's sample for this step; the script moves on as far as what was seen allows."""
        s = self.source.sample(world)
        self.actions = frozenset(s.actions)
        self.counts.update(self.actions)
        self.steps_run += 1
        if self.observe is not None:
            self.observe(world, self.actions)
        if not self.done:
            self._advance()
        return s

    def _advance(self) -> None:
        while self._waiting is None or self._waiting():
            try:
                self._waiting = next(self._script)
            except StopIteration:
                self._finish()
                return
        if self.steps_run >= self.max_steps:
            self.stalled = (f"the key script stalled after {self.steps_run} steps, {self.stage} "
                            f"(seen: {dict(self.counts)})")
            self._finish()

    def _finish(self) -> None:
        self.done = True
        self.release_all()
        if self.on_done is not None:
            self.on_done()

    @staticmethod
    def _xdotool(*args: str) -> None:
        xdotool(*args)


def xdotool(*args: str) -> str:
    """Run ``xdotool ARGS`` and return what it printed; RuntimeError (with its stderr) when it fails.

    The timeout is a hang guard only (xdotool returns at once); scripts take their pace from the steps.
    """
    result = subprocess.run(["xdotool", *args], capture_output=True, text=True, timeout=120)
    if result.returncode != 0:
        raise RuntimeError(f"xdotool {' '.join(args)} failed: {result.stderr.strip()}")
    return result.stdout.strip()


def focus_window(title: str, attempts: int = 20) -> None:
    """Wait for the window named ``title`` to be mapped and give it the keyboard focus (fails the test otherwise).

    ``--onlyvisible`` waits for a viewable window: focusing one that exists but is not mapped yet fails
    with BadMatch (seen on a busy machine). A window that is unmapped again between the search and the
    focus is tried again, ``attempts`` times at most (a count, not a time limit).
    """
    for _ in range(attempts):
        found = subprocess.run(["xdotool", "search", "--sync", "--onlyvisible", "--name", title,
                                "windowfocus", "--sync"], capture_output=True, text=True, timeout=120)
        if found.returncode == 0:
            return
        time.sleep(0.1)  # let the window manager-less server finish mapping; not a speed bound
    raise AssertionError(f"xdotool could not find and focus the window {title!r}: {found.stderr}")
