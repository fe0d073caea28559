"""Baselines to measure a trained agent against: random actions, the game's own autopilot, and an evaluator.

A policy here is a function ``act(observation) -> action`` for one
:class:`~popecs.envs.env.PopEnv`; a trained Stable-Baselines3 model is
``lambda obs: model.predict(obs, deterministic=True)[0]``. :func:`evaluate`
plays whole episodes from fixed seeds, so two policies are compared on the
same worlds.
"""
from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from popecs.envs.env import PopEnv

Policy = Callable[[np.ndarray], Any]


def random_policy(env: PopEnv, seed: int = 0) -> Policy:
    """Uniformly random actions from the env's action space (seeded: the same seed plays the same)."""
    space = env.action_space
    space.seed(seed)
    return lambda obs: space.sample()


def find_autopilot(env: PopEnv) -> Callable[[Any, int], Any] | None:
    """The game's autopilot ``fn(world, step)`` (``games.NAME.autopilot.autopilot``), or None when it has none."""
    from popecs.gallery import discover

    name = env.config.game["name"]
    for info in discover():  # bounded by the installed games (a handful)
        if info.name == name and info.config is not None and info.config.resolve() == env.config.path:
            try:
                module = importlib.import_module(f"{info.module}.autopilot")
            except ImportError:
                return None
            fn = getattr(module, "autopilot", None)
            return fn if callable(fn) else None
    return None


def autopilot_policy(env: PopEnv) -> Policy:
    """The game's autopilot, asked at each env step, its keys turned into the env action (ValueError without one).

    It decides once per env step (every ``frame_skip`` simulation steps),
    as the agent does; keys it presses that the env has no action for are dropped.
    """
    fn = find_autopilot(env)
    if fn is None:
        raise ValueError(f"game {env.config.game['name']!r} has no autopilot (games.NAME.autopilot.autopilot)")

    def act(obs: np.ndarray) -> Any:
        world = env.game.world
        out = fn(world, world.step_count)
        return env.action_for(getattr(out, "actions", out) or ())
    return act


@dataclass(frozen=True)
class Evaluation:
    """What :func:`evaluate` measured over its episodes (means, and how many ended in game over)."""

    episodes: int
    mean_return: float
    mean_score: float
    mean_frames: float
    game_overs: int

    def row(self) -> dict[str, float]:
        """As a dict (for a table)."""
        return {"episodes": self.episodes, "mean_return": round(self.mean_return, 3),
                "mean_score": round(self.mean_score, 3), "mean_frames": round(self.mean_frames, 1),
                "game_overs": self.game_overs}


def evaluate(env: PopEnv, act: Policy, episodes: int = 5, seed: int = 1000) -> Evaluation:
    """Play ``episodes`` episodes with ``act`` from world seeds ``seed``, ``seed + 1`` ...; returns the means.

    Each episode runs to game over or the env's ``max_frames``; the score is
    the game's ``score`` status field at the end.
    """
    returns, scores, frames, overs = [], [], [], 0
    for i in range(int(episodes)):  # bounded by episodes
        obs, _ = env.reset(seed=seed + i)
        total, done = 0.0, False
        while not done:  # bounded by the env's max_frames
            obs, r, terminated, truncated, _ = env.step(act(obs))
            total += float(r)
            done = terminated or truncated
        overs += int(terminated)
        returns.append(total)
        scores.append(float(env.game.status().get("score", 0)))
        frames.append(env.frames)
    return Evaluation(int(episodes), float(np.mean(returns)), float(np.mean(scores)), float(np.mean(frames)), overs)
