"""popecs benchmarks: one harness (`python -m benchmarks`) over every system.

Each benchmark is a module ``benchmarks/bench_<name>.py`` that defines
``NAME`` (short str), ``DESCRIPTION`` (one line) and
``run(ctx: BenchContext) -> list[Row]``. The harness discovers them, runs
them, prints a table and optionally writes JSON or a log-log plot.
"""
