"""Who plays each run of a sweep: the game's autopilot, random keys, nobody, or a function of your own.

A policy has the autopilot's interface (``fn(world, step) -> actions``,
the set of action names held this step; see
:meth:`popecs.input.ScriptedInput.autopilot`). A sweep names it by a
string, which every worker turns into a :data:`PolicyMaker` (seed ->
the step function, or None for no input) with :func:`policy_maker`:

- ``autopilot``: the game's own, ``autopilot`` of its package's
  ``autopilot`` module (what ``--autopilot`` plays);
- ``random``: each of the game's bound play actions (not the commands
  like pause or restart) held with probability 1/2 each step, from a
  generator seeded with the run's seed, so a run is reproducible;
- ``none``: no input at all (as a headless run without ``--autopilot``);
- ``MODULE:FN``: ``FN`` of the importable module ``MODULE``.
"""
from __future__ import annotations

import importlib
from typing import Any, cast
from collections.abc import Callable

import numpy as np

from popecs.sweep.errors import SweepError
from popecs.sweep.games import GameRef

Policy = Callable[[Any, int], Any]
PolicyMaker = Callable[[int], Policy | None]

#: the policies named by a word (anything else must be MODULE:FN)
NAMED = ("autopilot", "random", "none")


def play_actions(config: Any) -> list[str]:
    """The actions a random policy presses: the game's bound actions less the commands and mouse buttons."""
    from popecs.input import COMMAND_ACTIONS, MOUSE_ACTIONS, MOVE_ACTIONS

    bound = [a for a in config.bindings if a != "gamepad"] or [*MOVE_ACTIONS, *config.extra_actions]
    return [a for a in bound if a not in COMMAND_ACTIONS and a not in MOUSE_ACTIONS]


class RandomPolicy:
    """Each step, each of ``actions`` held with probability 1/2 (a numpy generator seeded with ``seed``)."""

    def __init__(self, actions: list[str], seed: int) -> None:
        self.actions = np.array(actions, dtype=object)
        self.rng = np.random.default_rng(seed)

    def __call__(self, world: Any, step: int) -> set[str]:
        """This step's held actions."""
        held = self.rng.random(len(self.actions)) < 0.5
        return set(self.actions[held].tolist())


def game_autopilot(game: GameRef) -> Policy | None:
    """The game's ``autopilot(world, step)`` from ``MODULE.autopilot``, or None when it has none."""
    try:
        module = importlib.import_module(f"{game.module}.autopilot")
    except ModuleNotFoundError as exc:
        if exc.name != f"{game.module}.autopilot":  # it exists but imports something missing: a real error
            raise
        return None
    found = getattr(module, "autopilot", None)
    return found if callable(found) else None


def load_function(spec: str) -> Policy:
    """The function ``FN`` named by ``MODULE:FN`` (SweepError saying what is wrong with it)."""
    module_name, sep, attr = spec.partition(":")
    if not sep or not module_name or not attr:
        raise SweepError(f"--policy {spec!r}: expected autopilot, random, none or MODULE:FN "
                         "(a function fn(world, step) -> set of action names)")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise SweepError(f"--policy {spec}: cannot import {module_name!r}: {exc}") from None
    fn = module
    for part in attr.split("."):
        if not hasattr(fn, part):
            names = sorted(n for n in dir(module) if callable(getattr(module, n)) and not n.startswith("_"))
            raise SweepError(f"--policy {spec}: {module_name} has no {attr!r}; its functions: "
                             f"{', '.join(names) or '(none)'}")
        fn = getattr(fn, part)
    if not callable(fn):
        raise SweepError(f"--policy {spec}: {module_name}.{attr} is a {type(fn).__name__}, expected a function "
                         "fn(world, step) -> set of action names")
    return cast(Policy, fn)  # checked callable: the autopilot interface is the contract


def policy_maker(spec: str, game: GameRef, config: Any) -> PolicyMaker:
    """The :data:`PolicyMaker` the policy named ``spec`` gives for ``game`` (SweepError for a bad name)."""
    if spec == "none":
        return lambda seed: None
    if spec == "random":
        actions = play_actions(config)
        if not actions:
            raise SweepError(f"--policy random: {game.name} binds no play actions ([input.bindings])")
        return lambda seed: RandomPolicy(actions, seed)
    if spec == "autopilot":
        pilot = game_autopilot(game)
        if pilot is None:
            raise SweepError(f"--policy autopilot: {game.name} has no autopilot (no autopilot() in "
                             f"{game.module}.autopilot); use --policy random, none or MODULE:FN")
        return lambda seed: pilot
    fn = load_function(spec)
    return lambda seed: fn
