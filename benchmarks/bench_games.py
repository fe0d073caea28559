"""One frame of every game in the gallery, with its normal critter counts, its autopilot playing.

The games are the ones ``popecs play`` lists (:func:`popecs.gallery.discover`:
the packages under games/ and the ``popecs.games`` entry points), so a new
game gets its row with no edit here. Each is built from its configuration,
played for a few seconds of game time (untimed) so its spawners reach their
normal counts, then timed frame by frame as the headless runner does one
60 Hz frame: the fixed steps of 1/60 s (``game.run_steps``), then camera,
HUD and drawing at 1280x720 with the EGL renderer (``draw_frame``) and
``ctx.finish()``, so llvmpipe's work is inside the timing.

The autopilot is the game's ``autopilot`` function in ``NAME/autopilot.py``
(Ballworld's layout); a game without one runs with no input
(``autopilot=none`` in the row). A game that ends is restarted between timed
frames (untimed), so a frame never times a frozen world.

Rows: name "games", variant = the game's name, N = the bodies in the world
when timed; median_ms is the whole frame (wall clock); ``step_ms`` and
``draw_ms`` split it, ``cpu_ms`` is the process's CPU time a frame (it counts
llvmpipe's threads too, so it can exceed the wall time).
"""
from __future__ import annotations

import importlib
import statistics
import time
from typing import Any

from benchmarks.harness import BenchContext, Row, row_from_samples
from popecs.config.md3_sprites import MD3ContentMissing

NAME = "games"
DESCRIPTION = ("one frame of each game popecs play lists (steps of 1/60 s + camera + HUD + draw at 1280x720), "
               "normal critter counts, its autopilot playing; N = bodies")
WIDTH, HEIGHT = 1280, 720
FPS = 60.0


def settle_seconds(ctx: BenchContext) -> float:
    """Game time played (untimed) before the timed frames, so the spawners reach their normal counts."""
    return 0.25 if ctx.tiny else 5.0 if ctx.quick else 10.0


def find_autopilot(module: str) -> Any:
    """The game's ``autopilot(world, step)`` from ``MODULE.autopilot``, or None when it has none."""
    try:
        pilot = importlib.import_module(f"{module}.autopilot")
    except ModuleNotFoundError as exc:
        if exc.name != f"{module}.autopilot":  # the module exists but imports something missing: a real error
            raise
        return None
    found = getattr(pilot, "autopilot", None)
    return found if callable(found) else None


def build(game_info: Any) -> tuple[Any, Any, bool]:
    """(game, headless renderer, whether an autopilot plays) for one gallery entry."""
    from popecs.config.game import ConfiguredGame
    from popecs.input import ScriptedInput
    from popecs.loop.runner import make_renderer
    from popecs.render.context import create_headless

    game = ConfiguredGame(game_info.config)
    pilot = find_autopilot(game_info.module)
    if pilot is not None:
        game.input.source = ScriptedInput.autopilot(pilot)
    renderer = make_renderer(game, create_headless(WIDTH, HEIGHT))
    return game, renderer, pilot is not None


def play(game: Any, steps: int) -> int:
    """Run ``steps`` fixed steps, restarting the game whenever it ends; returns the restarts."""
    restarts = 0
    for _ in range(steps):
        if game.game_over:
            game.restart()
            restarts += 1
        game.step()
    return restarts


def measure(game: Any, renderer: Any, runs: int, warmup: int) -> tuple[dict[str, list[float]], int]:
    """Per-frame samples (ms): "frame", "step", "draw", "cpu"; and how many restarts the frames needed."""
    from popecs.loop.runner import draw_frame

    steps = max(1, round(1.0 / (FPS * game.dt)))
    samples: dict[str, list[float]] = {"frame": [], "step": [], "draw": [], "cpu": []}
    restarts = 0
    for k in range(warmup + runs):
        if game.game_over:  # untimed: a frame of a frozen world would time nothing
            game.restart()
            restarts += 1
        c0, t0 = time.process_time(), time.perf_counter()
        game.run_steps(steps)
        t1 = time.perf_counter()
        draw_frame(game, renderer, 1.0, None, False)
        renderer.surface.ctx.finish()
        t2, c2 = time.perf_counter(), time.process_time()
        if k >= warmup:
            for key, ms in (("frame", t2 - t0), ("step", t1 - t0), ("draw", t2 - t1), ("cpu", c2 - c0)):
                samples[key].append(ms * 1000.0)
    return samples, restarts


def game_row(game_info: Any, ctx: BenchContext) -> Row:
    """The row of one game: its frame, after it has played ``settle_seconds``."""
    ctx.progress(f"{NAME}: building {game_info.name}")
    game, renderer, piloted = build(game_info)
    try:
        restarts = play(game, round(settle_seconds(ctx) / game.dt))
        ctx.progress(f"{NAME} [{game_info.name}] frames")
        samples, more = measure(game, renderer, ctx.runs(full=30, quick=10), ctx.warmup())
        return row_from_samples(
            NAME, game_info.name, len(game.world.columns), samples["frame"],
            steps=max(1, round(1.0 / (FPS * game.dt))),
            step_ms=round(statistics.median(samples["step"]), 3),
            draw_ms=round(statistics.median(samples["draw"]), 3),
            cpu_ms=round(statistics.median(samples["cpu"]), 3),
            autopilot="yes" if piloted else "none",
            restarts=restarts + more,
            draw_calls=renderer.stats.last_draw_calls,
            resolution=f"{WIDTH}x{HEIGHT}",
        )
    finally:
        renderer.release()
        renderer.surface.release()
        game.world.close()


def game_rows(games: list[Any], ctx: BenchContext) -> list[Row]:
    """One row per game that has a world configuration (a game that fails to build names itself)."""
    rows = []
    for info in games:
        if info.config is None or not info.config.is_file():
            continue  # nothing to build; `popecs play --list` says what it lacks
        try:
            rows.append(game_row(info, ctx))
        except MD3ContentMissing as exc:  # md3demo where ../shared/md3 is absent: no row, said why
            ctx.progress(f"games: {info.name} skipped: {exc}")
        except Exception as exc:
            raise RuntimeError(f"game {info.name} ({info.module}): {type(exc).__name__}: {exc}") from exc
    return rows


def run(ctx: BenchContext) -> list[Row]:
    """A row per game of the gallery."""
    from popecs.gallery import discover

    return game_rows(discover(), ctx)


if __name__ == "__main__":
    import sys

    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, tiny="--tiny" in sys.argv,
                                 progress=lambda m: print("..", m, file=sys.stderr))))
