"""`python -m benchmarks`: run every benchmark, print a table and the targets, write the plot (and JSON, Markdown).

    python -m benchmarks                  # every benchmark, full sizes
    python -m benchmarks --quick          # fewer sizes and runs (under two minutes on 2 cores)
    python -m benchmarks --tiny           # smallest sizes, for the smoke test
    python -m benchmarks --only physics --only sprites,md2_load
    python -m benchmarks --quick --json out.json --plot out.png --markdown RESULTS.md
    python -m benchmarks --quick --readme # rewrite README.md's benchmark section from this run

The plot is written by default (to benchmarks/out/benchmarks.png, or
benchmarks/results.png with --readme); its path is printed. Progress goes to
stderr when it is a terminal, unless --quiet. The exit status is 1 when any
benchmark raised (the others still run and are reported), 2 for a bad
command line or a README without the section's markers.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from types import ModuleType
from typing import Any

from benchmarks.harness import BenchContext, Outcome, Row, discover, run_benchmark
from benchmarks.machine import REPO, machine, machine_lines
from benchmarks.plot import plot_loglog
from benchmarks.progress import BenchProgress, wants_progress
from benchmarks.readme import command_line, readme_section, replace_section
from benchmarks.report import format_table, markdown_table
from benchmarks.targets import Verdict, evaluate, format_targets, markdown_targets

#: where the plot goes when neither --plot nor --readme names a place (relative to the working directory)
DEFAULT_PLOT = Path("benchmarks") / "out" / "benchmarks.png"
#: the README --readme rewrites, and the plot and results file its section shows
README = REPO / "README.md"
README_PLOT = REPO / "benchmarks" / "results.png"
README_RESULTS = REPO / "benchmarks" / "RESULTS.md"


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    """The command line."""
    p = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__.splitlines()[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--quick", action="store_true", help="fewer sizes and runs (the README's table)")
    mode.add_argument("--tiny", action="store_true", help="smallest sizes, two runs: a smoke test")
    p.add_argument("--only", action="append", default=[], metavar="NAME",
                   help="run only this benchmark (repeatable, or a comma list)")
    p.add_argument("--list", action="store_true", help="list the benchmarks and exit")
    p.add_argument("--json", metavar="FILE", help="write every row, the targets and failures as JSON")
    plot = p.add_mutually_exclusive_group()
    plot.add_argument("--plot", metavar="FILE.png",
                      help=f"where to write the log-log plot of cost vs N (default {DEFAULT_PLOT})")
    plot.add_argument("--no-plot", action="store_true", help="do not write the plot")
    p.add_argument("--markdown", metavar="FILE.md", help="write the table, targets and machine as Markdown")
    p.add_argument("--readme", nargs="?", const=str(README), metavar="README.md",
                   help="rewrite the benchmark section of the README (default the repository's) between its "
                        "<!-- benchmarks:start/end --> markers, and write benchmarks/results.png and RESULTS.md")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr (it is off anyway when not a terminal)")
    return p.parse_args(argv)


#: the order of the table: the issues' order, then any other benchmark by name
ORDER = ("physics", "collisions", "md2_load", "sprites", "md2_anim", "ballworld")


def ordered(modules: list[ModuleType]) -> list[ModuleType]:
    """``modules`` in table order (ORDER first, others after by name)."""
    rank = {name: k for k, name in enumerate(ORDER)}
    return sorted(modules, key=lambda m: (rank.get(m.NAME, len(ORDER)), m.NAME))


def select(modules: list[ModuleType], only: list[str]) -> list[ModuleType]:
    """The modules named by ``--only`` (all when empty); an unknown name is a usage error."""
    wanted = [w.strip() for item in only for w in item.split(",") if w.strip()]
    if not wanted:
        return modules
    by_name = {m.NAME: m for m in modules}
    unknown = [w for w in wanted if w not in by_name]
    if unknown:
        raise ValueError(f"unknown benchmark(s) {', '.join(unknown)}; known: {', '.join(by_name)}")
    return [by_name[w] for w in dict.fromkeys(wanted)]


def _jsonable(value: Any) -> Any:
    """numpy scalars and other odd extras as plain JSON values."""
    if hasattr(value, "item"):
        return value.item()
    return str(value)


def write_json(path: str, mode: str, outcomes: list[Outcome], verdicts: list[Verdict], info: dict) -> None:
    """Every row as {"name","variant","n","median_ms","min_ms","max_ms","runs"[,"baseline","ratio"], extras...}."""
    doc = {
        "mode": mode,
        "machine": info,
        "rows": [r.as_dict() for o in outcomes for r in o.rows],
        "failed": [{"name": o.name, "error": o.error} for o in outcomes if o.failed],
        "targets": [{"issue": v.target.issue, "target": v.target.label, "status": v.status, "value": v.value,
                     "detail": v.detail} for v in verdicts],
        "seconds": {o.name: round(o.seconds, 2) for o in outcomes},
    }
    Path(path).write_text(json.dumps(doc, indent=1, default=_jsonable) + "\n")


def markdown_report(mode: str, rows: list[Row], verdicts: list[Verdict], info: dict, wall_s: float,
                    outcomes: list[Outcome]) -> str:
    """The RESULTS.md text: machine, how to rerun, the table, the targets."""
    flag = {"quick": " --quick", "tiny": " --tiny"}.get(mode, "")
    failed = [o for o in outcomes if o.failed]
    lines = [
        "# Benchmark results",
        "",
        f"Latest `python -m benchmarks{flag}` run on this machine ({wall_s:.0f} s wall time; "
        f"commit {info.get('commit')}, {info.get('date')}).",
        "",
        "## Machine",
        "",
        *machine_lines(info),
        "",
        "## How to rerun",
        "",
        "```sh",
        f"{command_line('quick'):<40}  # this file, the README's section, benchmarks/results.png",
        f"{'python -m benchmarks --only collisions':<40}  # one benchmark, full sizes",
        f"{'python -m benchmarks':<40}  # everything, full sizes and runs",
        "```",
        "",
        "Times are medians after warm-up, in milliseconds; \"vs baseline\" is baseline median / this median.",
        "The ballworld rows are one frame (2 fixed steps + camera + HUD + draw) per category, from",
        "`game.profiler`; \"autopilot\" is the scripted player's planning, taken out of \"input\".",
        "The machine is a shared 2-core VM: between runs, medians of the memory-bound and GL rows move",
        "by up to ~2x, so a verdict within that margin of its limit should be rerun before it is trusted.",
        "",
        "## Targets",
        "",
        markdown_targets(verdicts),
        "",
        "## Table",
        "",
        markdown_table(rows),
        "",
    ]
    if failed:
        lines += ["## Failed", ""] + [f"- {o.name}: {o.error}" for o in failed] + [""]
    return "\n".join(lines)


def plot_path(args: argparse.Namespace) -> Path | None:
    """Where this run writes its plot: --plot, else results.png for --readme, else DEFAULT_PLOT; None with --no-plot."""
    if args.no_plot:
        return None
    if args.plot:
        return Path(args.plot)
    return README_PLOT if args.readme else DEFAULT_PLOT


def check_readme(path: str) -> str | None:
    """Why ``path`` cannot take the benchmark section (unreadable, markers wrong), or None when it can."""
    try:
        replace_section(Path(path).read_text(), "")
    except OSError as exc:
        return f"--readme {path}: cannot read it: {exc.strerror or exc}"
    except ValueError as exc:
        return f"--readme {path}: {exc}"
    return None


def run_all(modules: list[ModuleType], ctx: BenchContext, progress: BenchProgress) -> list[Outcome]:
    """Run ``modules`` in order, showing each and its N on ``progress``; failures are reported, not raised."""
    outcomes: list[Outcome] = []
    for module in modules:
        progress.start(f"{module.NAME}")
        outcome = run_benchmark(module, ctx)
        outcomes.append(outcome)
        if outcome.failed:
            progress.write(outcome.traceback or "")
            if not progress.enabled:
                print(outcome.traceback, file=sys.stderr)
        progress.done()
    progress.close()
    return outcomes


def main(argv: list[str] | None = None) -> int:
    """Run the selected benchmarks; returns the exit status."""
    args = parse_args(argv)
    modules = ordered(discover())
    if args.list:
        for m in modules:
            print(f"{m.NAME:<12} {m.DESCRIPTION}")
        return 0
    try:
        modules = select(modules, args.only)
    except ValueError as exc:
        print(f"python -m benchmarks: {exc}", file=sys.stderr)
        return 2
    if args.readme and (problem := check_readme(args.readme)):
        print(f"python -m benchmarks: {problem}", file=sys.stderr)
        return 2
    plot = plot_path(args)
    if plot is not None and not plot.resolve().parent.is_dir() and plot != DEFAULT_PLOT:
        print(f"python -m benchmarks: --plot {plot}: folder {plot.resolve().parent} does not exist", file=sys.stderr)
        return 2
    mode = "tiny" if args.tiny else "quick" if args.quick else "full"
    info = machine() if (args.json or args.markdown or args.readme) else {}  # before the run: the commit measured
    start = time.perf_counter()
    if args.quiet:  # the engine's own bars (e.g. spawning balls) stay off too
        from popecs.loop.progress import set_quiet

        set_quiet(True)
    progress = BenchProgress(len(modules), enabled=wants_progress(sys.stderr, args.quiet))
    ctx = BenchContext(quick=args.quick, tiny=args.tiny, progress=progress)
    outcomes = run_all(modules, ctx, progress)
    wall_s = time.perf_counter() - start
    rows = [r for o in outcomes for r in o.rows]
    verdicts = evaluate(rows)

    print(format_table(rows))
    print()
    print(format_targets(verdicts))
    failed = [o for o in outcomes if o.failed]
    for o in failed:
        print(f"FAILED {o.name}: {o.error}")
    print(f"\n{len(modules)} benchmarks, {len(rows)} rows, {len(failed)} failed, {wall_s:.1f} s ({mode} mode)")

    if args.json:
        write_json(args.json, mode, outcomes, verdicts, info)
    if plot is not None:
        plot.parent.mkdir(parents=True, exist_ok=True)
        plot_loglog(rows, str(plot), title=f"popecs benchmarks ({mode}): median ms vs N, log-log",
                    subtitles={m.NAME: m.DESCRIPTION for m in modules})
        print(f"plot: {plot}")
    markdown = args.markdown or (str(README_RESULTS) if args.readme else None)
    if markdown:
        Path(markdown).write_text(markdown_report(mode, rows, verdicts, info, wall_s, outcomes))
        print(f"markdown: {markdown}")
    if args.readme:
        readme = Path(args.readme)
        plot_link = _relative(plot, readme.resolve().parent) if plot is not None else None
        section = readme_section(mode, rows, verdicts, info, wall_s, plot_link, [(o.name, o.error) for o in failed])
        readme.write_text(replace_section(readme.read_text(), section))
        print(f"readme: {readme} (benchmark section, commit {info.get('commit')})")
    return 1 if failed else 0


def _relative(path: Path, folder: Path) -> str:
    """``path`` relative to ``folder`` in forward slashes (a Markdown link), absolute when it is elsewhere."""
    try:
        return path.resolve().relative_to(folder).as_posix()
    except ValueError:
        return path.resolve().as_posix()


if __name__ == "__main__":
    sys.exit(main())
