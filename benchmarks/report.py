"""Tables and plots of benchmark rows."""
from __future__ import annotations

import math
from typing import Iterable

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


def plot_loglog(rows: Iterable[Row], path: str, width: int = 1000, height: int = 700) -> None:
    """Cost against N on log-log axes, one line per (benchmark, variant), drawn with Pillow."""
    from PIL import Image, ImageDraw

    series: dict[tuple[str, str], list[tuple[int, float]]] = {}
    for r in rows:
        if r.n > 0 and r.median_ms > 0:
            series.setdefault((r.name, r.variant), []).append((r.n, r.median_ms))
    img = Image.new("RGB", (width, height), "white")
    draw = ImageDraw.Draw(img)
    left, right, top, bottom = 80, width - 300, 30, height - 60
    if not series:
        draw.text((left, top), "no data", fill="black")
        img.save(path)
        return
    ns = [n for pts in series.values() for n, _ in pts]
    ms = [m for pts in series.values() for _, m in pts]
    x0, x1 = math.floor(math.log10(min(ns))), math.ceil(math.log10(max(ns)) + 1e-9)
    y0, y1 = math.floor(math.log10(min(ms))), math.ceil(math.log10(max(ms)) + 1e-9)
    x1, y1 = max(x1, x0 + 1), max(y1, y0 + 1)

    def to_px(n: float, m: float) -> tuple[float, float]:
        fx = (math.log10(n) - x0) / (x1 - x0)
        fy = (math.log10(m) - y0) / (y1 - y0)
        return left + fx * (right - left), bottom - fy * (bottom - top)

    for e in range(x0, x1 + 1):
        x, _ = to_px(10**e, 10**y0)
        draw.line([(x, top), (x, bottom)], fill=(225, 225, 225))
        draw.text((x - 10, bottom + 8), f"1e{e}", fill="black")
    for e in range(y0, y1 + 1):
        _, y = to_px(10**x0, 10**e)
        draw.line([(left, y), (right, y)], fill=(225, 225, 225))
        draw.text((10, y - 6), f"{10.0**e:g} ms", fill="black")
    # reference slopes: linear and quadratic, from the lower-left corner
    for slope, label in ((1, "slope 1 (linear)"), (2, "slope 2 (quadratic)")):
        a = to_px(10**x0, 10**y0)
        b = to_px(10 ** (x0 + (y1 - y0) / slope), 10**y1)
        draw.line([a, b], fill=(190, 190, 190), width=1)
        draw.text((b[0] + 4, b[1]), label, fill=(150, 150, 150))
    draw.rectangle([left, top, right, bottom], outline="black")
    draw.text((left, height - 30), "N (log)", fill="black")
    palette = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75),
               (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207)]
    for k, ((name, variant), pts) in enumerate(sorted(series.items())):
        colour = palette[k % len(palette)]
        pts = sorted(pts)
        px = [to_px(n, m) for n, m in pts]
        if len(px) > 1:
            draw.line(px, fill=colour, width=2)
        for x, y in px:
            draw.ellipse([x - 3, y - 3, x + 3, y + 3], fill=colour)
        ly = top + 14 * k
        draw.line([(right + 15, ly + 6), (right + 35, ly + 6)], fill=colour, width=3)
        draw.text((right + 40, ly), f"{name} / {variant}", fill="black")
    img.save(path)
