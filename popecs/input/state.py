"""InputState: which actions are down, since when, and this step's pressed/released edges.

The state is sampled once per fixed simulation step (by
:class:`popecs.input.system.InputSystem`) and is plain data kept in
``world.resources["input"]``, so it is part of save files and of
:func:`popecs.ecs.persist.state_digest`: the same inputs give the same
digest, and a loaded game resumes with the same keys held. Times are
simulation time (``world.time``), which is what Pop's key-hold times
measure.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any
from collections.abc import Iterable, Mapping

#: the key of the input state in ``world.resources``
RESOURCE = "input"

#: the axes the mouse reports: the cursor's world position, 1.0 while it is over the window, wheel clicks this
#: step (+ is up). The position is in world units (converted with the camera when sampled), so a recording
#: replays the same whatever the window's size.
MOUSE_X, MOUSE_Y, MOUSE_IN, MOUSE_WHEEL = "mouse_x", "mouse_y", "mouse_in", "mouse_wheel"


def mouse_axes(x: float | None = None, y: float | None = None, wheel: float = 0.0) -> dict[str, float]:
    """The axes of a mouse at world ``(x, y)`` (None: not over the window) with ``wheel`` clicks this step.

    For scripts and tests: ``InputSample.of({"mouse_left"}, mouse_axes(3.0, 2.0))``
    is the left button held with the cursor at (3, 2).
    """
    axes = {MOUSE_WHEEL: float(wheel)}
    if x is not None and y is not None:
        axes.update({MOUSE_X: float(x), MOUSE_Y: float(y), MOUSE_IN: 1.0})
    return axes


@dataclass(frozen=True)
class InputSample:
    """What a source reports for one step: the actions down and analog axes (name -> value)."""

    actions: frozenset[str] = frozenset()
    axes: tuple[tuple[str, float], ...] = ()

    @classmethod
    def of(cls, actions: Iterable[str] = (), axes: Mapping[str, float] | None = None) -> InputSample:
        """A sample from any iterable of action names and an optional axes mapping (zeros dropped)."""
        clean = tuple(sorted((str(k), float(v)) for k, v in (axes or {}).items() if v))
        for name, value in clean:
            if not math.isfinite(value):
                raise ValueError(f"input axis {name!r} must be finite, got {value!r}")
        return cls(frozenset(str(a) for a in actions), clean)


def _fresh() -> dict[str, Any]:
    return {"time": 0.0, "down": {}, "pressed": [], "released": [], "last_hold": {}, "axes": {}}


class InputState:
    """A view over the plain input data of one world (see the module docstring).

    ``from popecs.input import InputState``; in a rule or a System,
    ``InputState.of(world)`` is this step's input: ``is_down("left")``,
    ``pressed("dash")`` (went down this step), ``released(...)``,
    ``held_for(...)``; ``mouse`` is the cursor's world position (or None)
    and its buttons are the actions ``mouse_left``, ``mouse_right``,
    ``mouse_middle``. Action names are popecs' (``left``, ``right``, ``up``,
    ``down``, ``hop``, ``fire``, ``pause``, ``restart``, ...) plus a game's own
    (``[input] actions = ["dash"]``).

    ``down`` maps each held action to the simulation time it was pressed;
    ``pressed`` / ``released`` are the actions whose state changed at the
    latest sample; ``last_hold`` keeps how long each action was held when it
    was last released.
    """

    __slots__ = ("data",)

    def __init__(self, data: dict[str, Any] | None = None) -> None:
        self.data = data if data is not None else _fresh()
        for key, value in _fresh().items():
            self.data.setdefault(key, value)

    @classmethod
    def of(cls, world: Any) -> InputState:
        """The input state stored in ``world.resources`` (created empty on first use)."""
        data = world.resources.get(RESOURCE)
        if not isinstance(data, dict):
            data = world.resources[RESOURCE] = _fresh()
        return cls(data)

    # -- sampling -------------------------------------------------------------
    def update(self, sample: InputSample, now: float) -> None:
        """Take this step's sample at simulation time ``now``: work out edges and hold times."""
        data = self.data
        down: dict[str, float] = data["down"]
        current = sample.actions
        pressed = sorted(current.difference(down))
        released = sorted(set(down).difference(current))
        for action in released:  # bounded by the actions (a few keys change per step)
            data["last_hold"][action] = now - down.pop(action)
        for action in pressed:
            down[action] = float(now)
        data["pressed"], data["released"] = pressed, released
        data["time"] = float(now)
        data["axes"] = dict(sample.axes)

    # -- queries --------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulation time of the latest sample."""
        return float(self.data["time"])

    @property
    def down_actions(self) -> frozenset[str]:
        """Every action held now."""
        return frozenset(self.data["down"])

    def is_down(self, action: str) -> bool:
        """Whether ``action`` is held."""
        return action in self.data["down"]

    def any_down(self, actions: Iterable[str]) -> bool:
        """Whether any of ``actions`` is held."""
        down = self.data["down"]
        return any(a in down for a in actions)

    def pressed(self, action: str) -> bool:
        """Whether ``action`` went down at the latest sample."""
        return action in self.data["pressed"]

    def released(self, action: str) -> bool:
        """Whether ``action`` went up at the latest sample."""
        return action in self.data["released"]

    def since(self, action: str) -> float | None:
        """Simulation time ``action`` was pressed, or None when it is up."""
        t = self.data["down"].get(action)
        return None if t is None else float(t)

    def held_for(self, action: str) -> float:
        """How long ``action`` has been held (0 on the step it was pressed, and when up)."""
        t = self.data["down"].get(action)
        return 0.0 if t is None else self.time - float(t)

    def last_hold(self, action: str) -> float:
        """How long ``action`` was held the last time it was released (0 if never)."""
        return float(self.data["last_hold"].get(action, 0.0))

    def axis(self, name: str) -> float:
        """An analog axis value (0 when the source reports none)."""
        return float(self.data["axes"].get(name, 0.0))

    @property
    def mouse(self) -> tuple[float, float] | None:
        """The cursor's world position (axes ``mouse_x``, ``mouse_y``), or None when it is not over the window.

        Mouse buttons are actions (``is_down("mouse_left")``,
        ``pressed("mouse_right")``); the wheel is :attr:`wheel`.
        """
        if not self.axis(MOUSE_IN):
            return None
        return self.axis(MOUSE_X), self.axis(MOUSE_Y)

    @property
    def wheel(self) -> float:
        """Mouse wheel clicks at the latest sample (+ is up, away from the user; axis ``mouse_wheel``)."""
        return self.axis(MOUSE_WHEEL)

    def __repr__(self) -> str:
        return f"InputState(t={self.time:g}, down={sorted(self.data['down'])}, pressed={self.data['pressed']})"
