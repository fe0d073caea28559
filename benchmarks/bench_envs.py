"""Ballworld as Gymnasium environments: one env, and K worlds batched in one set of columns (issue 16).

Rows (name "envs", random actions, ``frame_skip = 1`` so an env step is one
fixed step of the game):

- "single", N = 1: one :class:`popecs.envs.env.PopEnv` step (``env.step``);
- "batch", N = K (1, 64, 1024, 4096): one step of
  ``popecs.envs.make_vec("ballworld", num_envs=K)`` (all K worlds, their
  observations, rewards and autoresets), baseline "single" at K = 1.

``extra["env_steps_per_s"]`` is K / the median step time: env-steps per
second against K (:func:`plot_throughput` draws it). Timings are CPU time
(``time.process_time``) over a block of steps after a warm-up, so other
processes on a busy machine count less.
"""
from __future__ import annotations

import time
from typing import Any

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, row_from_samples

NAME = "envs"
DESCRIPTION = "Ballworld env steps: one PopEnv, and make_vec batches of K worlds (random actions, frame_skip 1)"
#: env steps timed per sample (a batch of K worlds: steps of all K)
BLOCK = 20


def _time_steps(step: Any, actions: list[Any], runs: int) -> list[float]:
    """CPU ms per step of ``runs`` blocks of ``BLOCK`` steps (after a warm-up block)."""
    for a in actions[:BLOCK]:
        step(a)
    samples = []
    for r in range(runs):
        block = actions[(r % 4) * BLOCK:(r % 4 + 1) * BLOCK]
        t0 = time.process_time()
        for a in block:
            step(a)
        samples.append((time.process_time() - t0) * 1000.0 / len(block))
    return samples


def run(ctx: BenchContext) -> list[Row]:
    import popecs.envs as envs

    rng = np.random.default_rng(0)
    runs = ctx.runs(full=9, quick=3) if not ctx.tiny else 1
    rows: list[Row] = []
    env = envs.make("ballworld", frame_skip=1)
    env.reset(seed=0)
    n_actions = int(env.action_space.n)  # type: ignore[attr-defined]
    single_actions = [int(a) for a in rng.integers(0, n_actions, 5 * BLOCK)]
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
        actions = [rng.integers(0, n_actions, k) for _ in range(5 * BLOCK)]
        samples = _time_steps(vec.step, actions, runs)
        rows.append(row_from_samples(NAME, "batch", k, samples, baseline="single" if k == 1 else None,
                                     env_steps_per_s=k * 1000.0 / float(np.median(samples))))
        vec.close()
    return compare(rows)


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
