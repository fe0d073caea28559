"""Timing primitives shared by every benchmark (medians after warm-up), and running the suite.

A benchmark is a module ``benchmarks/bench_<name>.py`` defining ``NAME``,
``DESCRIPTION`` and ``run(ctx: BenchContext) -> list[Row]``. :func:`discover`
finds them; :func:`run_benchmark` runs one and turns an exception into a
failed :class:`Outcome` instead of ending the whole run.
"""
from __future__ import annotations

import importlib
import pkgutil
import statistics
import time
import traceback
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any
from collections.abc import Callable, Iterable


@dataclass
class Row:
    """One measured line of a benchmark table.

    ``variant`` names the implementation (e.g. "bulk", "per-entity");
    ``baseline`` names the variant this row is compared against (the
    harness fills ``ratio`` = baseline median / this median).
    """

    name: str
    variant: str
    n: int
    median_ms: float
    min_ms: float
    max_ms: float
    runs: int
    baseline: str | None = None
    ratio: float | None = None
    extra: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        """The row as the JSON object `--json` writes."""
        d = {
            "name": self.name,
            "variant": self.variant,
            "n": self.n,
            "median_ms": self.median_ms,
            "min_ms": self.min_ms,
            "max_ms": self.max_ms,
            "runs": self.runs,
        }
        if self.baseline is not None:
            d["baseline"] = self.baseline
            d["ratio"] = self.ratio
        d.update(self.extra)
        return d


@dataclass
class BenchContext:
    """What a benchmark is asked for: how thorough, and at which sizes.

    ``quick`` asks for fewer sizes and runs (the whole `--quick` suite must
    finish in under two minutes on 2 cores); ``tiny`` is for the test that
    keeps benchmarks from rotting (smallest N, one or two runs).
    """

    quick: bool = False
    tiny: bool = False
    progress: Callable[[str], None] = lambda msg: None

    def sizes(self, full: list[int], quick: list[int] | None = None, tiny: list[int] | None = None) -> list[int]:
        """Pick the N values for this mode."""
        if self.tiny:
            return tiny if tiny is not None else [min(full)]
        if self.quick:
            return quick if quick is not None else full
        return full

    def runs(self, full: int = 20, quick: int = 7) -> int:
        """How many timed repetitions to take for one row."""
        if self.tiny:
            return 2
        return quick if self.quick else full

    def warmup(self) -> int:
        """How many untimed repetitions come first."""
        return 1 if self.tiny else 3


def measure(fn: Callable[[], object], *, runs: int, warmup: int = 3,
            setup: Callable[[], object] | None = None) -> tuple[float, float, float, int]:
    """Time ``fn`` ``runs`` times after ``warmup`` calls.

    Returns (median_ms, min_ms, max_ms, runs). ``setup``, when given, runs
    before every call and is not timed.
    """
    for _ in range(warmup):
        if setup is not None:
            setup()
        fn()
    samples = []
    for _ in range(runs):
        if setup is not None:
            setup()
        t0 = time.perf_counter()
        fn()
        samples.append((time.perf_counter() - t0) * 1000.0)
    return summarize(samples)


def summarize(samples: Iterable[float]) -> tuple[float, float, float, int]:
    """(median_ms, min_ms, max_ms, runs) of timings taken elsewhere (e.g. from a profiler)."""
    samples = list(samples)
    if not samples:
        raise ValueError("no timings to summarize")
    return statistics.median(samples), min(samples), max(samples), len(samples)


def row_from_samples(name: str, variant: str, n: int, samples: Iterable[float], *,
                     baseline: str | None = None, **extra: Any) -> Row:
    """A Row from timings (ms) the benchmark collected itself, one per repetition."""
    med, lo, hi, k = summarize(samples)
    return Row(name, variant, n, med, lo, hi, k, baseline=baseline, extra=dict(extra))


def profiler_snapshot(profiler: Any) -> dict[str, float]:
    """Total ms per name that a :class:`popecs.loop.SystemProfiler` holds, keyed by the profiler's own names.

    Reset the profiler before a frame and snapshot it after: the result is
    that frame's cost per system (summed over its fixed steps), named exactly
    as the game and its HUD overlay name them.
    """
    return dict(profiler.totals())


def timed_row(name: str, variant: str, n: int, fn: Callable[[], object], ctx: BenchContext, *,
              runs: int | None = None, setup: Callable[[], object] | None = None,
              baseline: str | None = None, **extra) -> Row:
    """Measure ``fn`` and return it as a Row (ratio filled in later by `compare`)."""
    ctx.progress(f"{name} [{variant}] n={n}")
    med, lo, hi, k = measure(fn, runs=runs or ctx.runs(), warmup=ctx.warmup(), setup=setup)
    return Row(name, variant, n, med, lo, hi, k, baseline=baseline, extra=dict(extra))


def compare(rows: list[Row]) -> list[Row]:
    """Fill ``ratio`` on every row that names a baseline variant measured at the same (name, n)."""
    index = {(r.name, r.variant, r.n): r for r in rows}
    for r in rows:
        if r.baseline is not None:
            base = index.get((r.name, r.baseline, r.n))
            if base is not None and r.median_ms > 0:
                r.ratio = base.median_ms / r.median_ms
    return rows


# -- the suite ------------------------------------------------------------------
@dataclass
class Outcome:
    """What running one benchmark module gave: its rows, or the error that stopped it."""

    name: str
    rows: list[Row]
    seconds: float
    error: str | None = None
    traceback: str | None = None

    @property
    def failed(self) -> bool:
        """Whether the benchmark raised (its rows are then empty)."""
        return self.error is not None


def discover(package: str = "benchmarks") -> list[ModuleType]:
    """Import every ``bench_*`` module of ``package``, sorted by file name."""
    pkg = importlib.import_module(package)
    names = sorted(m.name for m in pkgutil.iter_modules(pkg.__path__) if m.name.startswith("bench_"))
    return [importlib.import_module(f"{package}.{name}") for name in names]


def run_benchmark(module: ModuleType, ctx: BenchContext) -> Outcome:
    """Run one benchmark module; an exception becomes a failed Outcome carrying the error."""
    name = getattr(module, "NAME", module.__name__.rsplit(".", 1)[-1])
    t0 = time.perf_counter()
    try:
        rows = list(module.run(ctx))
        bad = [r for r in rows if not isinstance(r, Row)]
        if bad:
            raise TypeError(f"run() returned {type(bad[0]).__name__}, not Row")
    except Exception as exc:  # noqa: BLE001 - one failing benchmark must not end the run
        return Outcome(name, [], time.perf_counter() - t0, f"{type(exc).__name__}: {exc}", traceback.format_exc())
    return Outcome(name, rows, time.perf_counter() - t0)
