"""Input and listeners: actions from keyboard, gamepad, scripts and recordings, turned into motion.

A game wires a keyboard and a hopper player like this::

    from popecs.input import Bindings, Hopper, glfw_controls, input_plugin
    player = world.spawn(Player(), Hopper(walk_speed=6), body={...})
    bindings = Bindings.from_config(cfg.get("controls"), "game.toml")
    input_plugin(game, glfw_controls(window, bindings))   # keyboard + gamepad

An autopilot is a source too: ``ScriptedInput.autopilot(lambda world, step: {"right"})``.
The mouse is input like the keys: its buttons are the actions ``mouse_left``,
``mouse_right``, ``mouse_middle`` (bindable: ``fire = ["SPACE", "mouse_left"]``),
its world position ``InputState.mouse`` (axes ``mouse_x``, ``mouse_y``,
``mouse_in``) and its wheel the axis ``mouse_wheel``.

Inputs are sampled once per fixed step into ``world.resources["input"]``
(:class:`InputState`), so a :class:`Recorder` file replays
(:class:`ReplaySource`, :func:`replay`) to the same state digest.
"""
from popecs.input.bindings import (ACTIONS, COMMAND_ACTIONS, DEFAULT_BUTTONS, DEFAULT_KEYS, MOUSE_ACTIONS,
                                   MOVE_ACTIONS, BindingError, Bindings)
from popecs.input.commands import CommandWatcher
from popecs.input.cursor import Cursor
from popecs.input.keys import GAMEPAD_AXES, GAMEPAD_BUTTONS, KEY_CODES, MOUSE_BUTTONS
from popecs.input.listeners import LISTENER_TYPES, Arrow, Hopper, ListenerSystem, Scooter, listener_from_config
from popecs.input.plugin import input_plugin, replay
from popecs.input.recording import Recorder, ReplayError, ReplaySource
from popecs.input.sources import (CombinedSource, GlfwGamepad, GlfwKeyboard, GlfwMouse, InputSource, ScriptedInput,
                                  attach_camera, glfw_controls)
from popecs.input.state import InputSample, InputState, mouse_axes
from popecs.input.system import InputSystem
from popecs.input.vehicles import Car, Spaceship

__all__ = [
    "ACTIONS", "Arrow", "BindingError", "Bindings", "COMMAND_ACTIONS", "Car", "CombinedSource", "CommandWatcher",
    "Cursor", "DEFAULT_BUTTONS", "DEFAULT_KEYS", "GAMEPAD_AXES", "GAMEPAD_BUTTONS", "GlfwGamepad", "GlfwKeyboard",
    "GlfwMouse", "Hopper", "InputSample", "InputSource", "InputState", "InputSystem", "KEY_CODES", "LISTENER_TYPES",
    "ListenerSystem", "MOUSE_ACTIONS", "MOUSE_BUTTONS", "MOVE_ACTIONS", "Recorder", "ReplayError", "ReplaySource",
    "Scooter", "ScriptedInput", "Spaceship", "attach_camera", "glfw_controls", "input_plugin",
    "listener_from_config", "mouse_axes", "replay",
]
