"""CollisionSystem: broadphase -> narrowphase -> response -> walls -> handlers, once a step.

The order is fixed and matters for consistency: the whole physical
response (velocity exchange, push-apart, walls) is computed and written
first, over whole columns; only then do the rule handlers run. A handler
that raises therefore never leaves a half-applied response behind: the
columns hold a complete step, the handlers before the failing one have had
their (deferred) effects, the rest of the step's events are put back so
they fire next step, and the error reaches the caller as a
:class:`~popecs.collisions.handlers.CollisionHandlerError` naming the pair.

Bodies are *solid* unless their ``solid`` column (added by this system,
default True) is False: a non-solid body is a sensor. Its contacts reach the
handlers but get no velocity exchange, no push-apart and no walls (a hoop
that only counts the player passing through). Which pairs are looked at at
all is decided by the ``layer`` / ``mask`` columns (see
:func:`popecs.collisions.broadphase.layers_match`), set per prefab.

Contacts already touching last step stay touching while their gap is under
``skin`` (a little hysteresis), so a body resting on another, pushed apart
to exactly touching, does not flicker between exit and enter.
"""
from __future__ import annotations

import weakref
from collections.abc import Callable, Iterable
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any

import esper
import numpy as np

from popecs.collisions.broadphase import SweepBroadphase
from popecs.collisions.handlers import (CollisionHandlerError, Contact, ContactTracker, Handler, HandlerOrDecorator,
                                        HandlerRegistry, Phase, Rule, _name, pair_keys, split_key)
from popecs.collisions.narrowphase import Contacts, circle_contacts
from popecs.collisions.response import resolve
from popecs.collisions.walls import Wall, Walls
from popecs.collisions.wrap import minimum_image, real_pairs
from popecs.ecs import priorities
from popecs.ecs.columns import ColumnSpec
from popecs.ecs.esper_internals import entities_with
from popecs.ecs.system import System
from popecs.physics.border import WRAP, apply_edges, wrap_ghosts

if TYPE_CHECKING:
    from popecs.ecs.world import World

#: the column that marks physical (True) or sensor (False) bodies
SOLID = "solid"
SOLID_SPEC = ColumnSpec(np.bool_, (), True)

#: world -> its collision system (not in world.resources, which save files must serialise)
_SYSTEMS: weakref.WeakKeyDictionary[World, CollisionSystem] = weakref.WeakKeyDictionary()


@dataclass
class CollisionStats:
    """What the last step did: counts of bodies, pairs, contacts, events and wall hits."""

    bodies: int = 0
    candidates: int = 0       # index pairs the sweep examined
    pairs: int = 0            # broadphase pairs (bounding squares overlap, layers match)
    contacts: int = 0         # discs overlapping (or within the skin of a touching pair)
    physical: int = 0         # contacts that got the physical response
    wall_hits: int = 0
    enters: int = 0           # pairs that started touching (tracked only while rules are registered)
    stays: int = 0            # pairs still touching
    exits: int = 0            # pairs that stopped touching
    handler_calls: int = 0

    def as_dict(self) -> dict[str, int]:
        """The counts as a plain dict."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


class CollisionSystem(System):
    """Collisions for one world: bulk physical response plus typed rule handlers and static walls.

    Rules are registered on the system itself, the one spelling::

        game.collisions.on(Player, Coin, pick_up)            # enter (the default)
        game.collisions.on(Player, Hoop, leave, phase="exit")  # or on_enter / on_stay / on_exit

    :attr:`rules` lists them, :meth:`remove` takes one back; ``walls`` are the
    static walls, ``stats`` the last step's :class:`CollisionStats`.
    """

    priority = priorities.COLLISIONS

    def __init__(self, world: World, *, skin: float = 0.01, separation: float = 1.0) -> None:
        super().__init__(world)
        if not (np.isfinite(skin) and skin >= 0):
            raise ValueError(f"CollisionSystem skin must be finite and >= 0, got {skin!r}")
        if not 0.0 <= separation <= 1.0:
            raise ValueError(f"CollisionSystem separation must be in [0, 1], got {separation!r}")
        world.add_column(SOLID, SOLID_SPEC)
        self.skin = float(skin)
        self.separation = float(separation)
        self._registry = HandlerRegistry()  # internal: register through on() / on_enter() / ...
        self.walls = Walls()
        self.broadphase = SweepBroadphase()
        self.tracker = ContactTracker()
        self.stats = CollisionStats()
        self.last_contacts = Contacts.empty()
        world.add_state_hook("collisions.touching", self._touching_state, self._restore_touching)

    def _touching_state(self) -> list[int]:
        """The pairs touching after the last step (pair keys), for save files and digests."""
        return self.tracker.active.tolist()

    def _restore_touching(self, keys: list[int] | None) -> None:
        self.tracker = ContactTracker()
        self.tracker.active = np.array(sorted(keys or []), dtype=np.int64)

    # -- registration ------------------------------------------------------------
    def on(self, type_a: type, type_b: type, handler: Handler | None = None, *,
           phase: Phase = "enter") -> HandlerOrDecorator:
        """Call ``handler(world, contact)`` when a ``type_a`` entity and a ``type_b`` entity touch.

        ``contact.entity_a`` has ``type_a``, ``contact.entity_b`` has ``type_b``.
        ``phase`` is "enter" (the first step they touch; the default), "stay"
        (every later step) or "exit" (the step they part). The two kinds only
        ever meet if each one's ``collides_with`` names a layer the other is on;
        a configured game checks that at start-up. Without ``handler`` returns
        a decorator; otherwise returns ``handler``.
        """
        return self._registry.on(type_a, type_b, handler, phase=phase)

    def on_enter(self, type_a: type, type_b: type, handler: Handler | None = None) -> HandlerOrDecorator:
        """Register a handler for the first step a pair touches."""
        return self._registry.on_enter(type_a, type_b, handler)

    def on_stay(self, type_a: type, type_b: type, handler: Handler | None = None) -> HandlerOrDecorator:
        """Register a handler for every later step a pair keeps touching."""
        return self._registry.on_stay(type_a, type_b, handler)

    def on_exit(self, type_a: type, type_b: type, handler: Handler | None = None) -> HandlerOrDecorator:
        """Register a handler for the step a pair stops touching."""
        return self._registry.on_exit(type_a, type_b, handler)

    @property
    def rules(self) -> tuple[Rule, ...]:
        """Every registered rule (type_a, type_b, phase, handler), in registration order."""
        return self._registry.rules

    def remove(self, handler: Handler) -> int:
        """Unregister every rule calling ``handler``; returns how many were removed."""
        return self._registry.remove(handler)

    def __getattr__(self, name: str) -> Any:
        if name == "handlers":  # the old second spelling: say what to write instead
            raise AttributeError("CollisionSystem has no 'handlers': register rules with "
                                 "collisions.on(TypeA, TypeB, handler) (or on_enter / on_stay / on_exit); "
                                 "collisions.rules lists them")
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def add_wall(self, xmin: float, ymin: float, xmax: float, ymax: float, **kwargs: Any) -> int:
        """Add a static box wall (see :class:`~popecs.collisions.walls.Wall`); returns its index."""
        return self.walls.add(Wall(xmin, ymin, xmax, ymax, **kwargs))

    def set_solid(self, entity: int, solid: bool) -> None:
        """Make ``entity`` physical (True) or a sensor (False)."""
        self.world.columns.raw(SOLID)[self.world.row_of(entity)] = bool(solid)

    # -- the step -----------------------------------------------------------------
    def process(self, dt: float) -> None:
        """Run one collision step over the world's columns."""
        world = self.world
        cols = world.columns
        stats = CollisionStats(bodies=len(cols))
        self.stats = stats
        tracking = len(self._registry) > 0
        if not tracking:
            self.tracker = ContactTracker()
        skin = self.skin if tracking else 0.0
        pos, vel, radius = cols.pos, cols.vel, cols.radius

        i, j, shorten = self._candidates(pos, radius, skin)
        stats.candidates = self.broadphase.last_candidates
        stats.pairs = len(i)
        contacts = circle_contacts(pos, radius, i, j, skin=skin, shorten=shorten)
        overlapping = contacts.depth > 0
        solid = cols.column(SOLID)
        physical = overlapping & solid[contacts.i] & solid[contacts.j]
        stats.physical = int(np.count_nonzero(physical))
        fixed = cols.fixed
        if stats.physical:
            resolve(pos, vel, cols.mass, cols.bounciness, fixed | cols.absorber,
                    contacts.select(physical), separation=self.separation)
        if len(self.walls):
            b = world.border
            stats.wall_hits = self.walls.apply(pos, cols.prev_pos, vel, radius, cols.bounciness, solid & ~fixed,
                                               cols.layer, cols.mask, (0.5 * b.width, 0.5 * b.height))
        if stats.physical or stats.wall_hits:
            # pushing apart may have nudged a body past the border: the edge strategies have the last word
            # (a whole-column check, ~40 us at 10k; only bodies past an edge are touched)
            dead = apply_edges(world.border, pos, vel, radius, cols.bounciness, cols.edge_x, cols.edge_y)
            if len(dead):
                world.delete_rows_later(dead)
        self.last_contacts = contacts
        stats.contacts = int(np.count_nonzero(overlapping))
        if tracking:
            self._dispatch(contacts, overlapping)

    def _candidates(self, pos: np.ndarray, radius: np.ndarray, skin: float) -> tuple[
            np.ndarray, np.ndarray, Callable[[np.ndarray, np.ndarray, np.ndarray], None] | None]:
        """Broadphase pairs, including pairs that meet across a wrapping edge (then with a delta shortener)."""
        world = self.world
        cols = world.columns
        ghosts = None
        if len(radius) > 1:
            reach = 2.0 * float(radius.max()) + skin
            ghosts = wrap_ghosts(world.border, pos, cols.edge_x, cols.edge_y, reach)
        if ghosts is None:
            i, j = self.broadphase.pairs(pos, radius, cols.layer, cols.mask, margin=skin)
            return i, j, None
        gpos, source = ghosts
        gi, gj = self.broadphase.pairs(gpos, radius[source], cols.layer[source], cols.mask[source], margin=skin)
        i, j = real_pairs(source, gi, gj)
        border, ex, ey = world.border, cols.edge_x, cols.edge_y

        def shorten(d: np.ndarray, a: np.ndarray, b: np.ndarray) -> None:
            minimum_image(border, d, (ex[a] == WRAP) & (ex[b] == WRAP), (ey[a] == WRAP) & (ey[b] == WRAP))

        return i, j, shorten

    # -- handlers -----------------------------------------------------------------
    def _dispatch(self, contacts: Contacts, overlapping: np.ndarray) -> None:
        world, stats = self.world, self.stats
        entity = world.columns.entity
        ei, ej = entity[contacts.i], entity[contacts.j]
        keys = pair_keys(ei, ej)
        touching = overlapping | ((contacts.depth > -self.skin) & self.tracker.is_active(keys))
        idx = np.flatnonzero(touching)
        stats.contacts = len(idx)
        entered, stayed, exited = self.tracker.update(keys[idx])
        entered, stayed = idx[entered], idx[stayed]
        stats.enters, stats.stays, stats.exits = len(entered), len(stayed), len(exited)
        by_phase = {p: self._registry.for_phase(p) for p in ("enter", "stay", "exit")}
        world.activate()
        # (phase, key, contact index or -1) in a fixed order: exits, enters, stays, each by pair key;
        # only pairs that some rule of the phase may match reach Python
        events: list[tuple[str, int, int]] = []
        for phase, phase_keys, where in (("exit", exited, None), ("enter", keys[entered], entered),
                                         ("stay", keys[stayed], stayed)):
            rules = by_phase[phase]
            if not rules or len(phase_keys) == 0:
                continue
            keep = _may_match(rules, phase_keys)
            chosen = phase_keys[keep].tolist()
            at = where[keep].tolist() if where is not None else [-1] * len(chosen)
            events += [(phase, k, c) for k, c in zip(chosen, at, strict=True)]
        for n, (phase, key, c) in enumerate(events):
            try:
                self._deliver(phase, key, c, contacts, ei, by_phase[phase])
            except CollisionHandlerError:
                self._put_back(events[n + 1:])
                raise

    def _deliver(self, phase: str, key: int, c: int, contacts: Contacts, ei: np.ndarray, rules: list[Rule]) -> None:
        world, stats = self.world, self.stats
        lo, hi = split_key(key)
        if phase == "exit" and not (world.exists(lo) and world.exists(hi)):
            return  # a deleted entity gets no further events
        for rule in rules:
            if world.pending_delete(lo) or world.pending_delete(hi):
                return
            if esper.has_component(lo, rule.type_a) and esper.has_component(hi, rule.type_b):
                a, b = lo, hi
            elif esper.has_component(hi, rule.type_a) and esper.has_component(lo, rule.type_b):
                a, b = hi, lo
            else:
                continue
            normal, depth = self._geometry(a, b, c, contacts, ei)
            contact = Contact(a, b, normal, depth, phase, rule.type_a, rule.type_b)
            stats.handler_calls += 1
            try:
                rule.handler(world, contact)
            except Exception as exc:
                raise CollisionHandlerError(
                    f"collision {phase} handler {_name(rule.handler)} for {rule.type_a.__name__} entity {a} "
                    f"with {rule.type_b.__name__} entity {b} raised {type(exc).__name__}: {exc}",
                    entity_a=a, entity_b=b, type_a=rule.type_a, type_b=rule.type_b, phase=phase,
                    handler=rule.handler) from exc

    def _geometry(self, a: int, b: int, c: int, contacts: Contacts,
                  ei: np.ndarray) -> tuple[tuple[float, float], float]:
        """Normal from a to b and depth: from the contact found this step, or (exits) from positions now."""
        if c >= 0:
            nx, ny = contacts.normal[c]
            if int(ei[c]) != a:
                nx, ny = -nx, -ny
            return (float(nx), float(ny)), float(contacts.depth[c])
        world = self.world
        cols = world.columns
        ra, rb = world.row_of(a), world.row_of(b)
        d = cols.pos[rb] - cols.pos[ra]
        dist = float(np.hypot(d[0], d[1]))
        normal = (float(d[0] / dist), float(d[1] / dist)) if dist > 0 else (1.0, 0.0)
        return normal, float(cols.radius[ra] + cols.radius[rb] - dist)

    def _put_back(self, undelivered: list[tuple[str, int, int]]) -> None:
        """Undo the bookkeeping of events not delivered, so they fire next step instead."""
        enters = np.array([k for p, k, _ in undelivered if p == "enter"], dtype=np.int64)
        exits = np.array([k for p, k, _ in undelivered if p == "exit"], dtype=np.int64)
        self.tracker.forget(enters)
        self.tracker.remember(exits)


def _may_match(rules: Iterable[Rule], keys: np.ndarray) -> np.ndarray:
    """Which pair keys have an entity of the rarer type of at least one rule (a cheap superset of matches)."""
    lo, hi = keys >> 32, keys & 0xFFFFFFFF
    keep = np.zeros(len(keys), dtype=bool)
    for rule in rules:
        a, b = entities_with(rule.type_a), entities_with(rule.type_b)  # None: unknown, check one by one
        if a is None or b is None:
            return np.ones(len(keys), dtype=bool)
        rare = a if len(a) <= len(b) else b
        if not rare:
            continue
        ids = np.fromiter(rare, dtype=np.int64, count=len(rare))
        keep |= np.isin(lo, ids) | np.isin(hi, ids)
    return keep


def collision_plugin(world: World, **options: Any) -> CollisionSystem:
    """Give ``world`` its CollisionSystem and return it (calling it again returns the same system).

    Run it with the other systems, e.g. ``[*physics_systems(world), collision_plugin(world)]``;
    ``options`` go to :class:`CollisionSystem`. :func:`collisions_of` finds it again.
    """
    existing = _SYSTEMS.get(world)
    if existing is not None:
        if options:
            raise ValueError(f"world {world.name!r} already has a collision system; options {sorted(options)} "
                             "can only be given the first time")
        return existing
    system = CollisionSystem(world, **options)
    _SYSTEMS[world] = system
    return system


def collisions_of(world: World) -> CollisionSystem:
    """The collision system :func:`collision_plugin` gave ``world`` (LookupError if none)."""
    system = _SYSTEMS.get(world)
    if system is None:
        raise LookupError(f"world {world.name!r} has no collision system; call collision_plugin(world) first")
    return system
