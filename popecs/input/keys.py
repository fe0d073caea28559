"""Key, mouse button and gamepad control names, with their GLFW codes, so bindings never need the glfw library.

The codes are GLFW's (``glfw3.h``): a binding names ``"LEFT"`` or ``"A"``
and :data:`KEY_CODES` turns the name into ``glfw.KEY_LEFT`` / ``glfw.KEY_A``
for the keyboard source. Gamepad names follow GLFW's standard gamepad
mapping (``GLFW_GAMEPAD_BUTTON_*`` / ``GLFW_GAMEPAD_AXIS_*``).
"""
from __future__ import annotations

_NAMED_KEYS = {
    "SPACE": 32, "APOSTROPHE": 39, "COMMA": 44, "MINUS": 45, "PERIOD": 46, "SLASH": 47,
    "SEMICOLON": 59, "EQUAL": 61, "LEFT_BRACKET": 91, "BACKSLASH": 92, "RIGHT_BRACKET": 93,
    "GRAVE_ACCENT": 96, "WORLD_1": 161, "WORLD_2": 162,
    "ESCAPE": 256, "ENTER": 257, "TAB": 258, "BACKSPACE": 259, "INSERT": 260, "DELETE": 261,
    "RIGHT": 262, "LEFT": 263, "DOWN": 264, "UP": 265, "PAGE_UP": 266, "PAGE_DOWN": 267,
    "HOME": 268, "END": 269, "CAPS_LOCK": 280, "SCROLL_LOCK": 281, "NUM_LOCK": 282,
    "PRINT_SCREEN": 283, "PAUSE": 284,
    "KP_DECIMAL": 330, "KP_DIVIDE": 331, "KP_MULTIPLY": 332, "KP_SUBTRACT": 333, "KP_ADD": 334,
    "KP_ENTER": 335, "KP_EQUAL": 336,
    "LEFT_SHIFT": 340, "LEFT_CONTROL": 341, "LEFT_ALT": 342, "LEFT_SUPER": 343,
    "RIGHT_SHIFT": 344, "RIGHT_CONTROL": 345, "RIGHT_ALT": 346, "RIGHT_SUPER": 347, "MENU": 348,
}

#: key name -> GLFW key code (letters, digits, F1-F25, keypad, named keys)
KEY_CODES: dict[str, int] = {
    **{chr(c): c for c in range(ord("A"), ord("Z") + 1)},
    **{str(d): 48 + d for d in range(10)},
    **{f"F{n}": 289 + n for n in range(1, 26)},
    **{f"KP_{d}": 320 + d for d in range(10)},
    **_NAMED_KEYS,
}

#: other spellings accepted in configurations -> the canonical key name
KEY_ALIASES: dict[str, str] = {
    "ESC": "ESCAPE", "RETURN": "ENTER", "PLUS": "EQUAL", "+": "EQUAL", "=": "EQUAL", "-": "MINUS",
    "INS": "INSERT", "DEL": "DELETE", "SPACEBAR": "SPACE", " ": "SPACE",
    "ARROW_LEFT": "LEFT", "ARROW_RIGHT": "RIGHT", "ARROW_UP": "UP", "ARROW_DOWN": "DOWN",
    "KP_PLUS": "KP_ADD", "KP_MINUS": "KP_SUBTRACT",
}

#: GLFW standard-mapping gamepad button name -> index in ``GLFWgamepadstate.buttons``
GAMEPAD_BUTTONS: dict[str, int] = {
    "A": 0, "B": 1, "X": 2, "Y": 3, "LEFT_BUMPER": 4, "RIGHT_BUMPER": 5, "BACK": 6, "START": 7,
    "GUIDE": 8, "LEFT_THUMB": 9, "RIGHT_THUMB": 10,
    "DPAD_UP": 11, "DPAD_RIGHT": 12, "DPAD_DOWN": 13, "DPAD_LEFT": 14,
}

#: GLFW standard-mapping gamepad axis name -> index in ``GLFWgamepadstate.axes``
#: (sticks in [-1, 1] with +y pointing *down*; triggers in [-1, 1], -1 released)
GAMEPAD_AXES: dict[str, int] = {
    "LEFT_X": 0, "LEFT_Y": 1, "RIGHT_X": 2, "RIGHT_Y": 3, "LEFT_TRIGGER": 4, "RIGHT_TRIGGER": 5,
}

#: mouse button name -> GLFW mouse button code (``glfw.MOUSE_BUTTON_LEFT`` ...). A key binding may name them
#: (``fire = ["SPACE", "mouse_left"]``); the mouse also reports each held button as the action of its
#: lower-case name (``mouse_left``), whatever the bindings say
MOUSE_BUTTONS: dict[str, int] = {"MOUSE_LEFT": 0, "MOUSE_RIGHT": 1, "MOUSE_MIDDLE": 2}

#: pseudo-buttons a gamepad binding may name: the left stick pushed past the dead zone
STICK_DIRECTIONS = ("LEFT_STICK_LEFT", "LEFT_STICK_RIGHT", "LEFT_STICK_UP", "LEFT_STICK_DOWN")


def canonical_key(name: str) -> str | None:
    """The canonical key name for ``name`` (any case, aliases allowed), or None if unknown."""
    if not isinstance(name, str):
        return None
    key = name if name in KEY_ALIASES else name.strip().upper().replace(" ", "_").replace("-", "_") or name
    key = KEY_ALIASES.get(key, key)
    return key if key in KEY_CODES else None


def canonical_button(name: str) -> str | None:
    """The canonical gamepad button (or stick direction) name for ``name``, or None if unknown."""
    if not isinstance(name, str):
        return None
    key = name.strip().upper().replace(" ", "_").replace("-", "_")
    return key if key in GAMEPAD_BUTTONS or key in STICK_DIRECTIONS else None


def canonical_mouse(name: str) -> str | None:
    """The canonical mouse button name (``MOUSE_LEFT`` ...) for ``name`` (any case), or None if unknown."""
    if not isinstance(name, str):
        return None
    key = name.strip().upper().replace(" ", "_").replace("-", "_")
    return key if key in MOUSE_BUTTONS else None
