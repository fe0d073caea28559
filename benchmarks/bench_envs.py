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

Batched rows (issue 16, ``frame_skip = 1`` so an env step is one fixed step):

- "single", N = 1: one ``PopEnv.step`` at ``frame_skip = 1``, the baseline of
- "batch", N = K (1, 64, 1024, 4096): one step of
  ``popecs.envs.make_vec("ballworld", num_envs=K, frame_skip=1)`` (all K
  worlds, their observations, rewards and autoresets);
  ``extra["env_steps_per_s"]`` = K * 1000 / median (:func:`plot_throughput`
  draws it against K).

Each sample is a block of env steps divided by their count, in CPU time of
this process (``time.process_time``: on a shared machine, wall time mostly
measures the other processes); "env.step" and "engine" blocks alternate on
one env, so whatever remains of the load falls on both alike.
"""
from __future__ import annotations

import time
from typing import Any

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
                    row_from_samples(NAME, "observe/numpy", 1, ref_ms, size=size), *batch_rows(ctx)])


#: env steps timed per sample of the batched rows (a batch of K worlds: steps of all K)
BATCH_BLOCK = 20


def _time_steps(step: Any, actions: list[Any], runs: int) -> list[float]:
    """CPU ms per step of ``runs`` blocks of ``BATCH_BLOCK`` steps (after a warm-up block)."""
    for a in actions[:BATCH_BLOCK]:
        step(a)
    samples = []
    for r in range(runs):
        block = actions[(r % 4) * BATCH_BLOCK:(r % 4 + 1) * BATCH_BLOCK]
        t0 = time.process_time()
        for a in block:
            step(a)
        samples.append((time.process_time() - t0) * 1000.0 / len(block))
    return samples


def batch_rows(ctx: BenchContext) -> list[Row]:
    """The batched rows: "single" at frame_skip 1, and "batch" at K = 1, 64, 1024, 4096 (baseline "single" at 1)."""
    import popecs.envs as envs

    rng = np.random.default_rng(0)
    runs = ctx.runs(full=9, quick=3) if not ctx.tiny else 1
    rows: list[Row] = []
    env = envs.make("ballworld", frame_skip=1)
    env.reset(seed=0)
    n_actions = int(env.action_space.n)  # type: ignore[attr-defined]
    single_actions = [int(a) for a in rng.integers(0, n_actions, 5 * BATCH_BLOCK)]
    done = [False]

    def single_step(a: int) -> None:
        if done[0]:
            env.reset()
        _, _, te, tr, _ = env.step(a)
        done[0] = te or tr

    samples = _time_steps(single_step, single_actions, runs)
    rows.append(row_from_samples(NAME, "single", 1, samples, env_steps_per_s=1000.0 / float(np.median(samples))))
    env.close()
    for k in ctx.sizes([1, 64, 1024, 4096], quick=[1, 64, 4096], tiny=[1, 8]):
        ctx.progress(f"make_vec K={k}")
        vec = envs.make_vec("ballworld", num_envs=k, frame_skip=1)
        vec.reset(seed=0)
        actions = [rng.integers(0, n_actions, k) for _ in range(5 * BATCH_BLOCK)]
        samples = _time_steps(vec.step, actions, runs)
        rows.append(row_from_samples(NAME, "batch", k, samples, baseline="single" if k == 1 else None,
                                     env_steps_per_s=k * 1000.0 / float(np.median(samples))))
        vec.close()
    return rows


def plot_throughput(rows: list[Row], path: str) -> None:
    """Env-steps per second against K (log-log), the "batch" rows, with the single env as a line: a PNG."""
    from PIL import Image, ImageDraw

    batch = sorted((r.n, r.extra["env_steps_per_s"]) for r in rows if r.name == NAME and r.variant == "batch")
    single = [r.extra["env_steps_per_s"] for r in rows if r.name == NAME and r.variant == "single"]
    w, h, pad = 640, 420, 60
    img = Image.new("RGB", (w, h), "white")
    d = ImageDraw.Draw(img)
    if not batch:
        img.save(path)
        return
    xs = np.log10([max(n, 1) for n, _ in batch])
    ys = np.log10([v for _, v in batch] + single + [1e6])
    x0, x1 = 0.0, max(float(xs.max()), 1.0)
    y0, y1 = float(np.floor(ys.min())), float(np.ceil(ys.max()))

    def px(x: float, y: float) -> tuple[float, float]:
        return (pad + (x - x0) / (x1 - x0) * (w - 2 * pad), h - pad - (y - y0) / (y1 - y0) * (h - 2 * pad))

    d.rectangle([pad, pad, w - pad, h - pad], outline="black")
    for e in range(int(y0), int(y1) + 1):
        _, y = px(x0, e)
        d.line([pad, y, w - pad, y], fill=(220, 220, 220))
        d.text((5, y - 6), f"1e{e}", fill="black")
    for n, _ in batch:
        x, _ = px(np.log10(max(n, 1)), y0)
        d.text((x - 10, h - pad + 8), str(n), fill="black")
    target = px(x0, 6.0)[1]
    d.line([pad, target, w - pad, target], fill=(200, 0, 0))
    d.text((pad + 4, target - 14), "target 1,000,000 env-steps/s (K = 4096)", fill=(200, 0, 0))
    if single:
        y = px(x0, np.log10(single[0]))[1]
        d.line([pad, y, w - pad, y], fill=(0, 120, 0))
        d.text((pad + 4, y + 2), "one PopEnv", fill=(0, 120, 0))
    points = [px(x, y) for x, y in zip(xs, np.log10([v for _, v in batch]), strict=True)]
    d.line(points, fill=(0, 0, 200), width=2)
    for x, y in points:
        d.ellipse([x - 3, y - 3, x + 3, y + 3], fill=(0, 0, 200))
    d.text((pad, 20), "Ballworld make_vec: env-steps/s vs K worlds (log-log, random actions, frame_skip 1)",
           fill="black")
    d.text((w // 2 - 40, h - 25), "K (worlds)", fill="black")
    img.save(path)
