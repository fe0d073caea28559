"""Building Worms scenarios: a game with only the player, then exactly the bodies a test places."""
from __future__ import annotations

from typing import Any

import numpy as np

from games.worms import CONFIG
from games.worms.rules import Bubble, Face, Segment
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.input import InputSample, ScriptedInput, mouse_axes
from popecs.physics.targets import TARGET_COLUMN, link_chain


def bare_game(*, still_worms: bool = True, fire_at: Any = None, fire_steps: Any = (0,),
              player_at: tuple[float, float] = (-18.0, -10.0)) -> ConfiguredGame:
    """Worms with no worms, faces or bubbles (and none coming); the player at ``player_at``.

    ``still_worms``: leaders do not seek or wander (a test's worm stays put).
    ``fire_at``: the world point the mouse aims at while fire is held, on the steps in ``fire_steps``.
    """
    config = load_config(CONFIG)
    config.rules["worm_floor"] = 0
    config.spawners["faces"]["start_count"] = 0
    config.spawners["faces"]["rate"] = 0.0
    config.spawn = [e for e in config.spawn if e["prefab"] != "segment"]
    if still_worms:
        config.forces["worm_lead"]["intensity"] = 0.0
        config.rules["wander"] = 0.0
    source = None
    if fire_at is not None:
        x, y = fire_at

        def aim(world: Any, step: int) -> InputSample:
            if step in fire_steps:
                return InputSample.of({"fire"}, mouse_axes(x, y))
            return InputSample.of(set(), mouse_axes())
        source = ScriptedInput.autopilot(aim)
    game = ConfiguredGame(config, seed=1, input_source=source)
    body = game.world.body(game.player)
    body.position = player_at
    game.world.columns.prev_pos[body.row] = player_at
    return game


def place_worm(game: ConfiguredGame, start: tuple[float, float], count: int,
               step: tuple[float, float] = (0.9, 0.0)) -> list[int]:
    """A worm of ``count`` segments from ``start`` (its leader) along ``step``; returns its ids, leader first."""
    positions = np.asarray(start) + np.arange(count)[:, None] * np.asarray(step)
    ids = [int(i) for i in game.prefabs.spawn_many("segment", positions, later=False)]
    link_chain(game.world, ids)
    return ids


def target_of(game: ConfiguredGame, entity: int) -> int:
    """The chain target (the segment it follows) of ``entity``, -1 for a leader."""
    return int(game.world.columns.column(TARGET_COLUMN)[game.world.row_of(entity)])


def alive(game: ConfiguredGame, entity: int) -> bool:
    """Whether ``entity`` exists."""
    return bool(game.world.exists(entity))


__all__ = ["Bubble", "Face", "Segment", "alive", "bare_game", "place_worm", "target_of"]
