"""`python -m benchmarks`: run every benchmark, print a table and the targets, optionally write JSON and a plot.

    python -m benchmarks                  # every benchmark, full sizes
    python -m benchmarks --quick          # fewer sizes and runs (under two minutes on 2 cores)
    python -m benchmarks --tiny           # smallest sizes, for the smoke test
    python -m benchmarks --only physics --only sprites,md2_load
    python -m benchmarks --quick --json out.json --plot out.png --markdown RESULTS.md

The exit status is 1 when any benchmark raised (the others still run and
are reported), 2 for a bad command line.
"""
from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import time
from pathlib import Path
from types import ModuleType
from typing import Any, TextIO

from benchmarks.harness import BenchContext, Outcome, Row, discover, run_benchmark
from benchmarks.report import format_table, markdown_table, plot_loglog
from benchmarks.targets import Verdict, evaluate, format_targets, markdown_targets


class Progress:
    """The progress line on stderr: elapsed time, which benchmark, what it is measuring."""

    def __init__(self, stream: TextIO = sys.stderr) -> None:
        self.stream = stream
        self.start = time.perf_counter()
        self.prefix = ""

    def __call__(self, message: str) -> None:
        elapsed = time.perf_counter() - self.start
        print(f"[{elapsed:6.1f}s] {self.prefix}{message}", file=self.stream, flush=True)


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
    p.add_argument("--plot", metavar="FILE.png", help="cost vs N on log-log axes, one panel per benchmark")
    p.add_argument("--markdown", metavar="FILE.md", help="write the table, targets and machine as Markdown")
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


def machine() -> dict[str, Any]:
    """What ran the benchmarks: CPU model, core count, Python, numpy, GL renderer."""
    import os

    import numpy

    info: dict[str, Any] = {"cores": os.cpu_count(), "python": platform.python_version(),
                            "numpy": numpy.__version__, "platform": platform.platform()}
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, timeout=5).stdout
        info["cpu"] = next((ln.split(":", 1)[1].strip() for ln in out.splitlines() if ln.startswith("Model name")),
                           platform.processor())
    except (OSError, subprocess.SubprocessError):
        info["cpu"] = platform.processor()
    try:
        info["commit"] = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                                        timeout=5).stdout.strip() or None
    except (OSError, subprocess.SubprocessError):
        info["commit"] = None
    info["date"] = time.strftime("%Y-%m-%d %H:%M %Z")
    try:
        from popecs.render import create_headless

        target = create_headless(8, 8)
        info["gl"] = f"{target.ctx.info['GL_RENDERER']} ({target.ctx.info['GL_VERSION']})"
        target.release()
    except Exception as exc:  # noqa: BLE001 - the description is best effort
        info["gl"] = f"unavailable: {exc}"
    return info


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
        f"- CPU: {info.get('cpu')} — {info.get('cores')} cores, no GPU",
        f"- GL: {info.get('gl')} (Mesa llvmpipe software rendering, headless EGL)",
        f"- Python {info.get('python')}, numpy {info.get('numpy')}, {info.get('platform')}",
        "",
        "## How to rerun",
        "",
        "```sh",
        "python -m benchmarks --quick --markdown benchmarks/RESULTS.md --json results.json --plot results.png",
        "python -m benchmarks --only collisions        # one benchmark, full sizes",
        "python -m benchmarks                          # everything, full sizes and runs",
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
    mode = "tiny" if args.tiny else "quick" if args.quick else "full"
    progress = Progress()
    ctx = BenchContext(quick=args.quick, tiny=args.tiny, progress=progress)
    outcomes: list[Outcome] = []
    for k, module in enumerate(modules, 1):
        progress.prefix = f"{k}/{len(modules)} "
        progress(f"{module.NAME}: {module.DESCRIPTION}")
        outcome = run_benchmark(module, ctx)
        outcomes.append(outcome)
        if outcome.failed:
            print(outcome.traceback, file=sys.stderr)
            progress(f"{module.NAME} FAILED: {outcome.error}")
        else:
            progress(f"{module.NAME} done in {outcome.seconds:.1f} s ({len(outcome.rows)} rows)")
    progress.prefix = ""
    wall_s = time.perf_counter() - progress.start
    rows = [r for o in outcomes for r in o.rows]
    verdicts = evaluate(rows)

    print(format_table(rows))
    print()
    print(format_targets(verdicts))
    failed = [o for o in outcomes if o.failed]
    for o in failed:
        print(f"FAILED {o.name}: {o.error}")
    print(f"\n{len(modules)} benchmarks, {len(rows)} rows, {len(failed)} failed, {wall_s:.1f} s ({mode} mode)")

    info = machine() if (args.json or args.markdown) else {}
    if args.json:
        write_json(args.json, mode, outcomes, verdicts, info)
    if args.plot:
        subtitles = {m.NAME: m.DESCRIPTION[:90] for m in modules}
        plot_loglog(rows, args.plot, title=f"popecs benchmarks ({mode}): median ms vs N, log-log",
                    subtitles=subtitles)
    if args.markdown:
        Path(args.markdown).write_text(markdown_report(mode, rows, verdicts, info, wall_s, outcomes))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
