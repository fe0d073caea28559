"""Ballworld test helpers: games built from the real configuration, with scripted inputs."""
from games.ballworld import CONFIG
from games.ballworld.rules import Ball
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.input import ScriptedInput


def make_game(actions=None, seed=None, **rule_overrides):
    """Ballworld from its world.toml; ``actions(world, step) -> set`` drives the player."""
    cfg = load_config(CONFIG)
    cfg.rules.update(rule_overrides)
    source = ScriptedInput.autopilot(actions) if actions is not None else None
    return ConfiguredGame(cfg, seed=seed, input_source=source)


def balls(game):
    """The live balls' entity ids, sorted."""
    return sorted(e for e, _ in game.world.query(Ball))


def clear_balls(game):
    """Remove every ball now and stop the spawner, for a scene set up by hand."""
    for e in balls(game):
        game.world.delete(e)
    game.config.spawners["balls"]["rate"] = 0.0
