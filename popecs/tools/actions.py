"""The cursor tools, their actions and default keys (1 to 5), and the bindings that know them.

The tool keys are ordinary actions: sampled once per fixed step, recorded
and replayed like every other key, and bindable in a world.toml
(``[input.bindings] tool_zap = ["Z"]``). The mouse buttons and cursor come
from :mod:`popecs.input` (actions ``mouse_left`` ..., axes ``mouse_x``,
``mouse_y``, ``mouse_in``).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from popecs.input.bindings import Bindings

#: the tools, in key order (Pop's pick, drag, pin, zap and replicate cursors)
TOOLS: tuple[str, ...] = ("pick", "drag", "pin", "zap", "replicate")

#: what each tool does with a left click on a critter (the README and the panel say the same)
TOOL_DOC: dict[str, str] = {
    "pick": "select it and show its components (a click on empty space clears the selection)",
    "drag": "hold the button to carry it to the cursor; letting go throws it with the cursor's speed",
    "pin": "fix it in place (gravity, forces and collisions no longer move it); click again to unpin",
    "zap": "delete it (never the player)",
    "replicate": "add a copy of it beside it (never of the player)",
}

#: the one-line hint the HUD shows for the active tool
TOOL_HINT: dict[str, str] = {
    "pick": "click a critter to see its components",
    "drag": "hold the button to carry it, let go to throw",
    "pin": "click to pin it in place, again to free it",
    "zap": "click to delete it",
    "replicate": "click to add a copy beside it",
}

#: the action that chooses each tool
TOOL_ACTIONS: dict[str, str] = {tool: f"tool_{tool}" for tool in TOOLS}

#: default keys of the tool actions: the digits 1 to 5
TOOL_KEYS: dict[str, tuple[str, ...]] = {action: (str(i),) for i, action in enumerate(TOOL_ACTIONS.values(), 1)}

#: the mouse actions and axes the tools read (made by popecs.input's mouse source)
CLICK = "mouse_left"
MOUSE_X, MOUSE_Y, MOUSE_IN = "mouse_x", "mouse_y", "mouse_in"


def with_tool_actions(bindings: Bindings | None = None) -> Bindings:
    """``bindings`` (default: Pop's) plus the tool actions, each on its default key unless already bound.

    Used as the base of a game's ``[input.bindings]``, so a configuration
    may rebind or unbind a tool key like any other.
    """
    import dataclasses

    from popecs.input.bindings import Bindings

    base = bindings if bindings is not None else Bindings.default()
    keys = dict(base.keys)
    for action, default in TOOL_KEYS.items():
        keys.setdefault(action, default)
    actions = tuple(dict.fromkeys((*base.actions, *TOOL_ACTIONS.values())))
    return dataclasses.replace(base, keys=keys, buttons=dict(base.buttons), actions=actions)  # other fields kept
