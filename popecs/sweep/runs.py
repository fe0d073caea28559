"""The unit of a sweep's work: one setting, a group of seeds, each run headless to its summary.

:func:`run_group` is the one place that decides how a group is stepped.
With ``digest=False`` a group of a batch-ready game (policy ``none`` or
``random``) is ONE :class:`~popecs.config.batch.BatchGame`, a world per
seed (:mod:`popecs.sweep.batched`), its rows the single runs' less the
digest. Otherwise each seed is one :class:`~popecs.config.game.ConfiguredGame` run
exactly as ``python -m games.X --headless --json --seed S`` runs it
(:func:`popecs.loop.runner.run_headless`, then the summary with the state
digest), so a row equals that command's JSON. What a group can share
without changing a result, it shares: the checked configuration of the
setting (loaded once per process), the policy, and the content a game
reads at start (MD2 models and decoded sounds), which a fresh game would
only read again byte for byte.
"""
from __future__ import annotations

import functools
import json
from typing import Any
from collections.abc import Mapping, Sequence

from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import GameConfig, load_config
from popecs.sweep.games import GameRef
from popecs.sweep.names import SEED
from popecs.sweep.policies import PolicyMaker, policy_maker

#: the policies whose inputs a batch of worlds reproduces exactly (see :func:`batchable`)
BATCH_POLICIES = ("none", "random")


@functools.lru_cache(maxsize=64)
def _model(path: str) -> Any:
    from popecs.md2 import load

    return load(path)


class SweepGame(ConfiguredGame):
    """A ConfiguredGame that reads each MD2 model once per process (the same model objects, never changed)."""

    def _load_models(self) -> list[Any]:
        return [_model(path) for path in self.prefabs.model_index]


@functools.lru_cache(maxsize=64)
def _config(path: str, settings_json: str) -> GameConfig:
    return load_config(path, json.loads(settings_json))


def setting_config(game: GameRef, settings: Mapping[str, Any]) -> GameConfig:
    """The checked configuration of ``game`` with ``settings`` (dotted keys) set, loaded once per process.

    ConfigError (file, key, expectation) for a setting the game refuses.
    """
    return _config(game.config, json.dumps(dict(settings), sort_keys=True))


def run_one(config: GameConfig, seed: int, frames: int, policy: Any = None) -> dict[str, Any]:
    """One headless run of ``frames`` frames at ``seed``: the summary ``--headless --json`` prints.

    ``policy`` is the input (``fn(world, step) -> actions``, or None for
    none). The run is :func:`~popecs.loop.runner.run_headless`'s with
    nothing to draw (each frame 1/fps of game time in whole steps, the
    sound started and finished the same way) less its progress bar and
    first-step compile notice, whose timer thread costs more than a short run.
    """
    from popecs.audio.run import finish_sound, start_sound
    from popecs.input import ScriptedInput
    from popecs.loop.runner import RunOptions

    game = SweepGame(config, seed=seed)
    game.input.source = ScriptedInput.autopilot(policy) if policy is not None else None
    steps_per_frame = max(1, round((1.0 / RunOptions.fps) / game.dt))
    sound = start_sound(game)
    game.run_steps(frames * steps_per_frame)
    result: dict[str, Any] = {"frames": frames}
    finish_sound(sound, result)
    return {**result, **game.summary(digest=True)}


def batchable(config: GameConfig, policy: str) -> bool:
    """Whether a group of ``config``'s seeds can be stepped as one batch of worlds with ``policy``.

    The rules must be batch-ready (``BATCH_READY``, nothing else in the
    configuration refused by :func:`popecs.config.batch.batch_problems`)
    and the policy ``none`` or ``random``, whose inputs a batch reproduces
    exactly; the autopilot and ``MODULE:FN`` read one world each.
    """
    from popecs.config.batch import batch_problems

    return policy in BATCH_POLICIES and not batch_problems(config)


def run_group(game: GameRef, settings: Mapping[str, Any], seeds: Sequence[int], frames: int,
              policy: str = "autopilot", digest: bool = True) -> list[dict[str, Any]]:
    """Run ``game`` with ``settings`` once per seed of ``seeds``; one row per run, in seed order.

    A row is the setting's values (its dotted keys), ``seed``, then the
    run's ``--json`` summary. ``policy`` names who plays (see
    :mod:`popecs.sweep.policies`). With ``digest=False`` the rows leave
    out ``state_digest`` and, where :func:`batchable`, the group's seeds
    are stepped as ONE :class:`~popecs.config.batch.BatchGame` (a world per
    seed; :mod:`popecs.sweep.batched`): every other key is the single
    run's, value for value.
    """
    config = setting_config(game, settings)
    make: PolicyMaker = policy_maker(policy, game, config)
    if not digest and batchable(config, policy):
        from popecs.loop.runner import RunOptions
        from popecs.sweep.batched import batched_summaries
        from popecs.sweep.policies import play_actions

        steps_per_frame = max(1, round((1.0 / RunOptions.fps) / config.game["step"]))
        try:
            summaries = batched_summaries(config, [int(s) for s in seeds], frames, steps_per_frame, policy,
                                          play_actions(config))
        except ConfigError:  # a setting the batch refuses as it builds (stress balls): single games, as below
            summaries = None
        if summaries is not None:
            return [{**settings, SEED: int(seed), **dict(sorted({"frames": frames, **summary}.items()))}
                    for seed, summary in zip(seeds, summaries, strict=True)]
    rows = []
    for seed in seeds:  # bounded by the group's seeds; each run steps whole columns
        summary = run_one(config, int(seed), frames, make(int(seed)))
        if not digest:
            summary.pop("state_digest", None)
        rows.append({**settings, SEED: int(seed), **dict(sorted(summary.items()))})
    return rows
