"""``popecs sweep GAME --seeds N [--set KEY=V1,V2 ...] --out results.csv [--plot results.png]``.

Runs every (setting, seed) of a game headless and writes one table row
per run; every option is checked, and every setting loaded, before the
first run starts, so a mistake is one line on stderr and exit code 2.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from typing import Any

from popecs.sweep.errors import SweepError
from popecs.sweep.names import LOCAL_RAY

PROG = "popecs sweep"


def register(groups: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``popecs sweep`` to the command line."""
    p = groups.add_parser(
        "sweep", help="run a game headless over many seeds and settings: a table and a plot",
        description="Run GAME headless once per (setting, seed): the settings are the cartesian product of the "
                    "--set lists, the seeds --seed-start .. --seed-start+N-1. Each run's --json summary (with its "
                    "state digest) becomes one row of the CSV table, sorted by setting then seed, so the same "
                    "sweep gives the same table wherever it runs. Put GAME first: --ray takes an optional value.")
    p.add_argument("game", help="the game (a name `popecs play --list` shows)")
    p.add_argument("--seeds", type=int, required=True, metavar="N", help="runs per setting (seeds S .. S+N-1)")
    p.add_argument("--seed-start", type=int, default=0, metavar="S", help="the first seed (default 0)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=V1,V2", dest="sets",
                   help="a configuration key and the values to sweep (repeatable; TOML values, like "
                        "rules.grace=2,4 or spawners.balls.rate=0.3,0.5 or rules.start=[2,0.4],[5,0.4])")
    p.add_argument("--frames", type=int, default=600, metavar="F", help="frames per run (60 a second; default 600)")
    p.add_argument("--policy", default="autopilot",
                   help="who plays: autopilot (the game's bot, the default), random, none, or MODULE:FN "
                        "(fn(world, step) -> set of action names, like an autopilot)")
    p.add_argument("--ray", nargs="?", const=LOCAL_RAY, metavar="ADDRESS",
                   help="run the groups as Ray tasks: alone, on a local Ray cluster started for the sweep; with an "
                        "address (ray://host:10001, auto), on that cluster")
    p.add_argument("--workers", type=int, metavar="W", help="processes (local) or CPUs of a local Ray cluster "
                                                            "(default: every core; 1 runs in this process)")
    p.add_argument("--group-size", type=int, metavar="G", help="seeds per task (default: about 4 tasks per worker)")
    p.add_argument("--no-digest", action="store_false", dest="digest",
                   help="rows without state_digest: then a batch-ready game (Ballworld) with --policy none or "
                        "random steps each group as one batch of worlds (the other columns are unchanged)")
    p.add_argument("--out", required=True, metavar="results.csv", help="the table (CSV)")
    p.add_argument("--plot", metavar="results.png", help="score and survival per setting (.png, .svg or .pdf)")
    p.add_argument("--quiet", action="store_true", help="no progress bar, no summary lines")
    p.set_defaults(func=run)


def _check_numbers(args: argparse.Namespace) -> None:
    for flag, value, low in (("--seeds", args.seeds, 1), ("--seed-start", args.seed_start, 0),
                             ("--frames", args.frames, 1), ("--workers", args.workers, 1),
                             ("--group-size", args.group_size, 1)):
        if value is not None and value < low:
            raise SweepError(f"{flag} must be at least {low}, got {value}")


def prepare(args: argparse.Namespace) -> tuple[Any, list[dict[str, Any]]]:
    """(the game, its settings), every option checked (SweepError with the one line otherwise)."""
    from popecs.loop.cli import output_problem
    from popecs.sweep.games import GameRef
    from popecs.sweep.plot import plot_problem
    from popecs.sweep.policies import policy_maker
    from popecs.sweep.runs import setting_config
    from popecs.sweep.settings import check_settings, settings_product

    _check_numbers(args)
    for problem in (output_problem("--out", args.out), plot_problem(args.plot) if args.plot else None,
                    output_problem("--plot", args.plot)):
        if problem:
            raise SweepError(problem)
    game = GameRef.find(args.game)
    settings = settings_product(args.sets)
    check_settings(game, settings)
    policy_maker(args.policy, game, setting_config(game, settings[0]))
    return game, settings


def _report(rows: list[dict[str, Any]], settings: list[dict[str, Any]]) -> list[str]:
    """One line per setting: score mean and median, game overs, mean survival."""
    from popecs.sweep.settings import label

    names = list(settings[0])
    lines = []
    for s in settings:  # bounded by the settings
        own = [r for r in rows if all(r[k] == s[k] for k in names)]
        scores = [float(r["score"]) for r in own]
        lines.append(f"  {label(s)}: score mean {statistics.fmean(scores):.2f}, median "
                     f"{statistics.median(scores):g}; game over {sum(bool(r['game_over']) for r in own)}/"
                     f"{len(own)}; survived {statistics.fmean(float(r['time']) for r in own):.1f} s on average")
    return lines


def run(args: argparse.Namespace) -> int:
    """``popecs sweep``: check, run, write the table (and the plot); the exit code."""
    from popecs.loop.progress import progress, set_quiet
    from popecs.sweep.engine import default_workers, run_sweep

    set_quiet(args.quiet)  # this process's bars, as a game's --quiet sets them
    try:
        game, settings = prepare(args)
    except SweepError as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return 2
    seeds = list(range(args.seed_start, args.seed_start + args.seeds))
    total = len(settings) * len(seeds)
    workers = args.workers or default_workers()
    bar = progress(total=total, desc="sweep", unit="run", enabled=False if args.quiet else None, miniters=1)
    start = time.perf_counter()
    try:
        rows = run_sweep(game, settings, seeds, args.frames, args.policy, workers=workers, ray=args.ray,
                         group_size=args.group_size, on_runs=bar.update, digest=args.digest)
    except SweepError as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:  # noqa: BLE001 - a run (in a worker or a Ray task) raised: say which, exit 1
        print(f"{PROG}: the sweep stopped, a run failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    finally:
        bar.close()
    seconds = time.perf_counter() - start
    from popecs.sweep.table import write_csv

    write_csv(rows, args.out, list(settings[0]))
    where = f"on Ray ({args.ray})" if args.ray else f"on {workers} process{'es' if workers > 1 else ''}"
    if not args.quiet:
        print(f"{PROG}: {game.name}, {len(settings)} setting{'s' if len(settings) > 1 else ''} x {args.seeds} "
              f"seeds x {args.frames} frames, policy {args.policy}: {total} runs in {seconds:.1f} s "
              f"({total / seconds:.1f} runs/s {where})", file=sys.stderr)
        print("\n".join(_report(rows, settings)))
        print(f"{PROG}: table written to {args.out}")
    if args.plot:
        from popecs.sweep.plot import plot_sweep

        plot_sweep(rows, settings, args.plot, title=f"{game.name}: {args.seeds} seeds x {args.frames} frames per "
                                                    f"setting, policy {args.policy}")
        if not args.quiet:
            print(f"{PROG}: plot written to {args.plot}")
    return 0
