"""Checking a configuration's ``[env]`` table: how the game looks as a Gymnasium environment.

The table's schema is :data:`popecs.config.model.ENV`; this module adds the
checks a schema can't say (prefab and action names, reward weights), so a
bad table stops at load time with one ConfigError naming the file and key.
What needs a built game (the reward's status fields, the actions a listener
reads) is checked when an environment is made (:mod:`popecs.envs.spec`).
"""
from __future__ import annotations

import difflib
import math
from typing import TYPE_CHECKING, Any

from popecs.config import model as m
from popecs.config.errors import ConfigError
from popecs.config.schema import check_table

if TYPE_CHECKING:
    from popecs.config.loader import GameConfig

#: the most actions a discrete action space combines (2**10 = 1024 actions)
MAX_DISCRETE_ACTIONS = 10


def _unknown(name: str, known: list[str] | tuple[str, ...], what: str) -> str:
    close = difflib.get_close_matches(name, list(known), n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    return f"unknown {what} {name!r}{hint}; known: {', '.join(known) or '(none)'}"


def check_env_table(raw: Any, cfg: GameConfig, where: str = "env") -> dict[str, Any]:
    """The checked ``[env]`` table (defaults filled in), or a ConfigError naming ``cfg.file`` and the key."""
    file = cfg.file
    env = check_table(raw, m.ENV, file, where)
    for key, allowed in (("player", m.ENV_PLAYER_FEATURES), ("bodies", m.ENV_BODY_FEATURES)):
        for name in env[key]:
            if name not in allowed:
                raise ConfigError(file, f"{where}.{key}", f"unknown feature {name!r}; expected any of: "
                                  f"{', '.join(allowed)}")
    for name in env["kinds"]:
        if name not in cfg.prefabs:
            raise ConfigError(file, f"{where}.kinds", _unknown(name, list(cfg.prefabs), "prefab"))
    if len(set(env["kinds"])) != len(env["kinds"]):
        raise ConfigError(file, f"{where}.kinds", f"names a prefab twice: {env['kinds']!r}")
    for name in env["actions"]:
        if name not in cfg.actions:
            raise ConfigError(file, f"{where}.actions", _unknown(name, cfg.actions, "action"))
    if len(set(env["actions"])) != len(env["actions"]):
        raise ConfigError(file, f"{where}.actions", f"names an action twice: {env['actions']!r}")
    if env["action_space"] == "discrete" and len(env["actions"]) > MAX_DISCRETE_ACTIONS:
        raise ConfigError(file, f"{where}.actions", f"{len(env['actions'])} actions make 2**{len(env['actions'])} "
                          f"discrete actions; expected at most {MAX_DISCRETE_ACTIONS} (or action_space = "
                          "\"multibinary\")")
    for key, weight in env["reward"].items():
        if isinstance(weight, bool) or not isinstance(weight, int | float) or not math.isfinite(weight):
            raise ConfigError(file, f"{where}.reward.{key}", f"must be a finite number (the weight of the "
                              f"{key!r} field's change), got {weight!r}")
    for key in ("pixels", "render_size"):
        if any(float(v) != int(v) for v in env[key]):
            raise ConfigError(file, f"{where}.{key}", f"must be whole pixels [width, height], got {env[key]!r}")
        env[key] = [int(v) for v in env[key]]
    env["reward"] = {str(k): float(v) for k, v in env["reward"].items()}
    return env
