"""Ballworld as a Gymnasium environment: env steps per second with random actions, one world (K = 1).

Rows (name "envs", N = K, the worlds stepped at once; this file's rows are K = 1):

- "env.step": one ``PopEnv.step`` with a random discrete action (the default
  ``[env]``: 4 simulation steps, the nearest-8 observation, the reward);
  the player's health is made endless and ``max_frames`` huge, so no block
  times a frozen game-over world; ``extra["env_steps_per_s"]`` = 1000 / median.
- "engine": the same 4 ``game.step()`` calls with the same random keys set
  straight on the env's input source, nothing else: what the simulation
  alone costs, the baseline "env.step" is compared with (its ratio is
  engine / env.step, 1.0 = no overhead at all).
- "observe": building one observation (:func:`popecs.envs.spec.observe`,
  its nearest bodies by the numba kernels), against "observe/numpy" (the
  same in whole-array numpy, :func:`popecs.envs.spec.observe_reference`,
  which env.step used before the kernels).

Each sample is a block of env steps divided by their count, in CPU time of
this process (``time.process_time``: on a shared machine, wall time mostly
measures the other processes); "env.step" and "engine" blocks alternate on
one env, so whatever remains of the load falls on both alike.
"""
from __future__ import annotations

import time

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, row_from_samples

NAME = "envs"
DESCRIPTION = "Ballworld as a Gymnasium env, random actions: ms per env step (K = 1) vs its 4 engine steps alone"
BLOCK = 50  # env steps per timed sample


def run(ctx: BenchContext) -> list[Row]:
    """The K = 1 rows: env.step, engine (its baseline) and observe."""
    import popecs.envs as envs
    from popecs.envs import spec as S

    from games.ballworld import CONFIG
    from popecs.config.loader import load_config

    cfg = load_config(CONFIG)  # the player can't die and episodes never end: both blocks time a live game
    cfg.prefabs["player"]["health"] = dict(cfg.prefabs["player"]["health"], value=1e12, maximum=1e12)
    env = envs.make(cfg, max_frames=10**9)
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    n_actions = int(env.action_space.n)  # type: ignore[attr-defined]
    block = 5 if ctx.tiny else BLOCK

    def env_block() -> float:
        t0 = time.process_time()
        for a in rng.integers(0, n_actions, block).tolist():
            _, _, terminated, truncated, _ = env.step(a)
            if terminated or truncated:
                env.reset()
        return (time.process_time() - t0) * 1000.0 / block

    def engine_block() -> float:
        game, skip, samples = env.game, env.settings.frame_skip, env._samples
        t0 = time.process_time()
        for a in rng.integers(0, n_actions, block).tolist():
            env.source.current = samples[a]
            for _ in range(skip):
                game.step()
        return (time.process_time() - t0) * 1000.0 / block

    ctx.progress(f"{NAME} [env.step / engine] K=1")
    for _ in range(max(1, ctx.warmup())):
        env_block()
        engine_block()
    env_ms, engine_ms = [], []
    for _ in range(ctx.runs(full=20, quick=7)):
        env_ms.append(env_block())
        engine_ms.append(engine_block())
    g = env.game
    ctx.progress(f"{NAME} [observe] K=1")
    obs_ms: list[float] = []
    ref_ms: list[float] = []
    for _ in range(ctx.runs(full=20, quick=7)):
        for fn, out in ((S.observe, obs_ms), (S.observe_reference, ref_ms)):  # alternating: the same load on both
            t0 = time.process_time()
            for _ in range(block):
                fn(env.settings, S.bodies_of(g), S.player_rows_of(g), S.health_of(g))
            out.append((time.process_time() - t0) * 1000.0 / block)
    env.close()
    step_row = row_from_samples(NAME, "env.step", 1, env_ms, baseline="engine", frame_skip=env.settings.frame_skip)
    step_row.extra["env_steps_per_s"] = round(1000.0 / step_row.median_ms, 1)
    engine_row = row_from_samples(NAME, "engine", 1, engine_ms, simulation_steps=env.settings.frame_skip)
    engine_row.extra["env_steps_per_s"] = round(1000.0 / engine_row.median_ms, 1)
    size = env.settings.size_of_observation
    return compare([step_row, engine_row,
                    row_from_samples(NAME, "observe", 1, obs_ms, baseline="observe/numpy", size=size),
                    row_from_samples(NAME, "observe/numpy", 1, ref_ms, size=size)])
