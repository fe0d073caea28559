"""The log-log plot of benchmark rows (Pillow): one panel per benchmark, a few lines per panel.

Every piece of text is measured before it is drawn: titles and subtitles
wrap onto more lines instead of running past their panel, the legend is as
wide as its longest name, and a benchmark with more variants than
:data:`MAX_LINES_PER_PANEL` is split over several panels (costliest lines
first), so no panel is a tangle. :func:`plot_loglog` returns a
:class:`PlotLayout` naming every panel and every text's box, which is what
the tests check.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from collections.abc import Iterable

from benchmarks.harness import Row

#: at most this many lines (variants) in one panel; more are split over more panels
MAX_LINES_PER_PANEL = 5

PALETTE = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75),
           (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207)]

Box = tuple[int, int, int, int]
Series = dict[str, list[tuple[int, float]]]


@dataclass
class PanelSpec:
    """One panel: its benchmark, its title and subtitle, and the lines (variant -> sorted (N, ms)) it shows."""

    name: str
    title: str
    subtitle: str
    variants: Series


@dataclass
class PlotLayout:
    """What :func:`plot_loglog` drew: the image size, each panel's box, and every text with its box."""

    size: tuple[int, int]
    panels: list[tuple[PanelSpec, Box]] = field(default_factory=list)
    #: (text, its bounding box, the box it must stay inside)
    texts: list[tuple[str, Box, Box]] = field(default_factory=list)


def _font(size: int):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size)
    except (TypeError, OSError):  # Pillow without FreeType: the small bitmap font
        return ImageFont.load_default()


def series(rows: Iterable[Row]) -> dict[str, Series]:
    """benchmark -> variant -> sorted (N, median ms), for rows with N > 0 (log axes)."""
    out: dict[str, Series] = {}
    for r in rows:
        if r.n > 0 and r.median_ms > 0 and math.isfinite(r.median_ms):
            out.setdefault(r.name, {}).setdefault(r.variant, []).append((r.n, r.median_ms))
    for variants in out.values():
        for pts in variants.values():
            pts.sort()
    return out


def split_panels(data: dict[str, Series], subtitles: dict[str, str],
                 max_lines: int = MAX_LINES_PER_PANEL) -> list[PanelSpec]:
    """One PanelSpec per benchmark, or several (costliest lines first, near-equal shares) when it has many lines."""
    panels = []
    for name, variants in data.items():
        subtitle = subtitles.get(name, "")
        if len(variants) <= max_lines:
            panels.append(PanelSpec(name, name, subtitle, variants))
            continue
        by_cost = sorted(variants, key=lambda v: -max(m for _, m in variants[v]))
        parts = math.ceil(len(by_cost) / max_lines)
        share = math.ceil(len(by_cost) / parts)
        for k in range(parts):
            chunk = by_cost[k * share:(k + 1) * share]
            which = "costliest" if k == 0 else "cheapest" if k == parts - 1 else "middle"
            panels.append(PanelSpec(name, f"{name} ({k + 1} of {parts}: the {which} {len(chunk)} of "
                                          f"{len(by_cost)} lines)", subtitle, {v: variants[v] for v in chunk}))
    return panels


def wrap(draw, text: str, font, width: float) -> list[str]:
    """``text`` broken at spaces into lines no wider than ``width`` (a single over-long word is cut to fit)."""
    lines: list[str] = []
    current = ""
    for word in text.split():
        candidate = f"{current} {word}" if current else word
        if draw.textlength(candidate, font=font) <= width:
            current = candidate
            continue
        if current:
            lines.append(current)
        while draw.textlength(word, font=font) > width and len(word) > 1:
            cut = len(word) - 1
            while cut > 1 and draw.textlength(word[:cut], font=font) > width:
                cut -= 1
            lines.append(word[:cut])
            word = word[cut:]
        current = word
    if current:
        lines.append(current)
    return lines


class _Canvas:
    """An ImageDraw that records the box of every text it draws, and the box that text must stay in."""

    def __init__(self, draw, layout: PlotLayout) -> None:
        self.draw = draw
        self.layout = layout

    def text(self, xy, text: str, font, within: Box, **kw) -> Box:
        self.draw.text(xy, text, font=font, **kw)
        bbox = tuple(int(v) for v in self.draw.textbbox(xy, text, font=font, anchor=kw.get("anchor")))
        self.layout.texts.append((text, bbox, within))
        return bbox

    def lines(self, x: int, y: int, lines: list[str], font, line_height: int, within: Box, fill) -> int:
        """Draw ``lines`` top-down from (x, y); returns the y below the last one."""
        for line in lines:
            self.text((x, y), line, font, within, fill=fill)
            y += line_height
        return y


def _panel(canvas: _Canvas, box: Box, spec: PanelSpec, fonts: tuple) -> None:
    """One panel: title and subtitle wrapped to the panel's width, log-log axes, lines, and a legend that fits."""
    big, small = fonts
    draw = canvas.draw
    bx0, by0, bx1, by1 = box
    inner = bx1 - bx0 - 20
    y = canvas.lines(bx0 + 10, by0 + 4, wrap(draw, spec.title, big, inner), big, 22, box, "black")
    y = canvas.lines(bx0 + 10, y + 2, wrap(draw, spec.subtitle, small, inner), small, 16, box, (90, 90, 90))
    legend_w = 52 + max(draw.textlength(v, font=small) for v in spec.variants)
    left, top, right, bottom = bx0 + 78, y + 12, int(bx1 - 10 - legend_w), by1 - 40
    ns = [n for pts in spec.variants.values() for n, _ in pts]
    ms = [m for pts in spec.variants.values() for _, m in pts]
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
        canvas.text((x, bottom + 6), f"{10**e:,}", small, box, fill="black", anchor="ma")
    for e in range(y0, y1 + 1):
        _, yy = to_px(10**x0, 10**e)
        draw.line([(left, yy), (right, yy)], fill=(225, 225, 225))
        canvas.text((left - 6, yy), f"{10.0**e:g} ms", small, box, fill="black", anchor="rm")
    # reference slopes from the cheapest first point: a series parallel to "N^2" grows quadratically
    n_ref, m_ref = min((pts[0] for pts in spec.variants.values()), key=lambda p: p[1])
    for slope, label in ((1, "N"), (2, "N^2")):
        n_end = min(10.0**x1, n_ref * (10.0**y1 / m_ref) ** (1 / slope))  # clip where it leaves the panel
        if n_end <= n_ref:
            continue
        a, b = to_px(n_ref, m_ref), to_px(n_end, m_ref * (n_end / n_ref) ** slope)
        draw.line([a, b], fill=(170, 170, 170), width=1)
        canvas.text((b[0] - 4, b[1] + 2), label, small, box, fill=(140, 140, 140), anchor="ra")
    draw.rectangle([left, top, right, bottom], outline="black")
    for k, (variant, pts) in enumerate(spec.variants.items()):
        colour = PALETTE[k % len(PALETTE)]
        px = [to_px(n, m) for n, m in pts]
        if len(px) > 1:
            draw.line(px, fill=colour, width=3)
        for x, yy in px:
            draw.ellipse([x - 4, yy - 4, x + 4, yy + 4], fill=colour)
        ly = top + 20 * k
        draw.line([(right + 12, ly + 8), (right + 34, ly + 8)], fill=colour, width=4)
        canvas.text((right + 40, ly), variant, small, box, fill="black")


def plot_loglog(rows: Iterable[Row], path: str, *, title: str = "median ms vs N (log-log)",
                subtitles: dict[str, str] | None = None, columns: int = 2,
                panel: tuple[int, int] = (760, 460), max_lines: int = MAX_LINES_PER_PANEL) -> PlotLayout:
    """Cost against N on log-log axes, drawn with Pillow into the PNG at ``path``; returns what was drawn.

    One panel per benchmark and one line per variant, at most ``max_lines``
    lines a panel. Grey reference lines have slope 1 (linear) and 2
    (quadratic). Rows with N = 0 cannot be placed on a log axis and are left
    out (the panel's subtitle says so).
    """
    from PIL import Image, ImageDraw

    rows = list(rows)
    subtitles = dict(subtitles or {})
    for name in {r.name for r in rows if r.n <= 0}:
        subtitles[name] = "[N=0 not shown] " + subtitles.get(name, "")
    specs = split_panels(series(rows), subtitles, max_lines)
    cols = max(1, min(columns, len(specs)))
    nrows = max(1, math.ceil(len(specs) / cols))
    pw, ph = panel
    width = pw * cols
    fonts = (_font(18), _font(13))
    title_font = _font(20)
    probe = ImageDraw.Draw(Image.new("RGB", (1, 1)))
    title_lines = wrap(probe, title, title_font, width - 24)
    head = 16 + 26 * len(title_lines)
    img = Image.new("RGB", (width, ph * nrows + head), "white")
    layout = PlotLayout(img.size)
    canvas = _Canvas(ImageDraw.Draw(img), layout)
    canvas.lines(12, 10, title_lines, title_font, 26, (0, 0, width, head), "black")
    if not specs:
        canvas.text((12, head + 10), "no data", fonts[0], (0, 0, *img.size), fill="black")
    for k, spec in enumerate(specs):
        c, r = k % cols, k // cols
        box = (c * pw, head + r * ph, (c + 1) * pw, head + (r + 1) * ph)
        _panel(canvas, box, spec, fonts)
        layout.panels.append((spec, box))
    img.save(path)
    return layout
