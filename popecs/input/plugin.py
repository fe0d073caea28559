"""Wiring: add input sampling (and optionally recording) plus the listeners to a Game in one call."""
from __future__ import annotations

from pathlib import Path
from typing import Any

from popecs.input.listeners import ListenerSystem
from popecs.input.recording import Recorder, ReplaySource
from popecs.input.system import InputSystem


def input_plugin(game: Any, source: Any = None, *, record: str | None = None, game_version: str = "1",
                 listeners: bool = True, listener_types: tuple[type, ...] | None = None) -> InputSystem:
    """Add an :class:`InputSystem` reading ``source`` and a :class:`ListenerSystem` to ``game``.

    With ``record="<game name>"`` the source is wrapped in a
    :class:`Recorder` (``input_system.source``; call its ``save(path)`` at
    the end) whose header carries the game's step and the world's seed.
    Returns the InputSystem; swap ``.source`` to change controls (keyboard
    <-> autopilot) at any time.
    """
    if record is not None:
        source = Recorder(source, game=record, game_version=game_version, dt=game.dt, seed=game.world.seed)
    system: InputSystem = game.add_system(InputSystem(game.world, source))
    if listeners:
        game.add_system(ListenerSystem(game.world, listener_types))
    return system


def replay(game: Any, path: str | Path, *, game_name: str, game_version: str | None = None) -> ReplaySource:
    """Load a recording checked against this game's name, version, step and seed, and make it the input.

    Adds the input and listener systems when the game has none yet. Run
    ``game.run_steps(source.steps)`` to reproduce the recorded session.
    """
    source = ReplaySource.load(path, game=game_name, game_version=game_version, dt=game.dt, seed=game.world.seed)
    system = game.get_system(InputSystem)
    if system is None:
        input_plugin(game, source)
    else:
        system.source = source
    return source
