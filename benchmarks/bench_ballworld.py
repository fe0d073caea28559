"""A whole Ballworld frame with 0, 1k, 10k extra balls, broken down per system.

The game is built from its configuration (games/ballworld/world.toml) with
``rules.extra_balls = N`` and driven by its autopilot. A frame is what the
headless runner does at 60 fps: two fixed steps (``game.run_steps(2)``),
then the camera follows the player, the HUD text is updated, and the
world is drawn at 1280x720 and ``ctx.finish()``-ed so llvmpipe's work is
inside the timing.

Per-system times come from ``game.profiler`` (the same SystemProfiler the
HUD's ``--profile`` overlay shows); the frame phases outside ``Game.step``
are recorded into that profiler too, as "camera", "hud" and "render". The
autopilot runs inside InputSystem; it is timed on its own ("autopilot") and
taken out of "input", so "input" is the engine's input cost alone.

Rows: name "ballworld", N = extra balls, variant = a category below or
"frame" (the whole frame, timed around it); ``extra["systems"]`` lists the
profiler names a category sums.

Step rows (issue #12), at 10k and 100k extra balls: "step" is one whole
fixed step of the configured game (``game.step()``: input with the
autopilot, listeners, forces, integration, collisions, rules, animation,
lifecycle), timed around it, no camera, HUD or drawing; "step/CATEGORY"
is one category's share of it, and "step-rest" the step less physics and
collisions (forces, integrate, collisions): what the game's own systems
cost. The player is given a health no bump can use up, so the game never
ends (a game over freezes the simulation and would time an idle world).
"""
from __future__ import annotations

import time
from collections import defaultdict
from typing import Any

from benchmarks.harness import BenchContext, Row, profiler_snapshot, row_from_samples

NAME = "ballworld"
DESCRIPTION = ("one Ballworld frame (2 fixed steps + camera + HUD + draw at 1280x720) per system, N extra balls; "
               "one whole fixed step at 10k and 100k")
WIDTH, HEIGHT = 1280, 720
STEPS_PER_FRAME = 2

#: profiler name -> category (names outside this map are reported under their own name)
CATEGORIES: dict[str, str] = {
    "InputSystem": "input",
    "autopilot": "autopilot",
    "ListenerSystem": "listeners",
    "ForceSystem": "forces",
    "IntegrateSystem": "integrate",
    "CollisionSystem": "collisions",
    "MD2AnimationSystem": "animation",
    "SpawnerSystem": "rules",
    "GameStateSystem": "rules",
    "BallworldPaceSystem": "rules",
    "AgeSystem": "lifecycle",
    "LifecycleSystem": "lifecycle",
    "camera": "camera",
    "hud": "hud",
    "render": "render",
}
ORDER = ("input", "autopilot", "listeners", "forces", "integrate", "collisions", "animation", "rules",
         "lifecycle", "camera", "hud", "render")


#: the categories "step-rest" leaves out: physics and collisions
PHYSICS = ("forces", "integrate", "collisions")


def build_game(n: int, autopilot: bool = True, immortal: bool = False) -> Any:
    """A configured Ballworld with ``n`` extra balls (the autopilot timed on its own; ``immortal``: no game over)."""
    from games.ballworld import CONFIG
    from games.ballworld.autopilot import autopilot as pilot
    from popecs.config.game import ConfiguredGame
    from popecs.config.loader import load_config
    from popecs.input import ScriptedInput

    cfg = load_config(CONFIG)
    cfg.rules["extra_balls"] = n
    if immortal:
        cfg.prefabs["player"]["health"] = dict(cfg.prefabs["player"]["health"], value=1e12, maximum=1e12)
    game = ConfiguredGame(cfg)
    if autopilot:
        record = game.profiler.record

        def timed_pilot(world: Any, step: int) -> Any:
            t0 = time.perf_counter()
            out = pilot(world, step)
            record("autopilot", (time.perf_counter() - t0) * 1000.0)
            return out

        game.input.source = ScriptedInput.autopilot(timed_pilot)
    return game


def measure_steps(game: Any, runs: int, warmup: int) -> tuple[list[float], list[dict[str, float]]]:
    """Step times (ms) and per-system snapshots of ``runs`` fixed steps after ``warmup`` steps."""
    game.run_steps(warmup)
    totals, snapshots = [], []
    for _ in range(runs):
        game.profiler.reset()
        t0 = time.perf_counter()
        game.step()
        totals.append((time.perf_counter() - t0) * 1000.0)
        snapshots.append(profiler_snapshot(game.profiler))
    return totals, snapshots


def step_rows(ctx: BenchContext) -> list[Row]:
    """The "step", "step/CATEGORY" and "step-rest" rows at 10k and 100k extra balls."""
    rows: list[Row] = []
    for n in ctx.sizes([10_000, 100_000], tiny=[200]):
        ctx.progress(f"{NAME}: building the game with {n:,} extra balls (steps only)")
        game = build_game(n, immortal=True)
        try:
            ctx.progress(f"{NAME} [step] n={n}")
            totals, snapshots = measure_steps(game, ctx.runs(full=40, quick=15), max(ctx.warmup(), 5))
            per_cat: dict[str, list[float]] = defaultdict(list)
            members: dict[str, set[str]] = defaultdict(set)
            rest: list[float] = []
            for snap in snapshots:
                cats = categorize(snap)
                for cat, ms in cats.items():
                    per_cat[cat].append(ms)
                rest.append(sum(ms for cat, ms in cats.items() if cat not in PHYSICS))
                for name in snap:
                    members[CATEGORIES.get(name, name)].add(name)
            for cat in [c for c in ORDER if c in per_cat] + sorted(c for c in per_cat if c not in ORDER):
                rows.append(row_from_samples(NAME, f"step/{cat}", n, per_cat[cat],
                                             systems="+".join(sorted(members[cat]))))
            rows.append(row_from_samples(NAME, "step-rest", n, rest, leaves_out="+".join(PHYSICS)))
            rows.append(row_from_samples(NAME, "step", n, totals, bodies=len(game.world.columns),
                                         game_over=bool(game.game_over)))
        finally:
            game.world.close()
    return rows


def build(n: int, autopilot: bool = True) -> tuple[Any, Any]:
    """A configured Ballworld with ``n`` extra balls and its headless renderer."""
    from popecs.loop.runner import make_renderer
    from popecs.render.context import create_headless

    game = build_game(n, autopilot)
    renderer = make_renderer(game, create_headless(WIDTH, HEIGHT))
    return game, renderer


def frame(game: Any, renderer: Any) -> None:
    """One frame as the headless runner does it, with camera, HUD and render phases in the profiler."""
    from popecs.loop.runner import follow, hud_update

    record = game.profiler.record
    game.run_steps(STEPS_PER_FRAME)
    t0 = time.perf_counter()
    follow(game, renderer)
    t1 = time.perf_counter()
    hud_update(game, renderer, 60.0, False)
    t2 = time.perf_counter()
    renderer.draw(1.0)
    renderer.surface.ctx.finish()
    t3 = time.perf_counter()
    record("camera", (t1 - t0) * 1000.0)
    record("hud", (t2 - t1) * 1000.0)
    record("render", (t3 - t2) * 1000.0)


def categorize(snapshot: dict[str, float]) -> dict[str, float]:
    """Per-category ms of one frame's profiler snapshot (autopilot taken out of input)."""
    out: dict[str, float] = defaultdict(float)
    for name, ms in snapshot.items():
        out[CATEGORIES.get(name, name)] += ms
    if "autopilot" in out:
        out["input"] = max(0.0, out["input"] - out["autopilot"])
    return dict(out)


def measure_frames(game: Any, renderer: Any, runs: int, warmup: int) -> tuple[list[float], list[dict[str, float]]]:
    """Frame times (ms) and per-system snapshots of ``runs`` frames after ``warmup`` frames."""
    for _ in range(warmup):
        frame(game, renderer)
    totals, snapshots = [], []
    for _ in range(runs):
        game.profiler.reset()
        t0 = time.perf_counter()
        frame(game, renderer)
        totals.append((time.perf_counter() - t0) * 1000.0)
        snapshots.append(profiler_snapshot(game.profiler))
    return totals, snapshots


def run(ctx: BenchContext) -> list[Row]:
    """Rows per category and for the whole frame at each number of extra balls."""
    rows: list[Row] = []
    for n in ctx.sizes([0, 1_000, 10_000], tiny=[0, 200]):
        ctx.progress(f"{NAME}: building the game with {n:,} extra balls")
        game, renderer = build(n)
        try:
            runs = ctx.runs(full=20, quick=7)
            ctx.progress(f"{NAME} [frame] n={n}")
            totals, snapshots = measure_frames(game, renderer, runs, ctx.warmup())
            per_cat: dict[str, list[float]] = defaultdict(list)
            members: dict[str, set[str]] = defaultdict(set)
            for snap in snapshots:
                for cat, ms in categorize(snap).items():
                    per_cat[cat].append(ms)
                for name in snap:
                    members[CATEGORIES.get(name, name)].add(name)
            cats = [c for c in ORDER if c in per_cat] + sorted(c for c in per_cat if c not in ORDER)
            for cat in cats:
                rows.append(row_from_samples(NAME, cat, n, per_cat[cat], systems="+".join(sorted(members[cat]))))
            rows.append(row_from_samples(NAME, "frame", n, totals, steps=STEPS_PER_FRAME,
                                         bodies=len(game.world.columns),
                                         draw_calls=renderer.stats.last_draw_calls,
                                         resolution=f"{WIDTH}x{HEIGHT}"))
        finally:
            renderer.release()
            renderer.surface.release()
            game.world.close()
    return rows + step_rows(ctx)


if __name__ == "__main__":
    import sys

    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, tiny="--tiny" in sys.argv,
                                 progress=lambda m: print("..", m, file=sys.stderr))))
