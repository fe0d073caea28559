"""`python -m games.ballworld.balance`: play Ballworld with scripted players over many seeds, print the table.

Each policy of :mod:`games.ballworld.policies` (and the autopilot) plays one
game per seed, until game over or ``--cap`` seconds of game time. The table
gives, per policy: the median survival (s; a game that lasts to the cap
counts as the cap), the share of games that reached the hoop at least once,
the median score, the share still alive at the cap, and the highest point
the player's top reached (the hop ceiling at work). ``--markdown`` prints it
as a Markdown table (the one in games/ballworld/README.md).
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from typing import Any
from collections.abc import Callable, Sequence

import numpy as np

from games.ballworld import CONFIG
from games.ballworld.autopilot import autopilot
from games.ballworld.policies import POLICIES
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.ecs.components import Counters, Player, Score
from popecs.input import ScriptedInput

#: the policies the table lists, in order (the autopilot last)
DEFAULT_POLICIES = ("idle", "rhythm tapper", "reactive human", "chain hopper", "autopilot")


@dataclass
class GameResult:
    """How one scripted game went."""

    policy: str
    seed: int
    survived: float      # game seconds until game over, or the cap
    alive: bool          # still alive at the cap
    hoops: int
    score: int
    first_bump: float    # game seconds until the first bump (inf: none)
    top: float           # highest point of the player's top edge


def make_policy(name: str, seed: int) -> Callable[[Any, int], set[str]]:
    """A fresh policy by table name (``autopilot`` is the planning bot, which needs no seed)."""
    if name == "autopilot":
        return autopilot
    try:
        policy: Callable[[Any, int], set[str]] = POLICIES[name](seed)
        return policy
    except KeyError:
        raise ValueError(f"unknown policy {name!r}; known: {', '.join((*POLICIES, 'autopilot'))}") from None


def play(policy: str, seed: int, cap: float = 120.0, config: Any = None, check_every: int = 4) -> GameResult:
    """Play one game of ``policy`` on game seed ``seed`` until game over or ``cap`` game seconds."""
    cfg = config if config is not None else load_config(CONFIG)
    game = ConfiguredGame(cfg, seed=seed, input_source=ScriptedInput.autopilot(make_policy(policy, seed)))
    world = game.world
    first_bump, top = float("inf"), -float("inf")
    while not game.game_over and world.time < cap - 1e-9:
        game.run_steps(check_every)
        player = world.first(Player)
        if player is None:
            break
        row = world.row_of(player)
        top = max(top, float(world.columns.pos[row, 1] + world.columns.radius[row]))
        if first_bump == float("inf") and world.component(player, Counters)["bumps"] > 0:
            first_bump = float(world.time)
    player = world.first(Player)
    if player is None:  # the player entity outlives game over; only a broken rule set deletes it
        raise RuntimeError(f"policy {policy!r}, seed {seed}: the player entity is gone")
    counters = world.component(player, Counters)
    return GameResult(policy, seed, survived=min(float(world.time), cap), alive=not game.game_over,
                      hoops=int(counters["hoops"]), score=int(world.component(player, Score).value),
                      first_bump=first_bump, top=top)


def table(results: Sequence[GameResult], policies: Sequence[str]) -> list[dict[str, Any]]:
    """One row per policy: games, median survival, hoop share, median score, alive share, highest top."""
    rows = []
    for name in policies:
        mine = [r for r in results if r.policy == name]
        if not mine:
            continue
        rows.append({
            "policy": name,
            "games": len(mine),
            "median_survival_s": float(np.median([r.survived for r in mine])),
            "reached_hoop": float(np.mean([r.hoops > 0 for r in mine])),
            "median_score": float(np.median([r.score for r in mine])),
            "alive_at_cap": float(np.mean([r.alive for r in mine])),
            "median_first_bump_s": float(np.median([r.first_bump for r in mine])),
            "highest_top": float(max(r.top for r in mine)),
        })
    return rows


def format_table(rows: Sequence[dict[str, Any]], cap: float, markdown: bool = False) -> str:
    """The table as aligned text or Markdown."""
    head = ["policy", "games", "median survival (s)", "reached hoop", "median score",
            f"alive at {cap:g} s", "median 1st bump (s)", "highest top"]
    lines = []
    for r in rows:
        bump = r["median_first_bump_s"]
        lines.append([r["policy"], str(r["games"]), f"{r['median_survival_s']:.1f}", f"{100 * r['reached_hoop']:.0f}%",
                      f"{r['median_score']:.0f}", f"{100 * r['alive_at_cap']:.0f}%",
                      "none" if bump == float("inf") else f"{bump:.1f}", f"{r['highest_top']:.2f}"])
    if markdown:
        out = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
        out += ["| " + " | ".join(line) + " |" for line in lines]
        return "\n".join(out)
    widths = [max(len(h), *(len(line[i]) for line in lines)) for i, h in enumerate(head)]
    fmt = "  ".join(f"{{:<{w}}}" if i == 0 else f"{{:>{w}}}" for i, w in enumerate(widths))
    return "\n".join([fmt.format(*head)] + [fmt.format(*line) for line in lines])


def _positive_int(text: str) -> int:
    value = int(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 1, got {text!r}")
    return value


def _positive_float(text: str) -> float:
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be a number > 0, got {text!r}")
    return value


def main(argv: list[str] | None = None) -> int:
    """Entry point: parse the options, play every (policy, seed), print the table."""
    parser = argparse.ArgumentParser(prog="python -m games.ballworld.balance", description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=_positive_int, default=50, help="games per policy (seeds 1..N; default 50)")
    parser.add_argument("--autopilot-seeds", type=_positive_int, default=None,
                        help="games for the autopilot, which plans every step and is slow (default: --seeds)")
    parser.add_argument("--cap", type=_positive_float, default=120.0,
                        help="game seconds per game at most (default 120)")
    parser.add_argument("--policy", action="append", choices=DEFAULT_POLICIES,
                        help="only this policy (repeatable; default: all)")
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    policies = tuple(args.policy or DEFAULT_POLICIES)
    config = load_config(CONFIG)
    autopilot_seeds = args.autopilot_seeds or args.seeds
    jobs = [(p, s) for p in policies for s in range(1, (autopilot_seeds if p == "autopilot" else args.seeds) + 1)]
    from tqdm import tqdm
    results = []
    for policy, seed in tqdm(jobs, desc="games", unit="game", disable=args.quiet or not sys.stderr.isatty(),
                             file=sys.stderr):
        results.append(play(policy, seed, args.cap, config))
    print(format_table(table(results, policies), args.cap, markdown=args.markdown))
    return 0


if __name__ == "__main__":
    sys.exit(main())
