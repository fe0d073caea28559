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

**Bulk handlers.** ``on(..., bulk=True)`` registers ``handler(world, events)``
instead: once a step per rule (and only if it has events), with *all* of
the step's events of that rule as a :class:`ContactEvents` -- arrays of the
a and b entities, their column rows, the normals and depths, in pair-key
order (what a Bevy system reading an event queue, or a pymunk
``post_solve`` over a whole arbiter list, would want)::

    def bounce_counts(world, events):          # 2,000 Ball-Ball contacts: one call
        hits = world.columns.column("hits")
        np.add.at(hits, events.row_a, 1)
        np.add.at(hits, events.row_b, 1)

    game.collisions.on_stay(Ball, Ball, bounce_counts, bulk=True)

The one-pair form is a thin convenience over the bulk one: the system
builds the same batch and calls ``handler(world, contact)`` for each of its
events in turn, skipping an event whose entity an earlier call of the batch
put up for deletion. A bulk handler gets the batch as it was when its call
began (no event of an entity already pending delete); within the batch an
entity may appear more than once (a ball touching two balls), so a handler
that deletes should deduplicate (``np.unique(events.entity_b)``) or accept
that. For rules of different phases and rules registered earlier, order is
the same in both forms: exits, then enters, then stays; within a phase rule
by rule in registration order, each rule's events by pair key.

**Walls.** The static walls are a kind too: ``on(Ball, Wall, fn)`` (``Wall``
from :mod:`popecs.collisions.walls`) fires enter / stay / exit for a body
and a wall the way it does for two bodies. The wall side's "entity" is the
wall's index in ``collisions.walls`` (its row is -1); the normal points
from the body to the wall (a ball on a floor gets (0, -1)), the depth is
how far the body's box went into the wall this step (negative: a gap within
the skin of a contact that keeps touching).

Handlers change the world through the deferred lifecycle: damage with
``Health.damage(amount, world.time)`` (Pop's 0.3 s safe-wait), score, and
``world.delete_later`` / ``world.spawn_later``, applied at the step's flush.
Once an entity is pending delete, its pairs get no further events (no exit
either: a consumed ball just goes).
"""
from __future__ import annotations

from dataclasses import dataclass
from collections.abc import Callable, Iterator
from typing import Any, Literal

import numpy as np

from popecs.collisions._dispatch_kernels import classify_sorted, contact_keys
from popecs.collisions.walls import Wall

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


def _frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


class ContactEvents:
    """All of one step's events of one rule, as arrays: what a ``bulk=True`` handler gets.

    ``entity_a[k]`` has the rule's first type and ``entity_b[k]`` its second
    (for a rule with :class:`~popecs.collisions.walls.Wall`, the wall side
    holds wall indices); ``row_a`` / ``row_b`` are their column rows when
    the batch was made (-1 for a wall), so ``world.columns.pos[events.row_b]``
    are the b positions. ``normal`` (k, 2) points from a to b, ``depth``
    (k,) is ``r_a + r_b - distance`` (negative: a gap). The arrays are read-only
    and sorted by pair key. ``len(events)``, ``events[k]`` (a
    :class:`Contact`) and ``for contact in events`` work too.
    """

    __slots__ = ("phase", "type_a", "type_b", "entity_a", "entity_b", "row_a", "row_b", "normal", "depth")

    def __init__(self, phase: str, type_a: type, type_b: type, entity_a: np.ndarray, entity_b: np.ndarray,
                 row_a: np.ndarray, row_b: np.ndarray, normal: np.ndarray, depth: np.ndarray) -> None:
        self.phase = phase
        self.type_a = type_a
        self.type_b = type_b
        self.entity_a = _frozen(np.asarray(entity_a, dtype=np.int64))
        self.entity_b = _frozen(np.asarray(entity_b, dtype=np.int64))
        self.row_a = _frozen(np.asarray(row_a, dtype=np.intp))
        self.row_b = _frozen(np.asarray(row_b, dtype=np.intp))
        self.normal = _frozen(np.asarray(normal, dtype=np.float64).reshape(-1, 2))
        self.depth = _frozen(np.asarray(depth, dtype=np.float64))

    def __len__(self) -> int:
        return len(self.entity_a)

    def __getitem__(self, k: int) -> Contact:
        nx, ny = self.normal[k]
        return Contact(int(self.entity_a[k]), int(self.entity_b[k]), (float(nx), float(ny)), float(self.depth[k]),
                       self.phase, self.type_a, self.type_b)

    def __iter__(self) -> Iterator[Contact]:
        normals = self.normal.tolist()
        for a, b, n, d in zip(self.entity_a.tolist(), self.entity_b.tolist(), normals, self.depth.tolist(),
                              strict=True):
            yield Contact(a, b, (n[0], n[1]), d, self.phase, self.type_a, self.type_b)

    def select(self, which: np.ndarray) -> ContactEvents:
        """The events picked by a boolean mask or an index array, as a new batch."""
        return ContactEvents(self.phase, self.type_a, self.type_b, self.entity_a[which], self.entity_b[which],
                             self.row_a[which], self.row_b[which], self.normal[which], self.depth[which])

    def __repr__(self) -> str:
        return (f"ContactEvents({self.phase} {self.type_a.__name__}-{self.type_b.__name__}, "
                f"{len(self)} events)")


Handler = Callable[[Any, Contact], object]
#: a ``bulk=True`` handler: ``handler(world, events)``
BulkHandler = Callable[[Any, ContactEvents], object]
#: either form of handler, as a rule keeps it
AnyHandler = Callable[..., object]
#: what :meth:`HandlerRegistry.on` returns: the handler, or (called without one) a decorator
HandlerOrDecorator = Handler | BulkHandler | Callable[[AnyHandler], AnyHandler]


class CollisionHandlerError(RuntimeError):
    """A collision handler raised. Names the pair, the types, the phase and the handler; ``__cause__`` is the original.

    For a one-pair handler ``entity_a`` / ``entity_b`` are the pair it was
    called with; for a bulk handler they are the batch's first pair and
    ``events`` is the whole batch (None for one-pair handlers).
    """

    def __init__(self, message: str, *, entity_a: int, entity_b: int, type_a: type, type_b: type,
                 phase: str, handler: AnyHandler, events: ContactEvents | None = None) -> None:
        super().__init__(message)
        self.events = events
        self.entity_a = entity_a
        self.entity_b = entity_b
        self.type_a = type_a
        self.type_b = type_b
        self.phase = phase
        self.handler = handler


@dataclass(frozen=True)
class Rule:
    """One registration: call ``handler`` in ``phase`` for contacts of a ``type_a`` with a ``type_b``.

    ``bulk``: the handler takes the whole step's :class:`ContactEvents` at once.
    """

    type_a: type
    type_b: type
    phase: str
    handler: AnyHandler
    bulk: bool = False


def _name(obj: object) -> str:
    return getattr(obj, "__qualname__", None) or getattr(obj, "__name__", None) or repr(obj)


class HandlerRegistry:
    """The rules of a world's collision system, in registration order.

    Internal to :class:`~popecs.collisions.system.CollisionSystem`: games
    register through ``collisions.on(...)`` and read ``collisions.rules``.
    """

    def __init__(self) -> None:
        self._rules: list[Rule] = []
        self._by_phase: dict[str, list[Rule]] = {}   # for_phase's answers, made again when the rules change
        self._walls: bool | None = None

    def on(self, type_a: type, type_b: type, handler: AnyHandler | None = None, *,
           phase: Phase = "enter", bulk: bool = False) -> HandlerOrDecorator:
        """Register ``handler(world, contact)`` (or, ``bulk=True``, ``handler(world, events)``) for a pair of kinds.

        Without ``handler`` returns a decorator. Returns the handler.
        """
        if phase not in PHASES:
            raise ValueError(f"collision phase must be one of {', '.join(PHASES)}; got {phase!r}")
        for label, t in (("first", type_a), ("second", type_b)):
            if not isinstance(t, type):
                raise TypeError(f"collision rule's {label} component type must be a class, got {t!r}")
        if type_a is Wall and type_b is Wall:
            raise TypeError("a collision rule cannot be Wall with Wall: walls are static and never meet each other")
        if handler is None:
            def decorate(fn: AnyHandler) -> AnyHandler:
                self.on(type_a, type_b, fn, phase=phase, bulk=bulk)
                return fn
            return decorate
        if not callable(handler):
            raise TypeError(f"collision handler for {type_a.__name__} with {type_b.__name__} must be callable, "
                            f"got {handler!r}")
        self._rules.append(Rule(type_a, type_b, phase, handler, bool(bulk)))
        self._changed()
        return handler

    def on_enter(self, type_a: type, type_b: type, handler: AnyHandler | None = None, *,
                 bulk: bool = False) -> HandlerOrDecorator:
        """Register for the first step a pair touches."""
        return self.on(type_a, type_b, handler, phase="enter", bulk=bulk)

    def on_stay(self, type_a: type, type_b: type, handler: AnyHandler | None = None, *,
                bulk: bool = False) -> HandlerOrDecorator:
        """Register for every step a pair keeps touching after its enter."""
        return self.on(type_a, type_b, handler, phase="stay", bulk=bulk)

    def on_exit(self, type_a: type, type_b: type, handler: AnyHandler | None = None, *,
                bulk: bool = False) -> HandlerOrDecorator:
        """Register for the first step a pair no longer touches."""
        return self.on(type_a, type_b, handler, phase="exit", bulk=bulk)

    def remove(self, handler: AnyHandler) -> int:
        """Unregister every rule calling ``handler``; returns how many were removed."""
        before = len(self._rules)
        self._rules = [r for r in self._rules if r.handler is not handler]
        self._changed()
        return before - len(self._rules)

    def _changed(self) -> None:
        self._by_phase, self._walls = {}, None

    @property
    def rules(self) -> tuple[Rule, ...]:
        """All rules, in registration order."""
        return tuple(self._rules)

    def for_phase(self, phase: str) -> list[Rule]:
        """The rules of one phase, in registration order."""
        found = self._by_phase.get(phase)
        if found is None:
            found = self._by_phase[phase] = [r for r in self._rules if r.phase == phase]
        return found

    def __len__(self) -> int:
        return len(self._rules)

    @property
    def uses_walls(self) -> bool:
        """Whether some rule has the Wall kind on one side (then wall contacts are tracked)."""
        if self._walls is None:
            self._walls = any(r.type_a is Wall or r.type_b is Wall for r in self._rules)
        return self._walls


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
        order = np.argsort(keys)  # the keys are unique, so any sort gives the one order
        sorted_keys = keys[order]
        was = _in_sorted(sorted_keys, self.active)
        still = _in_sorted(self.active, sorted_keys)
        exited = self.active[~still]
        self.active = sorted_keys
        return order[~was], order[was], exited

    def classify(self, entity: np.ndarray, ci: np.ndarray, cj: np.ndarray, overlapping: np.ndarray,
                 depth: np.ndarray, skin: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """One step's contacts (rows ``ci``, ``cj``; ``entity`` the columns' ids) sorted into enter / stay / exit.

        A contact touches when it overlaps, or when its pair touched last
        step and its gap is under ``skin`` (the hysteresis that keeps a
        resting pair from flickering). Returns (keys, entered, stayed,
        exited): every contact's pair key, the indices of the touching
        contacts that are new and that were touching already (each in key
        order), and the keys of the pairs that stopped touching; the touching
        keys become the active set. Two compiled passes around one numpy
        sort (:mod:`popecs.collisions._dispatch_kernels`);
        :func:`classify_reference` is the same in whole-array numpy.
        """
        keys = contact_keys(entity, ci, cj)
        entered, stayed, exited, touching = classify_sorted(keys, np.argsort(keys), overlapping, depth, float(skin),
                                                            self.active)
        self.active = touching
        return keys, entered, stayed, exited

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
        return _in_sorted(keys, self.active)


def classify_reference(tracker: ContactTracker, entity: np.ndarray, ci: np.ndarray, cj: np.ndarray,
                       overlapping: np.ndarray, depth: np.ndarray, skin: float
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:meth:`ContactTracker.classify` in whole-array numpy (the reference the compiled pass is tested against)."""
    keys = pair_keys(entity[ci], entity[cj])
    # touching: overlapping, or within the skin of a pair that touched last step (only those few are looked up)
    near = np.flatnonzero(~overlapping & (depth > -skin))
    touching = overlapping.copy()
    touching[near[tracker.is_active(keys[near])]] = True
    idx = np.flatnonzero(touching)
    entered, stayed, exited = tracker.update(keys[idx])
    return keys, idx[entered], idx[stayed], exited


def _in_sorted(values: np.ndarray, sorted_set: np.ndarray) -> np.ndarray:
    """Which of ``values`` are in ``sorted_set`` (sorted): a binary search each (fast when values are sorted too)."""
    if len(sorted_set) == 0 or len(values) == 0:
        return np.zeros(len(values), dtype=bool)
    at = np.searchsorted(sorted_set, values)
    at[at == len(sorted_set)] = 0
    found: np.ndarray = sorted_set[at] == values
    return found
