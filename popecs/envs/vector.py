"""PopVectorEnv: K worlds of one game as a Gymnasium VectorEnv, stepped as one set of columns.

``popecs.envs.make_vec("ballworld", num_envs=K, **options)``: the worlds
live in one :class:`~popecs.config.batch.BatchGame` (a world index per row,
per-world numbers as arrays, the game's own systems); observations, rewards
and episode ends come from :mod:`popecs.envs.spec` over all K worlds at once,
exactly the functions a single :class:`~popecs.envs.env.PopEnv` uses.

Autoreset is Gymnasium's next-step mode (``AutoresetMode.NEXT_STEP``): the
step after a world's episode ends resets that world (its action is ignored,
its reward is 0). World ``i`` of ``reset(seed=s)`` is the single env
``PopEnv`` reset with seed ``s + i``; an autoreset draws the next world seed
from world ``i``'s own generator as the single env's ``reset()`` does, so
world ``i`` steps exactly as that env does (same state digest, see tests/batch).
A world whose game ends part-way through ``frame_skip`` reports the
observation and reward of the frame it ended on (as the single env, which stops there).
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from popecs.config.batch import BatchGame
from popecs.config.errors import ConfigError
from popecs.config.loader import GameConfig
from popecs.config.spawners import PREFAB_COLUMN
from popecs.ecs.components import Health, Score
from popecs.ecs.worlds import WORLD
from popecs.envs import spec as S
from popecs.envs._vector_kernels import FEATURE_CODES, PLAYER_CODES, clip_rows, observe_worlds
from popecs.envs.env import resolve_config


class PopVectorEnv(gym.vector.VectorEnv[np.ndarray, np.ndarray, np.ndarray]):
    """``num_envs`` worlds of one popecs game in one set of columns (see the module docstring)."""

    metadata: dict[str, Any] = {"autoreset_mode": AutoresetMode.NEXT_STEP}  # noqa: RUF012 - gymnasium's name

    def __init__(self, game: str | Path | GameConfig = "ballworld", num_envs: int = 1, **options: Any) -> None:
        self.config = resolve_config(game)
        self.settings = s = S.EnvSettings.from_config(self.config, options)
        if s.observation == "pixels":
            raise ConfigError(self.config.file, "env.observation", "a batch of worlds observes vectors only "
                              f"(got {s.observation!r}): pixel observations are for popecs.envs.make")
        for name in s.reward_fields:
            if name not in S.FAST_FIELDS:
                raise ConfigError(self.config.file, f"env.reward.{name}", "a batch of worlds rewards score and "
                                  f"health only (from the players' components), not {name!r}")
        self.num_envs = int(num_envs)
        seed = int(self.config.game["seed"])
        self._gens = [seeding.np_random(seed + i)[0] for i in range(self.num_envs)]
        self.game = BatchGame(self.config, self.num_envs, seeds=[seed + i for i in range(self.num_envs)])
        assert self.game.actions is not None
        names = self.game.actions.actions
        self._columns = np.array([names.index(a) if a in names else -1 for a in s.actions], dtype=np.intp)
        if s.action_space == "discrete":
            self.single_action_space: spaces.Space[Any] = spaces.Discrete(s.action_count)
        else:
            self.single_action_space = spaces.MultiBinary(len(s.actions))
        self.single_observation_space: spaces.Space[Any] = spaces.Box(-s.clip, s.clip, (s.size_of_observation,),
                                                                      np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        # each prefab's observed-kind index (-1: not observed; the last entry answers prefab -1)
        self._kind_of = np.full(len(self.config.prefabs) + 1, -1, dtype=np.int64)
        self._kind_of[list(s.kind_index)] = np.arange(len(s.kind_index))
        self._features = np.array([FEATURE_CODES[f] for f in s.bodies], dtype=np.int64)
        self._player_features = np.array([PLAYER_CODES[f] for f in s.player], dtype=np.int64)
        self.frames = np.zeros(self.num_envs, dtype=np.int64)
        self._done = np.zeros(self.num_envs, dtype=bool)
        self._tracked = self._tracked_now()

    # -- gymnasium ------------------------------------------------------------------
    def reset(self, *, seed: int | list[int] | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Every world afresh: world ``i`` with seed ``seed + i`` (or the next of its own generator)."""
        k = self.num_envs
        if seed is None:
            seeds = [int(g.integers(0, 2**31 - 1)) for g in self._gens]
        else:
            first = [int(seed) + i for i in range(k)] if isinstance(seed, int) else [int(x) for x in seed]
            if len(first) != k:
                raise ValueError(f"reset got {len(first)} seeds for {k} worlds")
            self._gens = [seeding.np_random(x)[0] for x in first]
            seeds = first
        self.game.reset_worlds(np.arange(k), seeds)
        self.frames[:] = 0
        self._done[:] = False
        self._tracked = self._tracked_now()
        return self._observe(), {}

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Hold each world's action for ``frame_skip`` steps; the worlds that ended last step are reset instead."""
        s, game = self.settings, self.game
        masks = S.action_masks(s, np.asarray(actions))
        held = game.actions.held  # type: ignore[union-attr]
        held[:] = False
        known = self._columns >= 0
        held[:, self._columns[known]] = masks[:, known]
        resetting = self._done.copy()
        ended = np.zeros(self.num_envs, dtype=bool)
        final_obs: np.ndarray | None = None
        final_tracked: np.ndarray | None = None
        for _ in range(s.frame_skip):  # bounded by frame_skip
            game.step()
            now_over = game.game_overs & ~ended & ~resetting
            if now_over.any() and s.frame_skip > 1:  # as the single env, which stops at the frame the game ended
                obs, tracked = self._observe(), self._tracked_now()
                final_obs = obs if final_obs is None else np.where(now_over[:, None], obs, final_obs)
                final_tracked = tracked if final_tracked is None else np.where(now_over[:, None], tracked,
                                                                               final_tracked)
            ended |= now_over
        self.frames += 1
        obs, tracked = self._observe(), self._tracked_now()
        if final_obs is not None and final_tracked is not None:
            obs = np.where(ended[:, None], final_obs, obs)
            tracked = np.where(ended[:, None], final_tracked, tracked)
        rewards = S.reward(s, self._tracked, tracked, ended)
        terminated, truncated = S.episode_end(s, ended, self.frames)
        terminated &= ~resetting
        truncated &= ~resetting
        if resetting.any():  # next-step autoreset: these worlds start afresh, reward 0, not done
            worlds = np.flatnonzero(resetting)
            seeds = [int(self._gens[i].integers(0, 2**31 - 1)) for i in worlds.tolist()]  # bounded by them
            game.reset_worlds(worlds, seeds)
            self.frames[worlds] = 0
            rewards[worlds] = 0.0
            fresh_obs, fresh_tracked = self._observe(), self._tracked_now()
            obs[worlds], tracked[worlds] = fresh_obs[worlds], fresh_tracked[worlds]
        self._tracked = tracked
        self._done = terminated | truncated
        return obs, rewards.astype(np.float64), terminated, truncated, {}

    def close_extras(self, **kwargs: Any) -> None:
        """Forget the batch's world."""
        self.game.world.close()

    # -- reading the batch ----------------------------------------------------------
    def _tracked_now(self) -> np.ndarray:
        """(K, R) the reward's fields (score, health) of every world now."""
        batch = self.game.batch
        assert batch is not None
        out = np.zeros((self.num_envs, len(self.settings.reward_fields)))
        for i, name in enumerate(self.settings.reward_fields):  # bounded by the reward's fields
            out[:, i] = batch.player_values(Score if name == "score" else Health, "value")
        return out

    def _observe(self) -> np.ndarray:
        """(K, D) every world's observation, in one bulk call over the batch's columns."""
        batch = self.game.batch
        assert batch is not None
        rows = batch.player_rows_now()
        cols = self.game.world.columns
        health = batch.player_values(Health, "value") / batch.player_values(Health, "maximum", 1.0)
        s = self.settings
        if s.wrap[0] or s.wrap[1] or not s.nearest:
            bodies = S.Bodies(cols.pos, cols.vel, cols.heading, cols.radius, cols.column(PREFAB_COLUMN),
                              cols.column(WORLD))
            return S.observe(s, bodies, rows.astype(np.int64), health)
        return self._observe_compiled(rows, health)

    def _observe_compiled(self, rows: np.ndarray, health: np.ndarray) -> np.ndarray:
        """:func:`popecs.envs.spec.observe`'s numbers for every world, compiled (checked equal in tests/batch)."""
        s, cols = self.settings, self.game.world.columns
        out = np.zeros((self.num_envs, s.size_of_observation), dtype=np.float32)
        prows = rows.astype(np.int64)
        half_x, half_y = 0.5 * s.size[0], 0.5 * s.size[1]
        limit = float(s.clip)
        sight2 = s.sight * s.sight if np.isfinite(s.sight) else np.inf  # as spec.observe measures sight
        observe_worlds(cols.column(WORLD), prows, cols.pos, cols.vel, cols.heading, cols.radius,
                       cols.column(PREFAB_COLUMN), self._kind_of, np.asarray(health, dtype=np.float64),
                       s.origin[0], s.origin[1], half_x, half_y, len(s.kinds), float(sight2),
                       float(s.position_scale), float(s.velocity_scale), s.nearest, self._player_features,
                       self._features, s.player_width, limit if limit >= 0.0 else np.inf, out)
        if not limit >= 0.0:  # a negative (or NaN) clip also moves the zeros: the whole-array pass
            clip_rows(out, limit)
        return out


def make_vec(game: str | Path | GameConfig = "ballworld", num_envs: int = 1, **options: Any) -> PopVectorEnv:
    """A Gymnasium VectorEnv of ``num_envs`` worlds of ``game`` in one set of columns (next-step autoreset)."""
    return PopVectorEnv(game, num_envs, **options)
