"""The performance targets of issues 2-5 as data, and their evaluation against benchmark rows.

Each :class:`Target` names the row(s) it reads (benchmark, variant, N) and
one of four kinds of check:

- ``max_ms``: the row's median is below ``limit`` ms;
- ``min_ratio``: the row's ratio to its baseline is at least ``limit``;
- ``scaling``: the cost per item at ``n`` is at most ``limit`` times the
  cost per item at ``n_from`` (1.0 = linear; the log-log slope is shown);
- ``max_extra``: the row's ``extra[key]`` (e.g. draw calls) is at most ``limit``.

A target's ``n`` may be None (the row at any N: a game's row is at the N
of bodies it has) and its ``variant`` a pattern (``"*"``, ``"frame/*"``,
fnmatch): ``max_ms`` and ``max_extra`` then check every matching row and
report the worst, so one target covers rows that do not exist yet (every
game of the gallery, see :func:`game_frame`).

:func:`evaluate` gives one :class:`Verdict` per target: met, missed (and by
how much) or not measured (the run had no such row: ``--tiny``, ``--only``,
or a failed benchmark).
"""
from __future__ import annotations

import fnmatch
import math
from dataclasses import dataclass
from collections.abc import Iterable

from benchmarks.harness import Row


@dataclass(frozen=True)
class Target:
    """One target from an issue: which row, which check, which limit."""

    issue: int
    label: str
    kind: str            # "max_ms" | "min_ratio" | "scaling" | "max_extra"
    name: str            # benchmark NAME
    variant: str         # a name, or an fnmatch pattern ("*") for every matching row
    n: int | None        # None: the row at any N
    limit: float
    n_from: int | None = None   # scaling: the smaller N
    key: str | None = None      # max_extra: which extra field


#: the most CPU ms a game's frame may take: its steps of 1/60 s + drawing, headless (issue 14: 60 fps)
GAME_FRAME_MS = 16.0


def game_frame(game: str) -> Target:
    """Issue 14's target for one game of the gallery: its bench_games frame (any N of bodies) < 16 ms."""
    return Target(14, f"games: one {game} frame, normal critter counts, steps + drawing < {GAME_FRAME_MS:g} ms",
                  "max_ms", "games", game, None, GAME_FRAME_MS)


TARGETS: tuple[Target, ...] = (
    Target(2, "physics: 10k bodies < 1 ms/step", "max_ms", "physics", "bulk", 10_000, 1.0),
    Target(2, "physics: >= 20x vs per-entity at 10k", "min_ratio", "physics", "bulk", 10_000, 20.0),
    Target(2, "physics: cost/body at 100k <= 1.5x that at 10k", "scaling", "physics", "bulk", 100_000, 1.5,
           n_from=10_000),
    Target(3, "collisions: 10k bodies < 3 ms/step", "max_ms", "collisions", "bulk", 10_000, 3.0),
    Target(3, "collisions: 100k bodies < 40 ms/step", "max_ms", "collisions", "bulk", 100_000, 40.0),
    Target(3, "collisions: near-linear (cost/body at 100k <= 1.5x that at 10k)", "scaling", "collisions", "bulk",
           100_000, 1.5, n_from=10_000),
    Target(4, "md2 load (512 frames): >= 20x vs per-vertex", "min_ratio", "md2_load", "bulk", 512, 20.0),
    Target(5, "sprites: 10k circles update+draw >= 3x vs per-entity", "min_ratio", "sprites", "instanced",
           10_000, 3.0),
    Target(5, "sprites: 10k circles update+draw < 33.3 ms (30 fps)", "max_ms", "sprites", "instanced",
           10_000, 1000.0 / 30.0),
    Target(5, "md2: 1000 animated critters in 1 draw call", "max_extra", "md2_anim", "gpu-instanced", 1000, 1.0,
           key="draw_calls"),
    Target(12, "rules: a bulk Ball-Ball enter+stay rule at 10k adds <= 0.5 ms/step", "max_extra", "rules", "bulk",
           10_000, 0.5, key="added_ms"),
    Target(12, "md2 animation step: 1,000 critters <= 0.3 ms", "max_ms", "md2_anim", "step-bulk", 1_000, 0.3),
    Target(12, "md2 animation step: 10,000 critters <= 2 ms", "max_ms", "md2_anim", "step-bulk", 10_000, 2.0),
    Target(12, "render packing: 100k bodies, 20% in view <= 5 ms", "max_ms", "render_pack", "culled", 100_000, 5.0),
    Target(12, "flush: 1,000 deletes + 1,000 spawns at 100k bodies <= 2 ms", "max_ms", "lifecycle", "flush/bulk",
           100_000, 2.0),
    Target(12, "ballworld --balls 100000: first step <= 2 s", "max_ms", "lifecycle", "startup/game", 100_000, 2000.0),
    Target(12, "physics + collisions vs pymunk Space.step at 1k: at least as fast", "min_ratio", "peers", "popecs",
           1_000, 1.0),
    Target(12, "physics + collisions vs pymunk Space.step at 10k: >= 2x", "min_ratio", "peers", "popecs",
           10_000, 2.0),
    Target(12, "physics + collisions vs pymunk Space.step at 100k: >= 3x", "min_ratio", "peers", "popecs",
           100_000, 3.0),
    Target(12, "physics + collisions at 100k discs <= 12 ms (room for a 25 ms Ballworld step)", "max_ms", "peers",
           "popecs", 100_000, 12.0),
    Target(12, "collisions: broadphase + narrowphase at 100k discs <= 6 ms", "max_extra", "peers", "popecs",
           100_000, 6.0, key="detect_ms"),
    Target(12, "ballworld: a whole step with 100k balls (autopilot included) <= 25 ms", "max_ms", "ballworld", "step",
           100_000, 25.0),
    Target(12, "piles: 10 balls stacked 10 s on the floor, every overlap <= 5% of the radius sum", "max_extra",
           "piles", "stack/iterated", 10, 0.05, key="overlap"),
    Target(12, "piles: 10 balls stacked 10 s on a wall, every overlap <= 5% of the radius sum", "max_extra",
           "piles", "stack-wall/iterated", 10, 0.05, key="overlap"),
    Target(12, "piles: a 60-ball pile, 10 s, every overlap <= 5% of the radius sum", "max_extra", "piles",
           "pile/iterated", 60, 0.05, key="overlap"),
    Target(12, "piles: a 60-ball pile on a wall, 10 s, every overlap <= 5% of the radius sum", "max_extra", "piles",
           "pile-wall/iterated", 60, 0.05, key="overlap"),
    Target(12, "piles: an elastic gas drifts <= 1% in kinetic energy over 10 s", "max_extra", "piles",
           "gas/iterated", 300, 0.01, key="drift"),
    Target(12, "piles: isolated pairs still exact (momentum, relative error <= 1e-12)", "max_extra", "piles",
           "pairs/iterated", 2, 1e-12, key="momentum_error"),
    Target(12, "piles: isolated pairs still exact (energy at bounciness 1, relative error <= 1e-12)", "max_extra",
           "piles", "pairs/iterated", 2, 1e-12, key="energy_error"),
    Target(13, "listeners: 10k car / spaceship / cursor bodies <= 1 ms/step", "max_ms", "listeners", "bulk",
           10_000, 1.0),
    Target(13, "forces: 10k seekers toward a player <= 0.5 ms/step", "max_ms", "forces", "seek/player", 10_000, 0.5),
    Target(13, "sprites: a frame of 10k composite sprites (3 prefabs) in 1 draw call", "max_extra", "composites",
           "parts-table", 10_000, 1.0, key="draw_calls"),
    Target(13, "bullets: 10k shots in flight (physics + collisions + armed system) <= 1 ms/step", "max_ms", "bullets",
           "bulk", 10_000, 1.0),
    # issue 14: one line per game (game_frame), and one target over every game bench_games finds
    game_frame("ballworld"),
    game_frame("arena"),
    game_frame("toolkit"),
    game_frame("picknpop"),
    game_frame("dambuilder"),
    game_frame("spacewar"),
    game_frame("worms"),
    game_frame("airhockey"),
    Target(14, f"games: every game's frame (each bench_games row) < {GAME_FRAME_MS:g} ms", "max_ms", "games", "*",
           None, GAME_FRAME_MS),
    Target(15, "md2 load (512 frames, ~1,100 strips/fans): >= 20x vs per-vertex", "min_ratio", "md2_load", "bulk",
           512, 20.0),
    Target(15, "md2 load: every file of ../shared/md2/models >= 20x vs vgio 1.3", "min_ratio", "md2_load",
           "folder/popecs", None, 20.0),
    Target(15, "md3: 100 animated players with weapons in <= 3 draws per surface", "max_extra", "md3_draw",
           "gpu-instanced", 100, 3.0, key="draws_per_surface"),
    Target(15, "md3: a three-part player (each real one in ../shared/md3) loads in <= 20 ms", "max_ms", "md3_load",
           "player/*", None, 20.0),
    Target(16, "envs: one Ballworld env step costs at most 1.2x its 4 engine steps (K = 1, random actions)",
           "min_ratio", "envs", "env.step", 1, 1 / 1.2),
    Target(16, "envs: Ballworld make_vec, 4096 worlds, random actions >= 1,000,000 env-steps/s (a step <= 4.096 ms)",
           "max_ms", "envs", "batch", 4096, 4.096),
    Target(16, "envs: make_vec of 1 world no more than 1.5x slower than one PopEnv", "min_ratio", "envs", "batch", 1,
           1.0 / 1.5),
)


@dataclass(frozen=True)
class Verdict:
    """The outcome of one target: ``status`` is "met", "missed" or "not measured"."""

    target: Target
    status: str
    value: float | None
    detail: str

    @property
    def text(self) -> str:
        """"met (...)", "missed by X (...)" or "not measured (...)"."""
        return f"{self.status} ({self.detail})" if self.status != "missed" else self.detail


def _matches(row: Row, name: str, variant: str, n: int | None) -> bool:
    return row.name == name and fnmatch.fnmatchcase(row.variant, variant) and (n is None or row.n == n)


def _find(rows: Iterable[Row], name: str, variant: str, n: int | None) -> Row | None:
    return next((r for r in rows if _matches(r, name, variant, n)), None)


def _at(n: int | None) -> str:
    return f" at N={n:,}" if n is not None else ""


def _worst(target: Target, rows: list[Row]) -> tuple[Row | None, str]:
    """The row a target checks, and (for a pattern matching several) which of how many it was."""
    found = [r for r in rows if _matches(r, target.name, target.variant, target.n)]
    if len(found) <= 1 or target.kind not in ("max_ms", "max_extra"):
        return (found[0] if found else None), ""
    if target.kind == "max_ms":
        row = max(found, key=lambda r: r.median_ms)
    else:
        row = max(found, key=lambda r: float(r.extra.get(target.key or "", float("-inf"))))
    return row, f"; worst of {len(found)}: {row.variant}"


def evaluate_one(target: Target, rows: list[Row]) -> Verdict:
    """Check one target against the rows of a run (the worst matching row, for a pattern)."""
    t = target
    row, which = _worst(t, rows)
    if row is None:
        return Verdict(t, "not measured", None, f"no {t.name}/{t.variant} row{_at(t.n)}")
    if t.kind == "max_ms":
        v = row.median_ms
        ok = v < t.limit
        miss = f"missed by {v - t.limit:.2f} ms ({(v / t.limit - 1) * 100:.0f}% over)"
        detail = f"{v:.3f} ms vs < {t.limit:.4g} ms"
    elif t.kind == "min_ratio":
        v = row.ratio
        if v is None:
            return Verdict(t, "not measured", None, f"no {row.baseline or 'baseline'} row to compare{_at(t.n)}")
        ok = v >= t.limit
        miss = f"missed by {t.limit - v:.1f}x ({(1 - v / t.limit) * 100:.0f}% short)"
        detail = f"{v:.1f}x vs >= {t.limit:g}x {row.baseline}"
    elif t.kind == "scaling":
        if t.n is None:
            raise ValueError(f"a scaling target needs its n, in {t.label!r}")
        base = _find(rows, t.name, t.variant, t.n_from or 0)
        if base is None or base.median_ms <= 0:
            return Verdict(t, "not measured", None, f"no {t.name}/{t.variant} row{_at(t.n_from)}")
        v = (row.median_ms / row.n) / (base.median_ms / base.n)
        slope = math.log(row.median_ms / base.median_ms) / math.log(row.n / base.n)
        ok = v <= t.limit
        miss = f"missed by {v - t.limit:.2f}x ({(v / t.limit - 1) * 100:.0f}% over)"
        detail = f"{v:.2f}x per item, log-log slope {slope:.2f}, vs <= {t.limit:g}x"
    elif t.kind == "max_extra":
        raw = row.extra.get(t.key or "")
        if raw is None:
            return Verdict(t, "not measured", None, f"row has no {t.key!r}")
        v = float(raw)
        ok = v <= t.limit
        miss = f"missed by {v - t.limit:g} {t.key}"
        detail = f"{t.key}={v:g} vs <= {t.limit:g}"
    else:
        raise ValueError(f"unknown target kind {t.kind!r} in {t.label!r}")
    detail += which
    return Verdict(t, "met" if ok else "missed", float(v), detail if ok else f"{miss}: {detail}")


def evaluate(rows: Iterable[Row], targets: Iterable[Target] = TARGETS) -> list[Verdict]:
    """One verdict per target, in the order the targets are listed."""
    rows = list(rows)
    return [evaluate_one(t, rows) for t in targets]


def format_targets(verdicts: Iterable[Verdict]) -> str:
    """The targets block printed after the table."""
    verdicts = list(verdicts)
    width = max((len(v.target.label) for v in verdicts), default=0)
    lines = ["targets (issues 2-5)", "--------------------"]
    for v in verdicts:
        lines.append(f"#{v.target.issue}  {v.target.label.ljust(width)}  {v.text}")
    met = sum(v.status == "met" for v in verdicts)
    missed = sum(v.status == "missed" for v in verdicts)
    lines.append(f"{met} met, {missed} missed, {len(verdicts) - met - missed} not measured")
    return "\n".join(lines)


def markdown_targets(verdicts: Iterable[Verdict]) -> str:
    """The targets block as a Markdown table."""
    out = ["| issue | target | result |", "|---|---|---|"]
    for v in verdicts:
        out.append(f"| #{v.target.issue} | {v.target.label} | {v.text} |")
    return "\n".join(out)
