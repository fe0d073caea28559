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
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any

import numpy as np

from popecs.collisions import _batch_kernels, _kernels
from popecs.collisions._dispatch_kernels import orient_contacts
from popecs.collisions.broadphase import SweepBroadphase
from popecs.collisions.handlers import (AnyHandler, CollisionHandlerError, ContactEvents, ContactTracker,
                                        HandlerOrDecorator, HandlerRegistry, Phase, Rule, _name)
from popecs.collisions.narrowphase import Contacts
from popecs.collisions.response import (CONTACT_MARGIN, POSITION_ITERATIONS, REST_STEPS, SOLVERS,
                                        VELOCITY_ITERATIONS, check_iterations, respond)
from popecs.collisions.teams import TEAM, drop_teammates
from popecs.collisions.walls import Wall, WallHits, Walls
from popecs.collisions.wrap import real_pairs
from popecs.ecs.worlds import WORLD
from popecs.ecs import priorities
from popecs.ecs.columns import ColumnSpec
from popecs.ecs.kinds import KindIndex
from popecs.ecs.system import System
from popecs.physics.border import WRAP, wrap_ghosts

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
    handler_calls: int = 0    # handler invocations: one per pair (one-pair form), one per batch (bulk form)

    def as_dict(self) -> dict[str, int]:
        """The counts as a plain dict."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


class CollisionSystem(System):
    """Collisions for one world: bulk physical response plus typed rule handlers and static walls.

    Rules are registered on the system itself, the one spelling::

        game.collisions.on(Player, Coin, pick_up)            # enter (the default)
        game.collisions.on(Player, Hoop, leave, phase="exit")  # or on_enter / on_stay / on_exit

    :attr:`rules` lists them, :meth:`remove` takes one back; ``walls`` are the
    static walls, ``stats`` the last step's :class:`CollisionStats`. A rule
    with ``bulk=True`` gets all of a step's events at once as arrays
    (:class:`~popecs.collisions.handlers.ContactEvents`). ``kinds`` (a
    :class:`KindIndex`) answers "which of these entities have kind K" in one
    numpy gather, for the dispatch and for bulk handlers alike
    (``collisions.kinds.has(Hoop, events.entity_b)``).
    """

    priority = priorities.COLLISIONS

    def __init__(self, world: World, *, skin: float = 0.01, separation: float = 1.0,
                 velocity_iterations: int = VELOCITY_ITERATIONS, position_iterations: int = POSITION_ITERATIONS,
                 rest_steps: float = REST_STEPS, contact_margin: float = CONTACT_MARGIN,
                 solver: str = "iterated") -> None:
        super().__init__(world)
        if not (np.isfinite(skin) and skin >= 0):
            raise ValueError(f"CollisionSystem skin must be finite and >= 0, got {skin!r}")
        if not 0.0 <= separation <= 1.0:
            raise ValueError(f"CollisionSystem separation must be in [0, 1], got {separation!r}")
        check_iterations("CollisionSystem", velocity_iterations, position_iterations, rest_steps)
        if not (np.isfinite(contact_margin) and contact_margin >= 0):
            raise ValueError(f"CollisionSystem contact_margin must be finite and >= 0, got {contact_margin!r}")
        if solver not in SOLVERS:
            raise ValueError(f"CollisionSystem solver must be one of {', '.join(map(repr, SOLVERS))}, got {solver!r}")
        world.add_column(SOLID, SOLID_SPEC)
        self.skin = float(skin)
        self.separation = float(separation)
        self.velocity_iterations = int(velocity_iterations)
        self.position_iterations = int(position_iterations)
        self.rest_steps = float(rest_steps)
        self.contact_margin = float(contact_margin) if solver == "iterated" else 0.0
        self.solver = solver
        self._registry = HandlerRegistry()  # internal: register through on() / on_enter() / ...
        self.walls = Walls()
        self.broadphase = SweepBroadphase()
        self.tracker = ContactTracker()
        self.wall_tracker = ContactTracker()  # (entity << 32) | wall index, while a rule names Wall
        self.kinds: KindIndex = world.kinds  # the world's cached index arrays (world.ids_with / rows_with)
        self.stats = CollisionStats()
        self.last_contacts = Contacts.empty()
        world.add_state_hook("collisions.touching", self._touching_state, self._restore_touching)

    def _touching_state(self) -> list[int]:
        """The pairs touching after the last step, for save files and digests.

        Body pairs as their pair keys; body-wall pairs as ``-1 - key`` (so a
        game without wall rules saves exactly what it always did).
        """
        return self.tracker.active.tolist() + (-1 - self.wall_tracker.active).tolist()

    def _restore_touching(self, keys: list[int] | None) -> None:
        every = np.array(sorted(keys or []), dtype=np.int64)
        self.tracker = ContactTracker()
        self.tracker.active = every[every >= 0]
        self.wall_tracker = ContactTracker()
        self.wall_tracker.active = np.sort(-1 - every[every < 0])

    # -- registration ------------------------------------------------------------
    def on(self, type_a: type, type_b: type, handler: AnyHandler | None = None, *,
           phase: Phase = "enter", bulk: bool = False) -> HandlerOrDecorator:
        """Call ``handler(world, contact)`` when a ``type_a`` entity and a ``type_b`` entity touch.

        ``contact.entity_a`` has ``type_a``, ``contact.entity_b`` has ``type_b``.
        ``phase`` is "enter" (the first step they touch; the default), "stay"
        (every later step) or "exit" (the step they part). The two kinds only
        ever meet if each one's ``collides_with`` names a layer the other is on;
        a configured game checks that at start-up. Without ``handler`` returns
        a decorator; otherwise returns ``handler``.

        ``bulk=True``: call ``handler(world, events)`` once a step with all of
        the rule's events as a :class:`~popecs.collisions.handlers.ContactEvents`
        (arrays of entities, rows, normals, depths): the form for rules that
        can see thousands of contacts. Either kind may be
        :class:`~popecs.collisions.walls.Wall` (the static walls).
        """
        return self._registry.on(type_a, type_b, handler, phase=phase, bulk=bulk)

    def on_enter(self, type_a: type, type_b: type, handler: AnyHandler | None = None, *,
                 bulk: bool = False) -> HandlerOrDecorator:
        """Register a handler for the first step a pair touches."""
        return self._registry.on_enter(type_a, type_b, handler, bulk=bulk)

    def on_stay(self, type_a: type, type_b: type, handler: AnyHandler | None = None, *,
                bulk: bool = False) -> HandlerOrDecorator:
        """Register a handler for every later step a pair keeps touching."""
        return self._registry.on_stay(type_a, type_b, handler, bulk=bulk)

    def on_exit(self, type_a: type, type_b: type, handler: AnyHandler | None = None, *,
                bulk: bool = False) -> HandlerOrDecorator:
        """Register a handler for the step a pair stops touching."""
        return self._registry.on_exit(type_a, type_b, handler, bulk=bulk)

    @property
    def rules(self) -> tuple[Rule, ...]:
        """Every registered rule (type_a, type_b, phase, handler), in registration order."""
        return self._registry.rules

    def remove(self, handler: AnyHandler) -> int:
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
        if not tracking and len(self.tracker.active):
            self.tracker = ContactTracker()
        if not (tracking and self._registry.uses_walls) and len(self.wall_tracker.active):
            self.wall_tracker = ContactTracker()
        skin = max(self.skin if tracking else 0.0, self.contact_margin)  # pairs this near reach the solver
        pos, radius = cols.pos, cols.radius

        contacts, n_overlapping = self._contacts(cols, pos, radius, skin)
        if cols.has_column(TEAM):  # a shot never meets its own team (popecs.collisions.teams)
            contacts, n_overlapping = drop_teammates(contacts, cols.column(TEAM), n_overlapping)
        overlapping = contacts.depth > 0 if tracking else None
        stats.physical, stats.wall_hits, dead = respond(
            cols, world.border, self.walls, contacts, cols.column(SOLID), dt, solver=self.solver,
            separation=self.separation, margin=self.contact_margin, velocity_iterations=self.velocity_iterations,
            position_iterations=self.position_iterations, rest_steps=self.rest_steps)
        if len(dead):
            world.delete_rows_later(dead)
        self.last_contacts = contacts
        stats.contacts = n_overlapping
        if overlapping is not None:
            self._dispatch(contacts, overlapping)

    def _contacts(self, cols: Any, pos: np.ndarray, radius: np.ndarray, skin: float) -> tuple[Contacts, int]:
        """Broadphase then narrowphase (one compiled call): this step's contacts, and how many overlap.

        Pairs that meet across a wrapping edge are found through ghosts and
        measured the short way round (see :mod:`popecs.collisions.wrap`).
        """
        stats = self.stats
        ex, ey = cols.edge_x, cols.edge_y
        if len(radius) > 1 and _kernels.any_code(ex, ey, WRAP):
            ghosts = wrap_ghosts(self.world.border, pos, ex, ey, 2.0 * float(radius.max()) + skin)
            if ghosts is not None:
                gpos, source = ghosts
                gi, gj = self.broadphase.pairs(gpos, radius[source], cols.layer[source], cols.mask[source],
                                               margin=skin)
                i, j = real_pairs(source, gi, gj)
                stats.candidates = self.broadphase.last_candidates
                stats.pairs = len(i)
                border = self.world.border
                ci, cj, normal, depth, n_overlapping = _kernels.circle_contacts(
                    pos, radius, i, j, skin, True, ex, ey, WRAP, border.width, border.height)
                return Contacts(ci, cj, normal, depth), n_overlapping
        batch = self.world.batch
        if batch is not None and batch.count > 1:  # a batch of worlds: bodies of different worlds never meet
            i, j = same_world_pairs(self.broadphase, self.world.border, cols.column(WORLD), pos, radius, cols.layer,
                                    cols.mask, skin)
            stats.candidates, stats.pairs = self.broadphase.last_candidates, len(i)
            ci, cj, normal, depth, n_overlapping = _kernels.circle_contacts(
                pos, radius, i, j, skin, False, _NO_EDGES, _NO_EDGES, 0, 1.0, 1.0)
            return Contacts(ci, cj, normal, depth), n_overlapping
        ci, cj, normal, depth, stats.pairs, n_overlapping = self.broadphase.contacts(
            pos, radius, cols.layer, cols.mask, margin=skin, skin=skin)
        stats.candidates = self.broadphase.last_candidates
        return Contacts(ci, cj, normal, depth), n_overlapping

    # -- handlers -----------------------------------------------------------------
    def _dispatch(self, contacts: Contacts, overlapping: np.ndarray) -> None:
        """Tell enter / stay / exit apart, then give each rule its batch of events (bulk, or pair by pair)."""
        world, stats = self.world, self.stats
        world.activate()
        entity = world.columns.entity
        ci, cj = contacts.i.astype(np.intp, copy=False), contacts.j.astype(np.intp, copy=False)
        keys, entered, stayed, exited = self.tracker.classify(
            entity, ci, cj, np.ascontiguousarray(overlapping, dtype=np.bool_),
            np.ascontiguousarray(contacts.depth, dtype=np.float64), self.skin)
        stats.contacts = len(entered) + len(stayed)
        stats.enters, stats.stays, stats.exits = len(entered), len(stayed), len(exited)
        phases = {p: self._registry.for_phase(p) for p in ("exit", "enter", "stay")}
        bodies: dict[str, _PairTable] = {}
        for phase, at in (("enter", entered), ("stay", stayed)):
            if any(not _is_wall_rule(r) for r in phases[phase]) and len(at):
                bodies[phase] = _oriented_table(phase, entity, ci, cj, contacts, keys, at)
        if any(not _is_wall_rule(r) for r in phases["exit"]) and len(exited):
            bodies["exit"] = self._exit_table(exited)
        walls = self._wall_tables() if self._registry.uses_walls else {}
        # exits, then enters, then stays; within a phase rule by rule (registration order); events by pair key
        todo: list[tuple[Rule, _PairTable]] = []
        for phase in ("exit", "enter", "stay"):
            for rule in phases[phase]:
                table = (walls if _is_wall_rule(rule) else bodies).get(phase)
                if table is not None and len(table.key):
                    todo.append((rule, table))
        for n, (rule, table) in enumerate(todo):
            events, chosen = self._batch(rule, table)
            if events is None:
                continue
            try:
                if rule.bulk:
                    stats.handler_calls += 1
                    self._call_bulk(rule, events)
                else:
                    self._call_each(rule, events)
            except _Undelivered as cut:
                later = [(t, _matching(self.kinds, r, t)) for r, t in todo[n + 1:]]
                self._put_back([(table, chosen[cut.start:]), *later])
                raise cut.error from cut.error.__cause__

    def _batch(self, rule: Rule, table: _PairTable) -> tuple[ContactEvents | None, np.ndarray]:
        """The rule's events in ``table`` (none of an entity pending delete now), and their indices in it."""
        forward, chosen = _match(self.kinds, rule, table)
        if len(chosen):
            pending = self.world.pending_delete_ids()
            if len(pending):
                alive = ~np.isin(table.lo[chosen], pending)
                if not table.wall:
                    alive &= ~np.isin(table.hi[chosen], pending)
                forward, chosen = forward[alive], chosen[alive]
        if len(chosen) == 0:
            return None, chosen
        if len(chosen) == len(table.key) and forward.all():  # every event, as is (a Ball-Ball rule in a crowd)
            return ContactEvents(table.phase, rule.type_a, rule.type_b, table.lo, table.hi, table.row_lo,
                                 table.row_hi, table.normal, table.depth), chosen
        lo, hi, rlo, rhi = table.lo[chosen], table.hi[chosen], table.row_lo[chosen], table.row_hi[chosen]
        normal = table.normal[chosen]
        if forward.all():  # e.g. every same-kind rule (Ball with Ball): a is the lower id
            return ContactEvents(table.phase, rule.type_a, rule.type_b, lo, hi, rlo, rhi, normal,
                                 table.depth[chosen]), chosen
        if not forward.any():
            return ContactEvents(table.phase, rule.type_a, rule.type_b, hi, lo, rhi, rlo, -normal,
                                 table.depth[chosen]), chosen
        sign = np.where(forward, 1.0, -1.0)[:, None]
        events = ContactEvents(table.phase, rule.type_a, rule.type_b, np.where(forward, lo, hi),
                               np.where(forward, hi, lo), np.where(forward, rlo, rhi), np.where(forward, rhi, rlo),
                               normal * sign, table.depth[chosen])
        return events, chosen

    def _call_bulk(self, rule: Rule, events: ContactEvents) -> None:
        try:
            rule.handler(self.world, events)
        except Exception as exc:
            a, b = int(events.entity_a[0]), int(events.entity_b[0])
            error = CollisionHandlerError(
                f"collision {events.phase} bulk handler {_name(rule.handler)} for {rule.type_a.__name__} with "
                f"{rule.type_b.__name__} ({len(events)} events, the first {rule.type_a.__name__} entity {a} with "
                f"{rule.type_b.__name__} entity {b}) raised {type(exc).__name__}: {exc}",
                entity_a=a, entity_b=b, type_a=rule.type_a, type_b=rule.type_b, phase=events.phase,
                handler=rule.handler, events=events)
            error.__cause__ = exc
            raise _Undelivered(error, len(events)) from exc

    def _call_each(self, rule: Rule, events: ContactEvents) -> None:
        """The one-pair form over a batch: one call per event, skipping entities an earlier call put up for deletion."""
        world, stats = self.world, self.stats
        wall_a, wall_b = rule.type_a is Wall, rule.type_b is Wall
        for k, contact in enumerate(events):
            a, b = contact.entity_a, contact.entity_b
            if (not wall_a and world.pending_delete(a)) or (not wall_b and world.pending_delete(b)):
                continue
            stats.handler_calls += 1
            try:
                rule.handler(world, contact)
            except Exception as exc:
                error = CollisionHandlerError(
                    f"collision {contact.phase} handler {_name(rule.handler)} for {rule.type_a.__name__} "
                    f"{'wall' if wall_a else 'entity'} {a} with {rule.type_b.__name__} "
                    f"{'wall' if wall_b else 'entity'} {b} raised {type(exc).__name__}: {exc}",
                    entity_a=a, entity_b=b, type_a=rule.type_a, type_b=rule.type_b, phase=contact.phase,
                    handler=rule.handler)
                error.__cause__ = exc
                raise _Undelivered(error, k + 1) from exc

    def _exit_table(self, exited: np.ndarray) -> _PairTable:
        """Pairs that parted, both still alive, with their normal and depth from the positions now."""
        lo, hi = exited >> 32, exited & 0xFFFFFFFF
        row_lo, row_hi = self._rows_of(lo), self._rows_of(hi)
        keep = (row_lo >= 0) & (row_hi >= 0)  # a deleted entity gets no further events
        lo, hi, row_lo, row_hi, key = lo[keep], hi[keep], row_lo[keep], row_hi[keep], exited[keep]
        cols = self.world.columns
        d = cols.pos[row_hi] - cols.pos[row_lo]
        dist = np.hypot(d[:, 0], d[:, 1])
        normal = np.tile([1.0, 0.0], (len(key), 1))
        apart = dist > 0
        normal[apart] = d[apart] / dist[apart, None]
        return _PairTable("exit", lo, hi, row_lo, row_hi, normal, cols.radius[row_lo] + cols.radius[row_hi] - dist,
                          key)

    def _rows_of(self, entities: np.ndarray) -> np.ndarray:
        """Column rows of body entities (-1 for one with no row), from the world's entity -> row table."""
        return self.world.rows_of(entities, missing=-1)

    def _wall_tables(self) -> dict[str, _PairTable]:
        """This step's body-wall contacts by phase: the walls' hits, plus touching pairs kept within the skin."""
        world = self.world
        cols = world.columns
        entity = cols.entity
        walls = self.walls
        hits = walls.last_hits if len(walls) else WallHits.empty()
        hit_keys = (entity[hits.row].astype(np.int64) << 32) | hits.wall.astype(np.int64)
        hit_keys, first = np.unique(hit_keys, return_index=True)  # a body resolved twice on one wall: the first hit
        rows, wall, normal, depth = hits.row[first], hits.wall[first], hits.normal[first], hits.depth[first]
        was = self.wall_tracker.active
        kept = was[~np.isin(was, hit_keys, assume_unique=True)]
        k_rows, k_walls = self._rows_of(kept >> 32), (kept & 0xFFFFFFFF).astype(np.intp)
        valid = (k_rows >= 0) & (k_walls < len(walls))
        kept, k_rows, k_walls = kept[valid], k_rows[valid], k_walls[valid]
        gap, k_normal = walls.gaps(k_rows, k_walls, cols.pos, cols.radius)
        still = gap < self.skin
        keys = np.concatenate([hit_keys, kept[still]])
        rows = np.concatenate([rows, k_rows[still]])
        wall = np.concatenate([wall, k_walls[still]])
        normal = np.concatenate([normal.reshape(-1, 2), k_normal[still]])
        depth = np.concatenate([depth, -gap[still]])
        entered, stayed, exited = self.wall_tracker.update(keys)
        out_rows, out_walls = self._rows_of(exited >> 32), (exited & 0xFFFFFFFF).astype(np.intp)
        alive = (out_rows >= 0) & (out_walls < len(walls))
        exited, out_rows, out_walls = exited[alive], out_rows[alive], out_walls[alive]
        out_gap, out_normal = walls.gaps(out_rows, out_walls, cols.pos, cols.radius)
        tables = {"exit": _PairTable("exit", exited >> 32, out_walls.astype(np.int64), out_rows,
                                     np.full(len(exited), -1, np.intp), out_normal, -out_gap, exited, wall=True)}
        for phase, at in (("enter", entered), ("stay", stayed)):
            tables[phase] = _PairTable(phase, keys[at] >> 32, wall[at].astype(np.int64), rows[at],
                                       np.full(len(at), -1, np.intp), normal[at], depth[at], keys[at], wall=True)
        return tables

    def _put_back(self, undelivered: list[tuple[_PairTable, np.ndarray]]) -> None:
        """Undo the bookkeeping of events not delivered, so they fire next step instead."""
        for table, at in undelivered:
            tracker = self.wall_tracker if table.wall else self.tracker
            keys = table.key[at]
            if table.phase == "enter":
                tracker.forget(keys)
            elif table.phase == "exit":
                tracker.remember(keys)


class _Undelivered(Exception):
    """Internal: a handler raised; ``start`` is the first event of the batch not delivered."""

    def __init__(self, error: CollisionHandlerError, start: int) -> None:
        super().__init__(str(error))
        self.error = error
        self.start = start


@dataclass
class _PairTable:
    """One phase's touching pairs as arrays: lo / hi entity (hi: the wall index for walls), rows, normal lo->hi."""

    phase: str
    lo: np.ndarray
    hi: np.ndarray
    row_lo: np.ndarray
    row_hi: np.ndarray
    normal: np.ndarray
    depth: np.ndarray
    key: np.ndarray
    wall: bool = False


def _contact_table(phase: str, contacts: Contacts, ei: np.ndarray, ej: np.ndarray, keys: np.ndarray,
                   at: np.ndarray) -> _PairTable:
    """The contacts at indices ``at`` (sorted by key), oriented from the lower entity id to the higher."""
    a, b = ei[at].astype(np.int64, copy=False), ej[at].astype(np.int64, copy=False)
    ri, rj = contacts.i[at].astype(np.intp, copy=False), contacts.j[at].astype(np.intp, copy=False)
    normal, depth = contacts.normal[at], contacts.depth[at]
    flip = a > b
    if flip.any():  # rows are mostly in id order, so this is the exception
        a, b = np.where(flip, b, a), np.where(flip, a, b)
        ri, rj = np.where(flip, rj, ri), np.where(flip, ri, rj)
        normal[flip] *= -1.0
    return _PairTable(phase, a, b, ri, rj, normal, depth, keys[at])


def _oriented_table(phase: str, entity: np.ndarray, ci: np.ndarray, cj: np.ndarray, contacts: Contacts,
                    keys: np.ndarray, at: np.ndarray) -> _PairTable:
    """:func:`_contact_table` in one compiled pass (the numpy form stays as its tested reference)."""
    lo, hi, row_lo, row_hi, normal, depth, key = orient_contacts(
        entity, ci, cj, np.ascontiguousarray(contacts.normal, dtype=np.float64),
        np.ascontiguousarray(contacts.depth, dtype=np.float64), keys, at)
    return _PairTable(phase, lo, hi, row_lo, row_hi, normal, depth, key)


def _is_wall_rule(rule: Rule) -> bool:
    return rule.type_a is Wall or rule.type_b is Wall


def _match(kinds: KindIndex, rule: Rule, table: _PairTable) -> tuple[np.ndarray, np.ndarray]:
    """(forward, chosen): the indices in ``table`` the rule matches, and whether each has a = lo (b = hi)."""
    if table.wall:
        if rule.type_b is Wall:  # (body, wall): the body is lo, so forward
            chosen = np.flatnonzero(kinds.has(rule.type_a, table.lo))
            return np.ones(len(chosen), dtype=bool), chosen
        chosen = np.flatnonzero(kinds.has(rule.type_b, table.lo))
        return np.zeros(len(chosen), dtype=bool), chosen
    if kinds.every_body(rule.type_a) and kinds.every_body(rule.type_b):  # e.g. Ball with Ball among Balls only
        return np.ones(len(table.key), dtype=bool), np.arange(len(table.key))
    forward = kinds.has(rule.type_a, table.lo) & kinds.has(rule.type_b, table.hi)
    if rule.type_a is rule.type_b or forward.all():  # a same-kind pair is always forward when it matches
        chosen = np.flatnonzero(forward)
        return forward[chosen], chosen
    backward = ~forward & kinds.has(rule.type_a, table.hi) & kinds.has(rule.type_b, table.lo)
    chosen = np.flatnonzero(forward | backward)
    return forward[chosen], chosen


def _matching(kinds: KindIndex, rule: Rule, table: _PairTable) -> np.ndarray:
    return _match(kinds, rule, table)[1]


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


_NO_EDGES = np.empty(0, dtype=np.int8)
#: worlds of at most this many bodies have their pairs tested directly (bigger ones are swept)
SMALL_WORLD = 64
#: how far apart (in world sizes plus reach) the worlds of a batch are laid out for the broadphase alone
_CELL_PAD = 4.0


def same_world_pairs(broadphase: Any, border: Any, world_index: np.ndarray, pos: np.ndarray, radius: np.ndarray,
                     layer: np.ndarray, mask: np.ndarray, skin: float) -> tuple[np.ndarray, np.ndarray]:
    """The broadphase's row pairs of a batch of worlds, only pairs within one world (see :mod:`popecs.ecs.worlds`).

    Many small worlds (at most ``SMALL_WORLD`` bodies each): every pair of
    each world is tested directly (one compiled pass, work the sum of
    n_k**2). Bigger worlds: for the sweep alone each world's bodies are
    moved into a cell of their own on a grid (cells a world's size plus a
    reach apart), so the sweep never looks across worlds, and the pairs then
    keep those of one world only (a body outside its border may reach a
    neighbour's cell); the sweep's margin is a hair wider than the skin so
    the offsets' rounding never loses a pair. Either way the narrowphase
    measures the true positions: every contact is the one the world finds alone.
    """
    k = int(world_index.max()) + 1 if len(world_index) else 1
    i, j, biggest = _batch_kernels.world_pairs(np.ascontiguousarray(world_index, dtype=np.int64), k, pos, radius,
                                               np.ascontiguousarray(layer, dtype=np.uint32),
                                               np.ascontiguousarray(mask, dtype=np.uint32), 0.5 * skin, SMALL_WORLD)
    if biggest <= SMALL_WORLD:
        broadphase.last_candidates = len(i)
        return i, j
    reach = 2.0 * float(radius.max()) + skin if len(radius) else skin
    cols_per_row = max(1, int(np.ceil(np.sqrt(k))))
    cell_w = border.width + _CELL_PAD * reach + 1.0
    cell_h = border.height + _CELL_PAD * reach + 1.0
    shifted = np.empty_like(pos)
    shifted[:, 0] = pos[:, 0] + (world_index % cols_per_row) * cell_w
    shifted[:, 1] = pos[:, 1] + (world_index // cols_per_row) * cell_h
    margin = skin + 1e-9 * cols_per_row * max(cell_w, cell_h)  # far above the offsets' rounding (~1e-15 of it)
    i, j = broadphase.pairs(shifted, radius, layer, mask, margin=margin)
    keep = world_index[i] == world_index[j]
    return i[keep], j[keep]
