"""A group of seeds stepped as ONE BatchGame (K worlds, one per seed): each world's summary, as a single run's.

:func:`batched_summaries` steps the worlds of a batch-ready game
(``BATCH_READY`` rules, see :mod:`popecs.config.batch`) together for
``frames`` frames with no input (``none``) or the random policy's inputs,
drawn from the same per-seed generators as :class:`~popecs.sweep.policies.RandomPolicy`
(one generator per world, the same draws in the same order). A world whose
game ends is read when it ends: a single game freezes there (dt = 0) and
only its step count goes on, so its summary is the one read at that step
with the run's total step count.

What this does NOT give is the single run's ``state_digest``
(:func:`popecs.ecs.persist.state_digest`): that hashes the columns in row
order and the input resource, and a batch's rows of one world are in
another order than the single world's (deletes fill holes with rows of
other worlds). :func:`world_summary` therefore leaves the digest out; see
docs/sweep.md.
"""
from __future__ import annotations

from typing import Any
from collections.abc import Sequence

import numpy as np

from popecs.config.batch import BatchGame
from popecs.config.loader import GameConfig
from popecs.ecs.components import Counters, Health, Score
from popecs.ecs.worlds import WORLD


def world_summary(game: BatchGame, k: int) -> dict[str, Any]:
    """World ``k``'s :meth:`~popecs.config.game.ConfiguredGame.status` as a single game of its seed gives it."""
    batch = game.batch
    assert batch is not None
    world = game.world
    world.flush()
    p = int(batch.player_ids[k])
    player = p if p >= 0 and world.exists(p) else None
    score = world.try_component(player, Score) if player is not None else None
    health = world.try_component(player, Health) if player is not None else None
    counters = world.try_component(player, Counters) if player is not None else None
    entities = int(np.count_nonzero(world.columns.column(WORLD) == k))
    out: dict[str, Any] = {
        "game": game.config.game["name"], "steps": int(batch.steps[k]), "time": round(float(batch.clock[k]), 6),
        "score": score.value if score else 0, "health": health.value if health else None,
        "game_over": bool(batch.get(("game_over",), False)[k]), "restarts": 0, "entities": entities}
    if player is not None:
        x, y = world.body(player).position
        out["player"] = [round(x, 6), round(y, 6)]
    if counters is not None:
        out.update({name: int(v) for name, v in sorted(counters.values.items())})
    if game.config.rules_module is not None and hasattr(game.config.rules_module, "summary"):
        out.update({"jumps": counters["jumps"] if counters else 0, "bumps": counters["bumps"] if counters else 0,
                    "hoops": counters["hoops"] if counters else 0,
                    "balls_spawned": int(batch.get(("spawned", "ball"), 0)[k])})
    return out


def random_draws(seeds: Sequence[int], steps: int, actions: int) -> np.ndarray:
    """(K, steps, actions) uniform draws: world k's are ``steps`` calls of ``rng.random(actions)``.

    ``rng`` is ``numpy.random.default_rng(seeds[k])``, as in
    :class:`~popecs.sweep.policies.RandomPolicy` (one array of draws fills in
    the order those calls would).
    """
    return np.stack([np.random.default_rng(int(s)).random((steps, actions)) for s in seeds])  # bounded by K


def batched_summaries(config: GameConfig, seeds: Sequence[int], frames: int, steps_per_frame: int,
                      policy: str, play: Sequence[str] = ()) -> list[dict[str, Any]]:
    """Step one BatchGame of ``seeds`` for ``frames`` frames; each world's summary (no digest), in seed order.

    ``policy`` is ``none`` or ``random`` (then ``play`` names the random
    policy's actions, in its order).
    """
    game = BatchGame(config, len(seeds), seeds=list(seeds))
    batch, held = game.batch, game.actions
    assert batch is not None and held is not None
    total = frames * steps_per_frame
    columns = np.array([held.actions.index(a) if a in held.actions else -1 for a in play], dtype=np.intp)
    draws = random_draws(seeds, total, len(play)) < 0.5 if policy == "random" else None
    rows: list[dict[str, Any] | None] = [None] * len(seeds)
    for step in range(total):  # bounded by the run's steps; each step moves every world at once
        if draws is not None:
            held.held[:] = False
            known = columns >= 0
            held.held[:, columns[known]] = draws[:, step, known]
        game.step()
        over = np.flatnonzero(game.game_overs)
        for k in over.tolist():  # bounded by the worlds: each is read once, at the step its game ends
            if rows[k] is None:
                rows[k] = world_summary(game, k)
    out = []
    for k in range(len(seeds)):  # bounded by the worlds
        row = rows[k] if rows[k] is not None else world_summary(game, k)
        assert row is not None
        row["steps"] = int(batch.steps[k])
        out.append(row)
    return out
