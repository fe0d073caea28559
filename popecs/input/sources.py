"""Input sources: where a step's actions come from (glfw keyboard, mouse and gamepad, a script, several at once).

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
from popecs.input.bindings import MOUSE_ACTIONS
from popecs.input.keys import GAMEPAD_AXES, GAMEPAD_BUTTONS, MOUSE_BUTTONS
from popecs.input.state import InputSample, mouse_axes

_GLFW_PRESS = 1  # glfw.PRESS


class InputSource:
    """Base of the sources: subclasses implement :meth:`actions` or override :meth:`sample`."""

    def sample(self, world: Any) -> InputSample:
        """This step's actions (and axes) for ``world``."""
        return InputSample.of(self.actions(world))

    def actions(self, world: Any) -> Iterable[str]:  # pragma: no cover - interface
        """The action names down this step."""
        raise NotImplementedError

    def peek(self, world: Any) -> InputSample:
        """What :meth:`sample` would report now, without using up latched taps or wheel clicks.

        The frame loop's command watcher peeks, so only the fixed step's own
        sample takes a short click or tap (the default is :meth:`sample`).
        """
        return self.sample(world)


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
        found = self._down()
        self._taps.clear()
        return found

    def peek(self, world: Any) -> InputSample:
        """The actions down now or tapped since the last sample, keeping the taps for the next sample."""
        return InputSample.of(self._down())

    def _down(self) -> frozenset[str]:
        get_key, handle = self._get_key, self.handle
        down = {code for code in self._codes if get_key(handle, code) == _GLFW_PRESS}
        down |= self._taps
        return frozenset(a for code in down for a in self._codes[code])


class GlfwMouse(InputSource):
    """The mouse of a glfw window: the cursor's world position, its buttons and its wheel.

    Each sample reports, while a button is held (or was clicked since the
    last sample: clicks are latched like key taps), the action of its name
    (``mouse_left``, ``mouse_right``, ``mouse_middle``) plus the actions the
    bindings give it (``fire = ["SPACE", "mouse_left"]``). The axes are
    ``mouse_x`` / ``mouse_y``, the cursor's world position, converted from
    window pixels with ``camera`` (a :class:`popecs.camera.Camera`; the
    window loop attaches its camera, see :func:`attach_camera`) at sampling
    time, so a recording replays the same at any window size; ``mouse_in``
    (1.0 while the cursor is over the window; no position without a
    camera); and ``mouse_wheel``, the wheel clicks since the last sample
    (+ is up).

    ``window`` is a :class:`popecs.render.context.GlfwWindow` (its
    ``mouse_button_callback`` and ``scroll_callback`` are chained) or a raw
    glfw handle. Tests replace glfw with ``get_cursor_pos(handle) -> (x, y)``,
    ``get_button(handle, code) -> int`` and ``window_size(handle) -> (w, h)``
    and feed events through :meth:`on_button` / :meth:`on_scroll`. With
    ``callbacks=False`` no event is listened to: the buttons are polled (a
    click between two samples may be missed) and the wheel reads 0.
    """

    def __init__(self, window: Any, bindings: Bindings | None = None, *, camera: Any = None,
                 get_cursor_pos: Callable[[Any], tuple[float, float]] | None = None,
                 get_button: Callable[[Any, int], int] | None = None,
                 window_size: Callable[[Any], tuple[int, int]] | None = None, callbacks: bool = True) -> None:
        self.surface = window
        self.handle = getattr(window, "window", window)
        self.bindings = bindings or Bindings.default()
        self.camera = camera
        self._codes = {code: (MOUSE_ACTIONS[code], *self.bindings.mouse_codes().get(code, ()))
                       for code in MOUSE_BUTTONS.values()}
        fakes = (get_cursor_pos, get_button, window_size)
        if None in fakes:
            import glfw
            get_cursor_pos = get_cursor_pos or glfw.get_cursor_pos
            get_button = get_button or glfw.get_mouse_button
            window_size = window_size or glfw.get_window_size
        self._get_cursor_pos: Callable[[Any], tuple[float, float]] = get_cursor_pos  # type: ignore[assignment]
        self._get_button: Callable[[Any, int], int] = get_button  # type: ignore[assignment]
        self._window_size: Callable[[Any], tuple[int, int]] = window_size  # type: ignore[assignment]
        self._clicks: set[int] = set()
        self._wheel = 0.0
        if callbacks:
            self._install_callbacks(real_glfw=all(f is None for f in fakes))

    def _install_callbacks(self, *, real_glfw: bool) -> None:
        surface = self.surface
        if hasattr(surface, "mouse_button_callback") and hasattr(surface, "scroll_callback"):
            button_before, scroll_before = surface.mouse_button_callback, surface.scroll_callback

            def on_button(button: int, action: int, mods: int) -> None:
                self.on_button(button, action)
                if button_before is not None:
                    button_before(button, action, mods)

            def on_scroll(dx: float, dy: float) -> None:
                self.on_scroll(dx, dy)
                if scroll_before is not None:
                    scroll_before(dx, dy)
            surface.mouse_button_callback, surface.scroll_callback = on_button, on_scroll
        elif real_glfw:
            import glfw
            glfw.set_mouse_button_callback(self.handle, lambda w, button, action, mods: self.on_button(button, action))
            glfw.set_scroll_callback(self.handle, lambda w, dx, dy: self.on_scroll(dx, dy))

    def on_button(self, button: int, action: int) -> None:
        """A mouse button event (glfw codes): a press is latched until the next sample."""
        if action == _GLFW_PRESS and button in self._codes:
            self._clicks.add(button)

    def on_scroll(self, dx: float, dy: float) -> None:
        """A scroll event: ``dy`` wheel clicks (+ up) are added up until the next sample."""
        if math.isfinite(dy):
            self._wheel += float(dy)

    def position(self) -> tuple[float, float] | None:
        """The cursor's world position now, or None when it is off the window (or no camera is attached)."""
        x, y = (float(c) for c in self._get_cursor_pos(self.handle))
        w, h = (int(c) for c in self._window_size(self.handle))
        if self.camera is None or not (0.0 <= x < w and 0.0 <= y < h):
            return None
        vw, vh = self.camera.viewport  # framebuffer pixels (HiDPI: more than the window's)
        if vw <= 0 or vh <= 0:  # a minimised window draws nothing: nothing is under the cursor
            return None
        world = self.camera.screen_to_world((x * vw / w, y * vh / h))
        wx, wy = float(world[0]), float(world[1])
        return (wx, wy) if math.isfinite(wx) and math.isfinite(wy) else None

    def _read(self, consume: bool) -> InputSample:
        get_button, handle = self._get_button, self.handle
        down = {code for code in self._codes if get_button(handle, code) == _GLFW_PRESS} | self._clicks
        wheel = self._wheel
        if consume:
            self._clicks.clear()
            self._wheel = 0.0
        where = self.position()
        axes = mouse_axes(where[0], where[1], wheel) if where is not None else mouse_axes(wheel=wheel)
        return InputSample.of((a for code in down for a in self._codes[code]), axes)

    def sample(self, world: Any) -> InputSample:
        """The buttons held or clicked, the cursor's world position and the wheel clicks since the last sample."""
        return self._read(consume=True)

    def peek(self, world: Any) -> InputSample:
        """As :meth:`sample`, but the clicks and wheel clicks stay for the next sample."""
        return self._read(consume=False)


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
        return self._merge([source.sample(world) for source in self.sources])

    def peek(self, world: Any) -> InputSample:
        """As :meth:`sample`, from every source's :meth:`~InputSource.peek` (nothing latched is used up)."""
        return self._merge([getattr(source, "peek", source.sample)(world) for source in self.sources])

    @staticmethod
    def _merge(samples: Iterable[InputSample]) -> InputSample:
        actions: set[str] = set()
        axes: dict[str, float] = {}
        for s in samples:
            actions |= s.actions
            for name, value in s.axes:
                if abs(value) > abs(axes.get(name, 0.0)):
                    axes[name] = value
        return InputSample.of(actions, axes)

    def take_presses(self) -> list[str]:
        """Every source's press events since the last call (the sources that report events), in order."""
        return [a for source in self.sources for a in getattr(source, "take_presses", list)()]


def glfw_controls(window: Any, bindings: Bindings | None = None, *, joystick_id: int = 0,
                  dead_zone: float = 0.25, latch_taps: bool = True, mouse: bool = True,
                  camera: Any = None) -> CombinedSource:
    """The usual live controls: the window's keyboard, its mouse and gamepad ``joystick_id``, one set of bindings.

    The mouse reports world positions once a camera is attached (``camera``
    here, or :func:`attach_camera` later, as the window loop does);
    ``latch_taps`` also latches its clicks and counts its wheel.
    """
    bindings = bindings or Bindings.default()
    sources: list[InputSource] = [GlfwKeyboard(window, bindings, latch_taps=latch_taps),
                                  GlfwGamepad(joystick_id, bindings, dead_zone=dead_zone)]
    if mouse:
        sources.append(GlfwMouse(window, bindings, camera=camera, callbacks=latch_taps))
    return CombinedSource(*sources)


def attach_camera(source: Any, camera: Any) -> int:
    """Give every :class:`GlfwMouse` inside ``source`` the camera that converts its pixels; returns how many.

    Looks through combined sources (``.sources``) and wrappers such as a
    :class:`~popecs.input.recording.Recorder` (``.source``).
    """
    found, todo, seen = 0, [source], set()
    while todo:  # bounded by the sources (a handful of wrappers)
        s = todo.pop()
        if s is None or id(s) in seen:
            continue
        seen.add(id(s))
        if isinstance(s, GlfwMouse):
            s.camera = camera
            found += 1
        todo.extend(getattr(s, "sources", ()))
        todo.append(getattr(s, "source", None))
    return found
