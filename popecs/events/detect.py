"""Raising popecs' own events (hop, jump, score, hit, game_over, restart, fire, explode, contacts) by watching.

:class:`EventDetector` reads what the step did, in bulk and without
changing anything: the hoppers' running state, the players' Score and Health
values against the step before, the game's flow in ``world.resources``,
the shooting plugin's running totals there (``resources["combat"]``:
shots fired, kills), and the collision system's contacts of the configured kind pairs
(``[events.contacts]``). It runs after the rules and the game-state
system and before the deferred flush, so the contacts' rows are still
those the collision system measured. Nothing it keeps is world state.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from operator import attrgetter
from typing import Any, ClassVar

import numpy as np

from popecs.collisions.handlers import pair_keys
from popecs.ecs import priorities
from popecs.ecs.components import Health, Player, Score
from popecs.ecs.system import System
from popecs.events.queue import emit
from popecs.input.listeners import Hopper

#: a contact trigger: raise ``event`` when a body of the first kind starts touching one of the second
ContactPair = tuple[type, type]


def _values(comps: Sequence[Any], name: str, dtype: Any) -> np.ndarray:
    """One field of every component, as an array (a C-level map over them: bounded by the components: the
    players, or the hoppers, which the listener system reads the same way each step)."""
    return np.fromiter(map(attrgetter(name), comps), dtype=dtype, count=len(comps))


class _Watch:
    """The previous step's values of one component field per entity, to tell which went up or down."""

    def __init__(self, kind: type, field: str, among: type) -> None:
        self.kind, self.field, self.among = kind, field, among
        self.ids: np.ndarray = np.empty(0, dtype=np.int64)
        self.values = np.empty(0, dtype=np.float64)

    def changes(self, world: Any) -> tuple[np.ndarray, np.ndarray]:
        """(entity ids, value change) of the entities that had the component last step and still do."""
        ids = world.ids_with(self.kind, self.among)
        comps = world.cached(("events.watch", self.kind, self.among),
                             lambda: [world.component(e, self.kind) for e in ids.tolist()])  # bounded by the players
        values = _values(comps, self.field, np.float64)
        if ids is self.ids:  # the same cached index as last step: the same entities, in the same order
            delta = values - self.values
        else:
            at = np.searchsorted(self.ids, ids)
            at[at == len(self.ids)] = 0
            known = (self.ids[at] == ids) if len(self.ids) else np.zeros(len(ids), dtype=bool)
            delta = np.zeros(len(ids), dtype=np.float64)
            delta[known] = values[known] - self.values[at[known]]
        self.ids, self.values = ids, values
        return ids, delta


class EventDetector(System):
    """Raises hop, jump, score, hit, game_over, restart, fire, explode and the contact events of a step (read only).

    ``names`` limits which of the built-in events it looks for (each costs
    a little per step); ``contacts`` maps an event name to the kind pairs
    whose starting contacts raise it. ``collisions`` is the game's
    CollisionSystem (its ``last_contacts``), needed only for contacts.
    """

    priority = priorities.LIFECYCLE + 10
    keeps_time = True

    BUILT_IN = ("hop", "jump", "score", "hit", "game_over", "restart", "fire", "explode")

    #: events read from the shooting plugin's running totals (``world.resources["combat"]``): event -> total
    COMBAT: ClassVar[dict[str, str]] = {"fire": "shots", "explode": "kills"}

    def __init__(self, world: Any, *, names: Sequence[str] = BUILT_IN,
                 contacts: Mapping[str, Sequence[ContactPair]] | None = None, collisions: Any = None) -> None:
        super().__init__(world)
        self.names = frozenset(names)
        unknown = self.names - set(self.BUILT_IN)
        if unknown:
            raise ValueError(f"EventDetector can raise {', '.join(self.BUILT_IN)}; not {', '.join(sorted(unknown))}")
        self.contacts = {name: [tuple(p) for p in pairs] for name, pairs in (contacts or {}).items()}
        if self.contacts and collisions is None:
            raise ValueError("contact events need the game's collision system (collisions=game.collisions)")
        self.collisions = collisions
        self._touching: dict[tuple[str, int], np.ndarray] = {}  # (event, pair index) -> sorted pair keys
        self._scores = _Watch(Score, "value", Player)
        self._health = _Watch(Health, "value", Player)
        self._time: float | None = None
        self._flow: tuple[bool, int] | None = None
        self._combat: dict[str, int] = {}

    # -- the step -----------------------------------------------------------------
    def process(self, dt: float) -> None:
        world = self.world
        if self.names & {"hop", "jump"}:
            self._hops()
        if "score" in self.names:
            self._rises(self._scores, "score", up=True)
        if "hit" in self.names:
            self._rises(self._health, "hit", up=False)
        if self.names & {"game_over", "restart"}:
            flow = (bool(world.resources.get("game_over", False)), int(world.resources.get("restarts", 0)))
            if self._flow is not None:
                if flow[1] > self._flow[1] and "restart" in self.names:
                    emit(world, "restart", flow[1] - self._flow[1])
                if flow[0] and not self._flow[0] and "game_over" in self.names:
                    emit(world, "game_over")
            self._flow = flow
        if self.names & self.COMBAT.keys():
            self._combat_events()
        if self.contacts:
            self._contact_events()
        self._time = world.time

    def _combat_events(self) -> None:
        """fire / explode: how far the shooting plugin's totals of shots / kills rose this step."""
        totals = self.world.resources.get("combat")
        if not isinstance(totals, dict):
            self._combat = {}
            return
        for name, key in self.COMBAT.items():  # two totals
            now = int(totals.get(key, 0))
            rise = now - self._combat.get(key, 0)
            self._combat[key] = now
            if rise > 0 and name in self.names:
                emit(self.world, name, rise)

    def _hops(self) -> None:
        """A hop started this step where a hopper's ``last_hop`` is now (and time moved: not while frozen)."""
        world = self.world

        def build() -> tuple[list[Any], np.ndarray]:
            ids = world.ids_with(Hopper)
            rows = world.rows_of(ids, missing=-1)
            keep = rows >= 0
            return [world.component(e, Hopper) for e in ids[keep].tolist()], rows[keep]

        comps, rows = world.cached(("events.hoppers",), build)
        if not comps or self._time == world.time:
            return
        started = _values(comps, "last_hop", np.float64) == world.time
        if not started.any():
            return
        pos = world.columns.pos
        if "hop" in self.names:
            emit(world, "hop", int(started.sum()), pos[rows[started]])
        if "jump" in self.names:
            first = started & (_values(comps, "chain", np.int64) == 1)
            if first.any():
                emit(world, "jump", int(first.sum()), pos[rows[first]])

    def _rises(self, watch: _Watch, name: str, up: bool) -> None:
        """``name`` once for each entity whose watched value went up (``up``) or down since the last step."""
        world = self.world
        ids, delta = watch.changes(world)
        if not len(delta):
            return
        changed = delta > 0 if up else delta < 0
        if changed.any():
            rows = world.rows_of(ids[changed], missing=-1)
            positions = world.columns.pos[rows] if (rows >= 0).all() else None
            emit(world, name, int(changed.sum()), positions)

    def _contact_events(self) -> None:
        """Each configured kind pair: the contacts that started touching this step (the collision system's skin
        keeps a resting pair touching, so it raises its event once)."""
        world = self.world
        contacts = getattr(self.collisions, "last_contacts", None)
        if contacts is None:
            return
        if not len(contacts.i):  # nothing touches: every pair stopped touching (the common step, made cheap)
            self._touching.clear()
            return
        ci = np.asarray(contacts.i, dtype=np.intp)
        cj = np.asarray(contacts.j, dtype=np.intp)
        depth = np.asarray(contacts.depth, dtype=np.float64)
        skin = float(getattr(self.collisions, "skin", 0.0))
        n = len(world.columns)
        entity = world.columns.entity

        def mask(kind: type) -> np.ndarray:
            def build() -> np.ndarray:
                found = np.zeros(n, dtype=bool)
                found[world.rows_with(kind)] = True
                return found
            found: np.ndarray = world.cached(("events.rows", kind, n), build)  # until entities come or go
            return found

        for name, pairs in self.contacts.items():  # bounded by the configured triggers
            total, where = 0, []
            for k, (kind_a, kind_b) in enumerate(pairs):
                a, b = mask(kind_a), mask(kind_b)
                match = (a[ci] & b[cj]) | (a[cj] & b[ci])
                i, j, d = ci[match], cj[match], depth[match]
                if not len(i):
                    self._touching.pop((name, k), None)
                    continue
                keys = pair_keys(entity[i], entity[j])
                before = self._touching.get((name, k))
                was = np.isin(keys, before) if before is not None else np.zeros(len(keys), dtype=bool)
                touching = (d > 0) | (was & (d > -skin))
                self._touching[(name, k)] = np.unique(keys[touching])
                new = touching & ~was
                if new.any():
                    total += int(new.sum())
                    where.append(0.5 * (world.columns.pos[i[new]] + world.columns.pos[j[new]]))
            if total:
                emit(world, name, total, np.concatenate(where))
