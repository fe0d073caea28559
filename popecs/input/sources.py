"""Input sources: where a step's actions come from (glfw keyboard, glfw gamepad, a script, several at once).

A source is asked once per fixed step, by the InputSystem, for an
:class:`~popecs.input.state.InputSample` (``source.sample(world)``). The
glfw sources read device state through an injectable function
(``get_key`` / ``get_state``), so tests drive them with fake keys and a
fake joystick. :class:`ScriptedInput` plays a list of timed actions or asks
a function of the world each step (the autopilot hook).
"""
from __future__ import annotations

import math
from typing import Any
from collections.abc import Callable, Iterable, Sequence

from popecs.input.bindings import Bindings
from popecs.input.keys import GAMEPAD_AXES, GAMEPAD_BUTTONS
from popecs.input.state import InputSample

_GLFW_PRESS = 1  # glfw.PRESS


class InputSource:
    """Base of the sources: subclasses implement :meth:`actions` or override :meth:`sample`."""

    def sample(self, world: Any) -> InputSample:
        """This step's actions (and axes) for ``world``."""
        return InputSample.of(self.actions(world))

    def actions(self, world: Any) -> Iterable[str]:  # pragma: no cover - interface
        """The action names down this step."""
        raise NotImplementedError


class GlfwKeyboard(InputSource):
    """The keyboard of a glfw window, through the bindings' key -> action table.

    By default it polls ``glfw.get_key`` for every bound key at each sample.
    With ``latch_taps=True`` it also listens to key callbacks and reports a
    key pressed and released between two samples as down for one sample, so
    a very short tap is never lost. ``window`` is a
    :class:`popecs.render.context.GlfwWindow` or a raw glfw window handle;
    ``get_key(window, code) -> int`` replaces ``glfw.get_key`` in tests.
    """

    def __init__(self, window: Any, bindings: Bindings | None = None, *,
                 get_key: Callable[[Any, int], int] | None = None, latch_taps: bool = False) -> None:
        self.surface = window
        self.handle = getattr(window, "window", window)
        self.bindings = bindings or Bindings.default()
        self._codes = self.bindings.key_codes()
        if get_key is None:
            import glfw
            get_key = glfw.get_key
        self._get_key = get_key
        self._taps: set[int] = set()
        self._presses: list[int] = []  # every press event since take_presses(), in order (commands count each)
        if latch_taps:
            self._install_callback()

    def _install_callback(self) -> None:
        surface = self.surface
        if hasattr(surface, "key_callback"):  # a GlfwWindow: chain whatever callback it had
            previous = surface.key_callback

            def on_key(key: int, scancode: int, action: int, mods: int) -> None:
                self.on_key(key, action)
                if previous is not None:
                    previous(key, scancode, action, mods)
            surface.key_callback = on_key
        else:
            import glfw
            glfw.set_key_callback(self.handle, lambda w, key, sc, action, mods: self.on_key(key, action))

    def on_key(self, key: int, action: int) -> None:
        """A key event (glfw codes): presses are latched until the next sample."""
        if action == _GLFW_PRESS and key in self._codes:
            self._taps.add(key)
            if len(self._presses) < 1024:  # bounded: nobody drains a keyboard that is never polled for commands
                self._presses.append(key)

    def take_presses(self) -> list[str]:
        """The actions of every key press event since the last call, in order (two taps of one key: twice).

        Frame-level commands (zoom, pause ...) use this, so a press is never
        lost to a slow frame or to the fixed step's own sample of the keys.
        """
        presses, self._presses = self._presses, []
        return [a for code in presses for a in self._codes[code]]

    def actions(self, world: Any) -> frozenset[str]:
        """The actions whose keys are down now or were tapped since the last sample."""
        get_key, handle = self._get_key, self.handle
        down = {code for code in self._codes if get_key(handle, code) == _GLFW_PRESS}
        down |= self._taps
        self._taps.clear()
        return frozenset(a for code in down for a in self._codes[code])


class GlfwGamepad(InputSource):
    """A joystick through glfw's standard gamepad mapping (Xbox layout).

    Buttons map to actions through ``bindings.buttons``; the left stick,
    past ``dead_zone``, counts as the LEFT_STICK_* pseudo-buttons (so by
    default it walks like the d-pad) and is reported as the axes ``move_x``
    and ``move_y`` (+y up, dead zone removed, rescaled to [-1, 1]).
    ``get_state(jid)`` replaces ``glfw.get_gamepad_state`` in tests: it
    returns None (no gamepad) or an object with ``buttons`` (15) and ``axes`` (6).
    """

    def __init__(self, joystick_id: int = 0, bindings: Bindings | None = None, *, dead_zone: float = 0.25,
                 get_state: Callable[[int], Any] | None = None, report_axes: bool = True) -> None:
        if not 0.0 <= float(dead_zone) < 1.0:
            raise ValueError(f"GlfwGamepad dead_zone must be in [0, 1), got {dead_zone!r}")
        self.joystick_id = int(joystick_id)
        self.bindings = bindings or Bindings.default()
        self.dead_zone = float(dead_zone)
        self.report_axes = report_axes
        if get_state is None:
            import glfw
            get_state = glfw.get_gamepad_state
        self._get_state = get_state

    def _stick(self, axes: Sequence[float]) -> tuple[float, float]:
        """The left stick (x, y with +y up) after the radial dead zone, rescaled to [-1, 1]."""
        x = float(axes[GAMEPAD_AXES["LEFT_X"]])
        y = -float(axes[GAMEPAD_AXES["LEFT_Y"]])
        mag = math.hypot(x, y)
        if mag <= self.dead_zone:
            return 0.0, 0.0
        scale = min(1.0, (mag - self.dead_zone) / (1.0 - self.dead_zone)) / mag
        return x * scale, y * scale

    def sample(self, world: Any) -> InputSample:
        """The gamepad's bound actions and left-stick axes now (nothing when no gamepad is connected)."""
        state = self._get_state(self.joystick_id)
        if state is None:  # unplugged or not a gamepad
            return InputSample()
        names = {name for name, i in GAMEPAD_BUTTONS.items() if state.buttons[i]}
        sx, sy = self._stick(state.axes)
        # a direction counts when the stick leans that way (within ~68 degrees of it: diagonals give two)
        for name, along, across in (("LEFT_STICK_LEFT", -sx, sy), ("LEFT_STICK_RIGHT", sx, sy),
                                    ("LEFT_STICK_UP", sy, sx), ("LEFT_STICK_DOWN", -sy, sx)):
            if along > 0 and along >= 0.4 * abs(across):
                names.add(name)
        axes = {"move_x": sx, "move_y": sy} if self.report_axes else None
        return InputSample.of(self.bindings.actions_for_buttons(names), axes)


Event = tuple[float, str, float]


class ScriptedInput(InputSource):
    """Actions from a script: timed events, or a function of the world (an autopilot).

    ``events`` are ``(start, action, duration)``: with ``unit="step"`` the
    action is down for the steps ``start <= world.step_count < start +
    duration``; with ``unit="time"`` while ``start <= world.time < start +
    duration`` (seconds). ``fn(world, step)`` returns the actions down (any
    iterable, or an InputSample for axes too); its actions join the events'.
    A source only reads the world: an autopilot that wants randomness keeps
    its own RNG, since drawing on ``world.rng`` would change the simulation
    and a replay (which does not run the autopilot) would differ.
    """

    _EPS = 1e-9

    def __init__(self, events: Iterable[Event] = (), *, unit: str = "step",
                 fn: Callable[[Any, int], Any] | None = None) -> None:
        if unit not in ("step", "time"):
            raise ValueError(f"ScriptedInput unit must be 'step' or 'time', got {unit!r}")
        self.unit = unit
        self.fn = fn
        self.events: list[Event] = []
        for i, event in enumerate(events):
            try:
                start, action, duration = event
                start, duration = float(start), float(duration)
            except (TypeError, ValueError):
                raise ValueError(f"ScriptedInput event {i} must be (start, action, duration), got {event!r}") from None
            if not isinstance(action, str) or not action:
                raise ValueError(f"ScriptedInput event {i}: action must be a non-empty name, got {action!r}")
            if not (math.isfinite(start) and start >= 0 and math.isfinite(duration) and duration > 0):
                raise ValueError(f"ScriptedInput event {i} ({action!r}): start must be >= 0 and duration > 0, "
                                 f"got start {start!r}, duration {duration!r}")
            self.events.append((start, action, duration))

    @classmethod
    def steps(cls, events: Iterable[Event]) -> ScriptedInput:
        """Events timed in simulation steps."""
        return cls(events, unit="step")

    @classmethod
    def timed(cls, events: Iterable[Event]) -> ScriptedInput:
        """Events timed in simulation seconds."""
        return cls(events, unit="time")

    @classmethod
    def autopilot(cls, fn: Callable[[Any, int], Any]) -> ScriptedInput:
        """A source that asks ``fn(world, step)`` for the actions each step."""
        return cls(fn=fn)

    def sample(self, world: Any) -> InputSample:
        """The scripted events' actions due at the world's current step or time, plus the autopilot's."""
        step = int(world.step_count)
        if self.unit == "step":
            now, eps = float(step), 0.0
        else:
            now, eps = float(world.time), self._EPS
        actions = {a for start, a, dur in self.events if start - eps <= now < start + dur - eps}
        axes = None
        if self.fn is not None:
            out = self.fn(world, step)
            if isinstance(out, InputSample):
                actions |= out.actions
                axes = dict(out.axes)
            elif out is not None:
                actions |= set(out)
        return InputSample.of(actions, axes)


class CombinedSource(InputSource):
    """Several sources at once (keyboard + gamepad): actions are their union, each axis the strongest value."""

    def __init__(self, *sources: InputSource) -> None:
        if not sources:
            raise ValueError("CombinedSource needs at least one source")
        self.sources = list(sources)

    def sample(self, world: Any) -> InputSample:
        """Every source's actions together, and for each axis the value of largest magnitude."""
        actions: set[str] = set()
        axes: dict[str, float] = {}
        for source in self.sources:
            s = source.sample(world)
            actions |= s.actions
            for name, value in s.axes:
                if abs(value) > abs(axes.get(name, 0.0)):
                    axes[name] = value
        return InputSample.of(actions, axes)

    def take_presses(self) -> list[str]:
        """Every source's press events since the last call (the sources that report events), in order."""
        return [a for source in self.sources for a in getattr(source, "take_presses", list)()]


def glfw_controls(window: Any, bindings: Bindings | None = None, *, joystick_id: int = 0,
                  dead_zone: float = 0.25, latch_taps: bool = True) -> CombinedSource:
    """The usual live controls: the window's keyboard plus gamepad ``joystick_id``, one set of bindings."""
    bindings = bindings or Bindings.default()
    return CombinedSource(GlfwKeyboard(window, bindings, latch_taps=latch_taps),
                          GlfwGamepad(joystick_id, bindings, dead_zone=dead_zone))
