"""Typed collision rule handlers with enter / stay / exit semantics.

A game says what happens when two kinds of entity touch by registering a
handler for a pair of component types on its collision system (the one
spelling; ``game.collisions`` in a configured game)::

    game.collisions.on(Player, Ball, eat_ball)            # on enter (the default)
    game.collisions.on_exit(Player, Hoop, leave_hoop)
    game.collisions.on_stay(Ball, tag("Ground"), roll)

The two kinds only ever touch when each one's layer mask accepts the
other's layers (a configuration's ``collides_with``); a configured game
refuses, at start-up, a rule whose kinds can never meet.

``handler(world, contact)`` gets a :class:`Contact` naming both entities in
the registered order (``contact.entity_a`` has ``TypeA``, ``entity_b`` has
``TypeB``), the normal from a to b and the depth. This replaces Pop's pair
priorities (critter 100, player 200, bullet 400, wall 500), which only
chose whose ``collide`` method ran: here the rule names both sides.

*Enter* fires on the first step a pair touches, *exit* on the first step it
no longer does, *stay* on every step in between (after enter). A resting
contact therefore fires enter once. Each rule gets each contact at most once
per step. A rule whose two types are the same (Ball with Ball) gets the pair
once, lower entity id as ``entity_a``.

Handlers change the world through the deferred lifecycle: damage with
``Health.damage(amount, world.time)`` (Pop's 0.3 s safe-wait), score, and
``world.delete_later`` / ``world.spawn_later``, applied at the step's flush.
Once an entity is pending delete, its pairs get no further events (no exit
either: a consumed ball just goes).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal
from collections.abc import Callable

import numpy as np

Phase = Literal["enter", "stay", "exit"]
PHASES: tuple[str, ...] = ("enter", "stay", "exit")


@dataclass(frozen=True)
class Contact:
    """One contact as a handler sees it: ``entity_a`` has the rule's first type, ``entity_b`` the second.

    For ``game.collisions.on(Player, Coin, pick_up)``, ``pick_up(world, contact)``
    gets the player as ``contact.entity_a`` and the coin as ``contact.entity_b``
    (entity ids: ``world.body(contact.entity_b)``, ``world.component(contact.entity_a, Score)``).
    ``normal`` is the unit vector from a's centre to b's; ``depth`` the
    overlap ``r_a + r_b - distance`` when the contact was found (negative:
    a gap, as on exit, or within the contact skin); ``phase`` is "enter",
    "stay" or "exit"; ``type_a`` / ``type_b`` the rule's two types.
    """

    entity_a: int
    entity_b: int
    normal: tuple[float, float]
    depth: float
    phase: str
    type_a: type
    type_b: type


Handler = Callable[[object, Contact], object]
#: what :meth:`HandlerRegistry.on` returns: the handler, or (called without one) a decorator
HandlerOrDecorator = Handler | Callable[[Handler], Handler]


class CollisionHandlerError(RuntimeError):
    """A collision handler raised.

    Names the pair, the types, the phase and the handler; ``__cause__`` is the original.
    """

    def __init__(self, message: str, *, entity_a: int, entity_b: int, type_a: type, type_b: type,
                 phase: str, handler: Handler) -> None:
        super().__init__(message)
        self.entity_a = entity_a
        self.entity_b = entity_b
        self.type_a = type_a
        self.type_b = type_b
        self.phase = phase
        self.handler = handler


@dataclass(frozen=True)
class Rule:
    """One registration: call ``handler`` in ``phase`` for contacts of a ``type_a`` with a ``type_b``."""

    type_a: type
    type_b: type
    phase: str
    handler: Handler


def _name(obj: object) -> str:
    return getattr(obj, "__qualname__", None) or getattr(obj, "__name__", None) or repr(obj)


class HandlerRegistry:
    """The rules of a world's collision system, in registration order.

    Internal to :class:`~popecs.collisions.system.CollisionSystem`: games
    register through ``collisions.on(...)`` and read ``collisions.rules``.
    """

    def __init__(self) -> None:
        self._rules: list[Rule] = []

    def on(self, type_a: type, type_b: type, handler: Handler | None = None, *,
           phase: Phase = "enter") -> HandlerOrDecorator:
        """Register ``handler(world, contact)`` for contacts of a ``type_a`` with a ``type_b``.

        Without ``handler`` returns a decorator. Returns the handler.
        """
        if phase not in PHASES:
            raise ValueError(f"collision phase must be one of {', '.join(PHASES)}; got {phase!r}")
        for label, t in (("first", type_a), ("second", type_b)):
            if not isinstance(t, type):
                raise TypeError(f"collision rule's {label} component type must be a class, got {t!r}")
        if handler is None:
            def decorate(fn: Handler) -> Handler:
                self.on(type_a, type_b, fn, phase=phase)
                return fn
            return decorate
        if not callable(handler):
            raise TypeError(f"collision handler for {type_a.__name__} with {type_b.__name__} must be callable, "
                            f"got {handler!r}")
        self._rules.append(Rule(type_a, type_b, phase, handler))
        return handler

    def on_enter(self, type_a: type, type_b: type, handler: Handler | None = None) -> HandlerOrDecorator:
        """Register for the first step a pair touches."""
        return self.on(type_a, type_b, handler, phase="enter")

    def on_stay(self, type_a: type, type_b: type, handler: Handler | None = None) -> HandlerOrDecorator:
        """Register for every step a pair keeps touching after its enter."""
        return self.on(type_a, type_b, handler, phase="stay")

    def on_exit(self, type_a: type, type_b: type, handler: Handler | None = None) -> HandlerOrDecorator:
        """Register for the first step a pair no longer touches."""
        return self.on(type_a, type_b, handler, phase="exit")

    def remove(self, handler: Handler) -> int:
        """Unregister every rule calling ``handler``; returns how many were removed."""
        before = len(self._rules)
        self._rules = [r for r in self._rules if r.handler is not handler]
        return before - len(self._rules)

    @property
    def rules(self) -> tuple[Rule, ...]:
        """All rules, in registration order."""
        return tuple(self._rules)

    def for_phase(self, phase: str) -> list[Rule]:
        """The rules of one phase, in registration order."""
        return [r for r in self._rules if r.phase == phase]

    def __len__(self) -> int:
        return len(self._rules)


def pair_keys(entity_i: np.ndarray, entity_j: np.ndarray) -> np.ndarray:
    """One int64 key per unordered entity pair: (low id << 32) | high id."""
    lo = np.minimum(entity_i, entity_j).astype(np.int64)
    hi = np.maximum(entity_i, entity_j).astype(np.int64)
    keys: np.ndarray = (lo << 32) | hi
    return keys


def split_key(key: int) -> tuple[int, int]:
    """The (low, high) entity ids of a pair key."""
    return key >> 32, key & 0xFFFFFFFF


class ContactTracker:
    """Which entity pairs were touching last step, to tell enter from stay from exit."""

    def __init__(self) -> None:
        self.active = np.empty(0, dtype=np.int64)  # sorted keys

    def update(self, keys: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Make ``keys`` (this step's touching pairs, unique) the active set.

        Returns (entered, stayed, exited): index arrays into ``keys`` for the
        first two, and the sorted keys of pairs that stopped touching.
        """
        order = np.argsort(keys, kind="stable")
        sorted_keys = keys[order]
        was = np.isin(sorted_keys, self.active, assume_unique=True)
        still = np.isin(self.active, sorted_keys, assume_unique=True)
        exited = self.active[~still]
        self.active = sorted_keys
        return order[~was], order[was], exited

    def forget(self, keys: np.ndarray) -> None:
        """Drop ``keys`` from the active set (their enter will fire again)."""
        if len(keys):
            self.active = self.active[~np.isin(self.active, keys)]

    def remember(self, keys: np.ndarray) -> None:
        """Put ``keys`` back in the active set (their exit will fire again)."""
        if len(keys):
            self.active = np.union1d(self.active, keys)

    def is_active(self, keys: np.ndarray) -> np.ndarray:
        """Which of ``keys`` were touching last step."""
        return np.isin(keys, self.active)
