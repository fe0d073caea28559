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


PALETTE = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75),
           (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207), (0, 0, 128), (128, 0, 0),
           (0, 100, 0), (255, 0, 255)]


def _font(size: int):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size)
    except (TypeError, OSError):  # Pillow without FreeType: the small bitmap font
        return ImageFont.load_default()


def _series(rows: Iterable[Row]) -> dict[str, dict[str, list[tuple[int, float]]]]:
    """benchmark -> variant -> sorted (N, median ms), for rows with N > 0 (log axes)."""
    out: dict[str, dict[str, list[tuple[int, float]]]] = {}
    for r in rows:
        if r.n > 0 and r.median_ms > 0 and math.isfinite(r.median_ms):
            out.setdefault(r.name, {}).setdefault(r.variant, []).append((r.n, r.median_ms))
    for variants in out.values():
        for pts in variants.values():
            pts.sort()
    return out


def _panel(draw, box: tuple[int, int, int, int], title: str, subtitle: str,
           variants: dict[str, list[tuple[int, float]]], fonts: tuple) -> None:
    """One benchmark's log-log panel inside ``box`` (left, top, right, bottom), legend on its right."""
    big, small = fonts
    bx0, by0, bx1, by1 = box
    draw.text((bx0 + 10, by0 + 4), title, fill="black", font=big)
    while subtitle and draw.textlength(subtitle, font=small) > bx1 - bx0 - 20:
        subtitle = subtitle[:-2].rstrip() + "…"
    draw.text((bx0 + 10, by0 + 26), subtitle, fill=(90, 90, 90), font=small)
    left, top, right, bottom = bx0 + 78, by0 + 52, bx1 - 190, by1 - 40
    ns = [n for pts in variants.values() for n, _ in pts]
    ms = [m for pts in variants.values() for _, m in pts]
    x0, x1 = math.floor(math.log10(min(ns)) + 1e-9), math.ceil(math.log10(max(ns)) - 1e-9)
    y0, y1 = math.floor(math.log10(min(ms)) + 1e-9), math.ceil(math.log10(max(ms)) - 1e-9)
    x1, y1 = max(x1, x0 + 1), max(y1, y0 + 1)

    def to_px(n: float, m: float) -> tuple[float, float]:
        fx = (math.log10(n) - x0) / (x1 - x0)
        fy = (math.log10(m) - y0) / (y1 - y0)
        return left + fx * (right - left), bottom - fy * (bottom - top)

    for e in range(x0, x1 + 1):
        x, _ = to_px(10**e, 10**y0)
        draw.line([(x, top), (x, bottom)], fill=(225, 225, 225))
        draw.text((x, bottom + 6), f"{10**e:,}", fill="black", font=small, anchor="ma")
    for e in range(y0, y1 + 1):
        _, y = to_px(10**x0, 10**e)
        draw.line([(left, y), (right, y)], fill=(225, 225, 225))
        draw.text((left - 6, y), f"{10.0**e:g} ms", fill="black", font=small, anchor="rm")
    # reference slopes from the cheapest first point: a series parallel to "N^2" grows quadratically
    n_ref, m_ref = min((pts[0] for pts in variants.values()), key=lambda p: p[1])
    for slope, label in ((1, "N"), (2, "N^2")):
        n_end = min(10.0**x1, n_ref * (10.0**y1 / m_ref) ** (1 / slope))  # clip where it leaves the panel
        if n_end <= n_ref:
            continue
        a, b = to_px(n_ref, m_ref), to_px(n_end, m_ref * (n_end / n_ref) ** slope)
        draw.line([a, b], fill=(170, 170, 170), width=1)
        draw.text((b[0] - 4, b[1] + 2), label, fill=(140, 140, 140), font=small, anchor="ra")
    draw.rectangle([left, top, right, bottom], outline="black")
    for k, (variant, pts) in enumerate(variants.items()):
        colour = PALETTE[k % len(PALETTE)]
        px = [to_px(n, m) for n, m in pts]
        if len(px) > 1:
            draw.line(px, fill=colour, width=3)
        for x, y in px:
            draw.ellipse([x - 4, y - 4, x + 4, y + 4], fill=colour)
        ly = top + 18 * k
        draw.line([(right + 12, ly + 8), (right + 34, ly + 8)], fill=colour, width=4)
        draw.text((right + 40, ly), variant, fill="black", font=small)


def plot_loglog(rows: Iterable[Row], path: str, *, title: str = "median ms vs N (log-log)",
                subtitles: dict[str, str] | None = None, columns: int = 2,
                panel: tuple[int, int] = (760, 460)) -> None:
    """Cost against N on log-log axes, one panel per benchmark, one line per variant, drawn with Pillow.

    Grey reference lines have slope 1 (linear) and 2 (quadratic). Rows with
    N = 0 cannot be placed on a log axis and are left out.
    """
    from PIL import Image, ImageDraw

    rows = list(rows)
    data = _series(rows)
    subtitles = dict(subtitles or {})
    for name in {r.name for r in rows if r.n <= 0}:
        subtitles[name] = "[N=0 not shown] " + subtitles.get(name, "")
    cols = max(1, min(columns, len(data)))
    nrows = max(1, math.ceil(len(data) / cols))
    pw, ph = panel
    img = Image.new("RGB", (pw * cols, ph * nrows + 40), "white")
    draw = ImageDraw.Draw(img)
    fonts = (_font(18), _font(13))
    draw.text((12, 10), title, fill="black", font=_font(20))
    if not data:
        draw.text((12, 50), "no data", fill="black", font=fonts[0])
    for k, (name, variants) in enumerate(data.items()):
        c, r = k % cols, k // cols
        box = (c * pw, 40 + r * ph, (c + 1) * pw, 40 + (r + 1) * ph)
        _panel(draw, box, name, subtitles.get(name, ""), variants, fonts)
    img.save(path)
