"""Actions and their bindings: which keys and gamepad buttons mean "left", "hop", "pause" ...

Games and listeners speak in *actions*; only the sources know about keys.
A key list may name mouse buttons too (``fire = ["SPACE", "mouse_left"]``).
:data:`DEFAULT_KEYS` and :data:`DEFAULT_BUTTONS` are Pop's controls (arrows
and WASD, space/up to hop, P pause, Enter restart, F11 fullscreen, F12
screenshot, +/- and Insert/Delete zoom, Esc quit). A game's configuration
overrides them per action with :meth:`Bindings.from_config`::

    {"left": ["LEFT", "A"], "hop": ["SPACE"], "gamepad": {"hop": ["A", "B"]}}

An unknown action, key or button name raises :class:`BindingError`, which
names the configuration file, the offending entry and the known names.
"""
from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from typing import Any
from collections.abc import Iterable, Mapping

from popecs.input.keys import (GAMEPAD_BUTTONS, KEY_CODES, MOUSE_BUTTONS, STICK_DIRECTIONS, canonical_button,
                               canonical_key, canonical_mouse)

#: movement actions the listeners read
MOVE_ACTIONS = ("left", "right", "up", "down", "hop", "fire")
#: actions the game loop handles itself (once per rendered frame; see popecs.input.commands)
COMMAND_ACTIONS = ("pause", "restart", "fullscreen", "screenshot", "zoom_in", "zoom_out", "quit", "mute")
#: the mouse buttons, always reported as these actions while held (and bindable to keys: ``mouse_left = ["Z"]``)
MOUSE_ACTIONS = ("mouse_left", "mouse_right", "mouse_middle")
#: every action popecs knows by default; games may add their own (``extra_actions``)
ACTIONS = MOVE_ACTIONS + COMMAND_ACTIONS + MOUSE_ACTIONS

DEFAULT_KEYS: dict[str, tuple[str, ...]] = {
    "left": ("LEFT", "A"),
    "right": ("RIGHT", "D"),
    "up": ("UP", "W"),
    "down": ("DOWN", "S"),
    "hop": ("SPACE", "UP", "W"),
    "fire": ("LEFT_CONTROL", "F"),
    "pause": ("P",),
    "restart": ("ENTER", "KP_ENTER"),
    "fullscreen": ("F11",),
    "screenshot": ("F12",),
    "zoom_in": ("EQUAL", "KP_ADD", "INSERT"),
    "zoom_out": ("MINUS", "KP_SUBTRACT", "DELETE"),
    "quit": ("ESCAPE",),
    "mute": ("M",),
}

DEFAULT_BUTTONS: dict[str, tuple[str, ...]] = {
    "left": ("DPAD_LEFT", "LEFT_STICK_LEFT"),
    "right": ("DPAD_RIGHT", "LEFT_STICK_RIGHT"),
    "up": ("DPAD_UP", "LEFT_STICK_UP"),
    "down": ("DPAD_DOWN", "LEFT_STICK_DOWN"),
    "hop": ("A",),
    "fire": ("X", "RIGHT_BUMPER"),
    "pause": ("START",),
    "restart": ("BACK",),
}


class BindingError(ValueError):
    """A controls configuration names an action, key or button that does not exist."""


def _suggest(name: str, known: Iterable[str]) -> str:
    close = difflib.get_close_matches(str(name).upper(), [k.upper() for k in known], n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


@dataclass
class Bindings:
    """Action -> key names and action -> gamepad button names (canonical, upper case).

    ``actions`` is every action name these bindings may use. A key may serve
    several actions (UP is both "up" and "hop" by default).
    """

    keys: dict[str, tuple[str, ...]] = field(default_factory=lambda: dict(DEFAULT_KEYS))
    buttons: dict[str, tuple[str, ...]] = field(default_factory=lambda: dict(DEFAULT_BUTTONS))
    actions: tuple[str, ...] = ACTIONS

    @classmethod
    def default(cls) -> Bindings:
        """Pop's default controls."""
        return cls()

    @classmethod
    def from_config(cls, mapping: Mapping[str, Any] | None, source_name: str = "<config>", *,
                    base: Bindings | None = None, extra_actions: Iterable[str] = ()) -> Bindings:
        """Bindings from a configuration table: ``{action: [key names]}`` plus an optional ``"gamepad"`` table.

        Each listed action replaces that action's bindings in ``base`` (the
        defaults unless given); an empty list unbinds it. Key names are
        case-insensitive and may use aliases (ESC, RETURN, +, -).
        ``source_name`` (the configuration file) is named in every error.
        """
        base = base or cls.default()
        actions = tuple(dict.fromkeys((*base.actions, *extra_actions)))
        keys = dict(base.keys)
        buttons = dict(base.buttons)
        if mapping is None:
            mapping = {}
        if not isinstance(mapping, Mapping):
            raise BindingError(f"{source_name}: controls must be a table of action = [key names], "
                               f"got {type(mapping).__name__}")
        for action, names in mapping.items():
            if action == "gamepad":
                if not isinstance(names, Mapping):
                    raise BindingError(f"{source_name}: controls.gamepad must be a table of action = [button names], "
                                       f"got {type(names).__name__}")
                for pad_action, pad_names in names.items():
                    cls._check_action(pad_action, actions, source_name, "controls.gamepad")
                    buttons[pad_action] = cls._names(pad_names, pad_action, source_name, gamepad=True)
                continue
            cls._check_action(action, actions, source_name, "controls")
            keys[action] = cls._names(names, action, source_name, gamepad=False)
        return cls(keys=keys, buttons=buttons, actions=actions)

    @staticmethod
    def _check_action(action: Any, actions: tuple[str, ...], source_name: str, table: str) -> None:
        if action not in actions:
            raise BindingError(f"{source_name}: {table} names unknown action {action!r}{_suggest(action, actions)}; "
                               f"known actions: {', '.join(actions)}")

    @staticmethod
    def _names(names: Any, action: str, source_name: str, *, gamepad: bool) -> tuple[str, ...]:
        if isinstance(names, str):
            names = [names]
        if not isinstance(names, (list, tuple)):
            raise BindingError(f"{source_name}: action {action!r} must list key names, got {names!r}")
        known = (*GAMEPAD_BUTTONS, *STICK_DIRECTIONS) if gamepad else (*KEY_CODES, *MOUSE_BUTTONS)
        what = "gamepad button" if gamepad else "key"
        out = []
        for name in names:
            canon = canonical_button(name) if gamepad else (canonical_key(name) or canonical_mouse(name))
            if canon is None:
                raise BindingError(f"{source_name}: action {action!r} binds unknown {what} {name!r}"
                                   f"{_suggest(name, known)}; known {what}s: {', '.join(known)}")
            out.append(canon)
        return tuple(dict.fromkeys(out))

    def key_codes(self) -> dict[int, tuple[str, ...]]:
        """GLFW key code -> the actions it triggers (mouse buttons are in :meth:`mouse_codes`)."""
        return self._codes(KEY_CODES)

    def mouse_codes(self) -> dict[int, tuple[str, ...]]:
        """GLFW mouse button code -> the bound actions it triggers (besides its own ``mouse_*`` action)."""
        return self._codes(MOUSE_BUTTONS)

    def _codes(self, table: Mapping[str, int]) -> dict[int, tuple[str, ...]]:
        out: dict[int, list[str]] = {}
        for action, names in self.keys.items():
            for name in names:
                if name in table:
                    out.setdefault(table[name], []).append(action)
        return {code: tuple(acts) for code, acts in out.items()}

    def actions_for_keys(self, key_names: Iterable[str]) -> frozenset[str]:
        """The actions down when exactly these keys (canonical names) are down."""
        down = set(key_names)
        return frozenset(a for a, names in self.keys.items() if down.intersection(names))

    def actions_for_buttons(self, button_names: Iterable[str]) -> frozenset[str]:
        """The actions down when these gamepad buttons / stick directions are down."""
        down = set(button_names)
        return frozenset(a for a, names in self.buttons.items() if down.intersection(names))
