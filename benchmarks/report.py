"""Tables of benchmark rows (the plot is :mod:`benchmarks.plot`)."""
from __future__ import annotations

from collections.abc import Iterable

from benchmarks.harness import Row


def format_table(rows: Iterable[Row]) -> str:
    """Rows as an aligned text table (ms; ratio = baseline / this, per N)."""
    rows = list(rows)
    header = ["benchmark", "variant", "N", "median ms", "min ms", "max ms", "runs", "vs baseline", "notes"]
    lines = [header]
    for r in rows:
        ratio = f"{r.ratio:.1f}x vs {r.baseline}" if r.ratio is not None else ""
        notes = ", ".join(f"{k}={v}" for k, v in r.extra.items())
        lines.append([r.name, r.variant, f"{r.n:,}", f"{r.median_ms:.3f}", f"{r.min_ms:.3f}", f"{r.max_ms:.3f}",
                      str(r.runs), ratio, notes])
    widths = [max(len(line[i]) for line in lines) for i in range(len(header))]
    out = []
    for k, line in enumerate(lines):
        out.append("  ".join(cell.ljust(widths[i]) if i in (0, 1, 7, 8) else cell.rjust(widths[i])
                             for i, cell in enumerate(line)).rstrip())
        if k == 0:
            out.append("  ".join("-" * w for w in widths))
    return "\n".join(out)


def print_table(rows: Iterable[Row]) -> None:
    """Print :func:`format_table`."""
    print(format_table(rows))


def markdown_table(rows: Iterable[Row]) -> str:
    """Rows as a Markdown table (for the README)."""
    out = ["| benchmark | variant | N | median ms | vs baseline | notes |", "|---|---|---:|---:|---|---|"]
    for r in rows:
        ratio = f"{r.ratio:.1f}x vs {r.baseline}" if r.ratio is not None else ""
        notes = ", ".join(f"{k}={v}" for k, v in r.extra.items())
        out.append(f"| {r.name} | {r.variant} | {r.n:,} | {r.median_ms:.3f} | {ratio} | {notes} |")
    return "\n".join(out)
