"""Shared set-ups for the Spacewar tests: a game with chosen bodies in chosen places."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from games.spacewar import CONFIG
from popecs.config.game import ConfiguredGame
from popecs.input.sources import ScriptedInput


def bare_game(events: list[tuple[int, str, int]] | None = None, *, config: Any = CONFIG,
              fn: Any = None) -> ConfiguredGame:
    """The game with its first wave removed (the ship alone at the start), input from ``events`` (steps)."""
    source = ScriptedInput(events or [], unit="step", fn=fn)
    game = ConfiguredGame(config, input_source=source)
    world = game.world
    world.delete_many_later([int(e) for e in world.columns.entity[game.prefab_rows("asteroid")]])
    world.flush()
    return game


def place(game: ConfiguredGame, prefab: str, position: tuple[float, float], velocity=(0.0, 0.0), **columns) -> int:
    """One ``prefab`` body at ``position`` now; ``columns`` are per-row values (radius, max_speed ...)."""
    cols = {k: np.array([v]) for k, v in columns.items()}
    ids = game.prefabs.spawn_many(prefab, [position], [velocity], later=False, columns=cols or None)
    return int(ids[0])


def ship(game: ConfiguredGame, position=(0.0, 0.0), heading=0.0) -> int:
    """Put the ship at ``position``, still, facing ``heading``."""
    player = game.player
    assert player is not None
    body = game.world.body(player)
    body.position, body.velocity = position, (0.0, 0.0)
    cols = game.world.columns
    row = game.world.row_of(player)
    cols.prev_pos[row] = position
    cols.heading[row] = cols.prev_heading[row] = heading
    return player


def radii(game: ConfiguredGame, prefab: str = "asteroid") -> list[float]:
    """The radii of the live ``prefab`` bodies, sorted."""
    return sorted(float(r) for r in game.world.columns.radius[game.prefab_rows(prefab)])


RIGHT = 0.0
UP = math.pi / 2
