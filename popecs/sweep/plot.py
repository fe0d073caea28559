"""A sweep's plot: score and survival distributions per setting (matplotlib, headless).

Two rows of two panels: the score, then the survival (seconds of game
time before game over: the game's clock stops at game over, so a run's
``time`` is how long it survived; a run that never ends survives the
whole run). Left, a violin with a box inside per setting; right, the
settings' histograms over each other. The survival panel's labels say how
many runs of each setting ended in game over.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any
from collections.abc import Sequence

import numpy as np

from popecs.sweep.errors import SweepError
from popecs.sweep.settings import label

#: the formats --plot can write (matplotlib picks the writer by the extension)
FORMATS = (".png", ".svg", ".pdf")


def plot_problem(path: str) -> str | None:
    """Why ``path`` can't be a plot (its extension, or no matplotlib), or None when it can."""
    if Path(path).suffix.lower() not in FORMATS:
        return f"--plot {path}: the format is the extension; expected one of {', '.join(FORMATS)}"
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return f'--plot {path}: plotting needs matplotlib: pip install "popecs[plot]"'
    return None


def _groups(rows: Sequence[dict[str, Any]], settings: Sequence[dict[str, Any]]) -> list[list[dict[str, Any]]]:
    """The rows of each setting, in the settings' order (every setting has the same keys)."""
    names = list(settings[0]) if settings else []
    index = {json.dumps([s[k] for k in names]): i for i, s in enumerate(settings)}
    out: list[list[dict[str, Any]]] = [[] for _ in settings]
    for row in rows:  # bounded by the sweep's runs
        out[index[json.dumps([row[k] for k in names])]].append(row)
    return out


def _panel(axes: Any, data: list[np.ndarray], labels: list[str], what: str, ticks: list[str] | None = None) -> None:
    """A violin+box panel (``ticks`` under each violin) and an overlaid-histogram panel of ``data`` (per setting).

    Both panels start at 0 when every value is >= 0 (scores, seconds). A
    setting whose values are all one number gets its box (a line) and no
    violin, which needs a spread.
    """
    from matplotlib.ticker import MaxNLocator

    violin, hist = axes
    positions = np.arange(1, len(data) + 1)
    colors = [f"C{k % 10}" for k in range(len(data))]
    spread = [k for k, d in enumerate(data) if np.ptp(d) > 0]
    if spread:
        parts = violin.violinplot([data[k] for k in spread], positions=positions[spread], showextrema=False,
                                  widths=0.8)
        for body, k in zip(parts["bodies"], spread, strict=True):
            body.set_facecolor(colors[k])
            body.set_alpha(0.35)
    violin.boxplot(data, positions=positions, widths=0.18, showfliers=False)
    violin.set_xticks(positions, ticks or labels, rotation=15 if len(data) > 3 else 0, fontsize=8)
    violin.set_ylabel(what)
    violin.grid(axis="y", alpha=0.3)
    lo = min(float(d.min()) for d in data)
    hi = max(float(d.max()) for d in data)
    floor = 0.0 if lo >= 0 else lo
    top = hi + 0.05 * max(hi - floor, 1.0)
    violin.set_ylim(floor, top)
    integer = all(np.all(d == np.round(d)) for d in data)
    if integer and hi - floor <= 60:
        bins: Any = np.arange(floor - 0.5, hi + 1.5)
    else:
        bins = np.linspace(floor, top, 31)
    for d, name, color in zip(data, labels, colors, strict=True):
        hist.hist(d, bins=bins, histtype="stepfilled", alpha=0.3, color=color, label=name)
        hist.hist(d, bins=bins, histtype="step", color=color)
    hist.set_xlabel(what)
    hist.set_ylabel("runs")
    hist.yaxis.set_major_locator(MaxNLocator(integer=True))
    hist.legend(fontsize=8)


def plot_sweep(rows: Sequence[dict[str, Any]], settings: Sequence[dict[str, Any]], path: str | Path, *,
               title: str = "") -> Any:
    """Draw the score and survival distributions of each setting of ``settings`` to ``path``; the Figure.

    ``rows`` are a sweep's rows (each with its setting's keys, ``score``,
    ``time`` and ``game_over``).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = _groups(rows, settings)
    if any(not g for g in groups):
        raise SweepError("a setting has no runs to plot")
    labels = [label(s) if s else "default" for s in settings]
    score = [np.array([float(r["score"]) for r in g]) for g in groups]
    survived = [np.array([float(r["time"]) for r in g]) for g in groups]
    over = [sum(bool(r["game_over"]) for r in g) for g in groups]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), width_ratios=(1.1, 1.0), layout="constrained")
    _panel(axes[0], score, labels, "score")
    survival_labels = [f"{name}\ngame over {n}/{len(g)}" for name, n, g in zip(labels, over, groups, strict=True)]
    _panel(axes[1], survived, labels, "seconds survived (game time)", ticks=survival_labels)
    runs = sum(len(g) for g in groups)
    fig.suptitle(title or f"{runs} runs, {len(groups)} settings")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return fig
