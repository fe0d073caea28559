"""Gymnasium environments for every configured popecs game (``pip install "popecs[rl]"``).

``popecs.envs.make("ballworld")`` (a gallery name, a world.toml path or a
GameConfig, plus ``[env]`` keys to override) is a :class:`PopEnv`;
importing this package registers ``popecs/NAME-v0`` for every game of the
gallery, so ``gymnasium.make("popecs/Ballworld-v0")`` works after
``import popecs.envs`` (or in one call: ``gymnasium.make("popecs.envs:popecs/Ballworld-v0")``).
What an env observes, presses and is rewarded for is the game's ``[env]``
table; the bulk functions behind it are in :mod:`popecs.envs.spec`.
"""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from popecs.config.loader import GameConfig
    from popecs.envs.env import PopEnv
    from popecs.envs.vector import PopVectorEnv

#: the namespace of the registered ids
NAMESPACE = "popecs"
#: the version suffix of the registered ids
VERSION = 0


def env_id(game_name: str) -> str:
    """The registered id of a gallery game: ``popecs/Ballworld-v0`` for ``ballworld``."""
    return f"{NAMESPACE}/{game_name.capitalize()}-v{VERSION}"


def make(game: str | Path | GameConfig = "ballworld", **options: Any) -> PopEnv:
    """The Gymnasium environment of ``game`` (see :class:`popecs.envs.env.PopEnv` for the options)."""
    from popecs.envs.env import PopEnv
    return PopEnv(game, **options)


def make_vec(game: str | Path | GameConfig = "ballworld", num_envs: int = 1, **options: Any) -> PopVectorEnv:
    """A Gymnasium VectorEnv of ``num_envs`` worlds of ``game`` in one set of columns (see popecs.envs.vector)."""
    from popecs.envs.vector import PopVectorEnv
    return PopVectorEnv(game, num_envs, **options)


def register_envs() -> list[str]:
    """Register ``popecs/NAME-v0`` for every game of the gallery with a configuration; returns the ids.

    Runs on ``import popecs.envs``; running it again re-registers nothing.
    """
    import gymnasium

    from popecs.gallery import discover

    ids = []
    for info in discover():
        if info.config is None:
            continue
        eid = env_id(info.name)
        if eid not in gymnasium.registry:
            gymnasium.register(id=eid, entry_point="popecs.envs.env:PopEnv", kwargs={"game": info.name},
                               vector_entry_point="popecs.envs.vector:PopVectorEnv")
        ids.append(eid)
    return ids


#: the ids registered on import
ENV_IDS = register_envs()

__all__ = ["ENV_IDS", "NAMESPACE", "VERSION", "env_id", "make", "make_vec", "register_envs"]
