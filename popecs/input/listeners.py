"""Listeners: Pop's controls as components, run by one ListenerSystem.

Hopper, Arrow and Scooter are here; Car and Spaceship in
:mod:`popecs.input.vehicles`, Cursor (follow the mouse) in
:mod:`popecs.input.cursor`.

A listener component on a body turns the world's
:class:`~popecs.input.state.InputState` into motion once per step, right
after input is sampled (priorities.LISTENERS). Listeners write the body's
velocity and its *own* acceleration (the ``acc`` column); forces such as
gravity stay forces and add to it in the integrator. Tunables are plain
dataclass fields (so configurations set them and save files keep them);
fields after the tunables hold the listener's running state.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from popecs.ecs import priorities
from popecs.ecs import validate as v
from popecs.ecs.components import component
from popecs.ecs.system import System
from popecs.input import _kernels
from popecs.input._listen import _direction, _field, _per_listener, _rows
from popecs.input.cursor import Cursor
from popecs.input.state import InputState
from popecs.input.vehicles import Car, Spaceship

_EPS = 1e-9


@component
@dataclass
class Hopper:
    """Pop's cListenerHopper: walk left/right, hop with a short upward thrust that beats gravity.

    Left/Right set vx to -/+ ``walk_speed`` (neither, or both: vx = 0).
    Pressing a hop action (``hop_actions``: "hop" or "up") starts a hop when
    at least ``hop_wait`` s passed since the last one: while the key stays
    held, the body's own acceleration is ``hop_acceleration`` upward, for at
    most ``hop_time`` s in all (the last step gets the remaining fraction, so
    holding longer never adds height). Releasing ends the hop, but not before
    ``hop_min_time`` s of thrust: a short tap still gives a real hop.

    A new hop in mid-air adds to the current one, as in Pop, up to a
    ``ceiling``: the thrust never makes the body rise (by the ballistic apex
    under its current forces) with its top above world height ``ceiling``
    (inf: no ceiling), so chained hops level off instead of flying away.
    Gravity is read from the body's ``force_acc`` (the last step's, as
    listeners run before forces). ``max_chain`` is how many hops one flight
    may chain (0: no limit and no ground check, as in Pop); the count starts
    again when the body stands on the ``ground`` (a world height; None: the
    border's bottom, filled in by the ListenerSystem).
    """

    walk_speed: float = 6.0
    hop_acceleration: float = 60.0
    hop_time: float = 0.2
    hop_wait: float = 0.4
    hop_min_time: float = 0.0
    ceiling: float = math.inf
    max_chain: int = 0
    ground: float | None = None
    left_action: str = "left"
    right_action: str = "right"
    hop_actions: tuple[str, ...] = ("hop", "up")
    # running state
    hop_held: bool = False
    last_hop: float = -1e9
    thrust_left: float = 0.0
    hops: int = 0
    forced_left: float = 0.0
    chain: int = 0

    def __post_init__(self) -> None:
        self.walk_speed = v.non_negative("Hopper.walk_speed", self.walk_speed)
        self.hop_acceleration = v.non_negative("Hopper.hop_acceleration", self.hop_acceleration)
        self.hop_time = v.non_negative("Hopper.hop_time", self.hop_time)
        self.hop_wait = v.non_negative("Hopper.hop_wait", self.hop_wait)
        self.hop_min_time = v.non_negative("Hopper.hop_min_time", self.hop_min_time)
        if self.hop_min_time > self.hop_time:
            raise v.ComponentValueError(f"Hopper.hop_min_time must be at most hop_time ({self.hop_time}), "
                                        f"got {self.hop_min_time}")
        if isinstance(self.ceiling, bool) or not isinstance(self.ceiling, (int, float)) or math.isnan(self.ceiling):
            raise v.ComponentValueError(
                f"Hopper.ceiling must be a number (a world height) or inf, got {self.ceiling!r}")
        self.ceiling = float(self.ceiling)
        if isinstance(self.max_chain, bool) or not isinstance(self.max_chain, int) or self.max_chain < 0:
            raise v.ComponentValueError(
                f"Hopper.max_chain must be a whole number >= 0 (0: no limit), got {self.max_chain!r}")
        if self.ground is not None:
            if (isinstance(self.ground, bool) or not isinstance(self.ground, (int, float))
                    or not math.isfinite(self.ground)):
                raise v.ComponentValueError(f"Hopper.ground must be a finite world height or None, got {self.ground!r}")
            self.ground = float(self.ground)
        actions = self.hop_actions
        if isinstance(actions, str):  # one action name, not its letters
            actions = (actions,)
        if not isinstance(actions, (list, tuple)) or not all(isinstance(x, str) for x in actions):
            raise v.ComponentValueError(f"Hopper.hop_actions must be an action name or a list of them, "
                                        f"got {self.hop_actions!r}")
        self.hop_actions = tuple(actions)

    def listen(self, state: InputState, cols: Any, row: int, dt: float, now: float) -> None:
        """Set this step's vx and own acceleration for the body at ``row`` (:meth:`listen_many` of one)."""
        Hopper.listen_many([self], state, cols, [row], dt, now)

    @staticmethod
    def listen_many(hoppers: Sequence[Hopper], state: InputState, cols: Any, rows: Any, dt: float,
                    now: float) -> None:
        """Set this step's vx and own acceleration of the bodies at ``rows``, ``hoppers[k]`` driving ``rows[k]``.

        One compiled loop over the rows (:func:`popecs.input._kernels.hopper_step`);
        the hoppers' settings and running state go in as arrays and the
        state comes back into the components.
        """
        rows = _rows(rows)
        if not len(rows):
            return
        per_row = getattr(state, "hopper_inputs", None)
        if per_row is not None:  # a batch of worlds: each row's own world's actions (popecs.ecs.worlds)
            walk_dir, held = per_row(hoppers, rows)
        else:
            walk_dir = _per_listener(hoppers, ("left_action", "right_action"),
                                     lambda left, right: _direction(state, left, right)[0], float)
            held = _per_listener(hoppers, ("hop_actions",), state.any_down, bool)
        states = HopperStates(hoppers)  # settings and running state as arrays, one pass over the hoppers each way
        states.step(walk_dir, held, cols, rows, dt, now)
        states.write_back()

    def standing(self, cols: Any, row: int) -> bool:
        """Whether the body at ``row`` stands on the ground (its bottom there, not rising)."""
        if self.ground is None:
            return False
        bottom = float(cols.pos[row, 1]) - float(cols.radius[row])
        return bottom <= self.ground + 1e-6 and float(cols.vel[row, 1]) <= _EPS


class HopperStates:
    """Many hoppers' settings and running state as arrays, for :func:`popecs.input._kernels.hopper_step`.

    :meth:`Hopper.listen_many` makes one per step and writes it back at
    once; a batch of worlds (:mod:`popecs.config.batch`) keeps its players'
    between steps and writes them back only when the components are read
    (a digest, a reset), so a step costs no Python per hopper.
    """

    def __init__(self, hoppers: Sequence[Hopper], ground: float | None = None) -> None:
        self.hoppers = hoppers
        fallback = np.nan if ground is None else float(ground)  # a hopper's ground when it names none
        self.settings = np.array([(h.walk_speed, h.hop_acceleration, h.hop_time, h.hop_wait, h.hop_min_time,
                                   h.ceiling, fallback if h.ground is None else h.ground, h.max_chain)
                                  for h in hoppers], dtype=float).reshape(-1, 8)  # bounded by the hoppers
        # the hoppers whose ground is the fallback: it becomes theirs once they step (as the ListenerSystem does)
        self._unset = [i for i, h in enumerate(hoppers) if h.ground is None] if ground is not None else []
        self._stepped = False
        self._has_fallback, self._fallback = ground is not None, fallback
        self.running = np.array([(h.hop_held, h.last_hop, h.thrust_left, h.hops, h.forced_left, h.chain)
                                 for h in hoppers], dtype=float).reshape(-1, 6)  # bounded by the hoppers

    def step(self, walk_dir: np.ndarray, held: np.ndarray, cols: Any, rows: np.ndarray, dt: float, now: Any) -> None:
        """One step of every hopper (``now``: one game time, or one per hopper)."""
        at = np.ascontiguousarray(np.broadcast_to(np.asarray(now, dtype=np.float64), (len(rows),)))
        _kernels.hopper_step(self.settings, self.running, walk_dir, held, rows, cols.pos, cols.vel, cols.acc,
                             cols.force_acc, cols.radius, float(dt), at)
        self._stepped = True

    def replace(self, index: np.ndarray, hoppers: Sequence[Hopper]) -> None:
        """Hoppers ``index`` become ``hoppers`` (new players), their state read from them; the rest keep theirs."""
        fresh = HopperStates(hoppers, ground=None if not self._has_fallback else self._fallback)
        index = np.asarray(index, dtype=np.intp)
        self.settings[index] = fresh.settings
        self.running[index] = fresh.running
        held = list(self.hoppers)
        for i, h in zip(index.tolist(), hoppers, strict=True):  # bounded by the hoppers replaced
            held[i] = h
        self.hoppers = held
        gone = set(index.tolist())
        self._unset = [i for i in self._unset if i not in gone] + [int(index[j]) for j in fresh._unset]

    def write_back(self) -> None:
        """Put the running state back into the components, if they stepped since (one pass over the hoppers)."""
        if not self._stepped:
            return
        self._stepped = False
        for i in self._unset:  # bounded by the hoppers that named no ground, once
            self.hoppers[i].ground = float(self.settings[i, 6])
        self._unset = []
        for hopper, (hop_held, last_hop, thrust, hops, forced, chain) in zip(self.hoppers, self.running.tolist(),
                                                                            strict=True):
            hopper.hop_held, hopper.last_hop, hopper.thrust_left = bool(hop_held), last_hop, thrust
            hopper.hops, hopper.forced_left, hopper.chain = int(hops), forced, int(chain)


@component
@dataclass
class Arrow:
    """Pop's cListenerArrow: the four directions move the body.

    ``mode="velocity"``: velocity is ``speed`` along the pressed direction
    (diagonals normalised); with no key the body stops when ``stop_when_idle``.
    ``mode="accelerate"``: the own acceleration is ``acceleration`` along it.
    ``face`` turns the heading toward the direction of travel.
    """

    speed: float = 6.0
    mode: str = "velocity"
    acceleration: float = 10.0
    stop_when_idle: bool = True
    face: bool = True

    def __post_init__(self) -> None:
        if self.mode not in ("velocity", "accelerate"):
            raise v.ComponentValueError(f"Arrow.mode must be 'velocity' or 'accelerate', got {self.mode!r}")
        self.speed = v.non_negative("Arrow.speed", self.speed)
        self.acceleration = v.non_negative("Arrow.acceleration", self.acceleration)

    def listen(self, state: InputState, cols: Any, row: int, dt: float, now: float) -> None:
        """Set this step's velocity or own acceleration for the body at ``row`` (:meth:`listen_many` of one)."""
        Arrow.listen_many([self], state, cols, [row], dt, now)

    @staticmethod
    def listen_many(arrows: Sequence[Arrow], state: InputState, cols: Any, rows: Any, dt: float, now: float) -> None:
        """Set this step's velocity or own acceleration of the bodies at ``rows``, ``arrows[k]`` driving ``rows[k]``."""
        rows = _rows(rows)
        if not len(rows):
            return
        x, y = _direction(state, "left", "right", "down", "up")  # the same keys for every arrow
        norm = math.hypot(x, y)
        if norm:
            x, y = x / norm, y / norm
            faces = rows[_field(arrows, "face", bool)]
            cols.heading[faces] = math.atan2(y, x)
        by_velocity = np.fromiter((a.mode == "velocity" for a in arrows), bool, len(rows))  # bounded by the arrows
        speed = _field(arrows, "speed", float)
        accel = _field(arrows, "acceleration", float)
        moved = by_velocity & (bool(norm) | _field(arrows, "stop_when_idle", bool))
        mv = rows[moved]
        cols.vel[mv, 0] = x * speed[moved]
        cols.vel[mv, 1] = y * speed[moved]
        cols.acc[rows, 0] = np.where(by_velocity, 0.0, x * accel)
        cols.acc[rows, 1] = np.where(by_velocity, 0.0, y * accel)


@component
@dataclass
class Scooter:
    """Pop's cListenerScooter: left/right turn the heading, up thrusts along it, down brakes.

    ``turn_rate`` is in radians per second (left turns counter-clockwise).
    ``thrust`` is the own acceleration along the heading while up is held;
    ``brake`` the deceleration while down is held (it stops, never reverses).
    With ``align_velocity`` the velocity turns with the heading, like a scooter.
    """

    turn_rate: float = 3.0
    thrust: float = 10.0
    brake: float = 10.0
    align_velocity: bool = True

    def __post_init__(self) -> None:
        self.turn_rate = v.non_negative("Scooter.turn_rate", self.turn_rate)
        self.thrust = v.non_negative("Scooter.thrust", self.thrust)
        self.brake = v.non_negative("Scooter.brake", self.brake)

    def listen(self, state: InputState, cols: Any, row: int, dt: float, now: float) -> None:
        """Turn, then set this step's own acceleration for the body at ``row`` (:meth:`listen_many` of one)."""
        Scooter.listen_many([self], state, cols, [row], dt, now)

    @staticmethod
    def listen_many(scooters: Sequence[Scooter], state: InputState, cols: Any, rows: Any, dt: float,
                    now: float) -> None:
        """Turn, then set the own acceleration of the bodies at ``rows`` (``scooters[k]`` drives ``rows[k]``)."""
        rows = _rows(rows)
        if not len(rows):
            return
        turn, push = _direction(state, "right", "left", "down", "up")  # left = +1 (counter-clockwise)
        # one row of settings per scooter (bounded by the scooters: the players)
        settings = np.array([(c.turn_rate, c.thrust, c.brake, c.align_velocity) for c in scooters], dtype=float)
        _kernels.scooter_step(settings, turn, push, rows, cols.vel, cols.acc, cols.heading, float(dt))


#: configuration name -> listener component type
LISTENER_TYPES: dict[str, type] = {"hopper": Hopper, "arrow": Arrow, "scooter": Scooter, "car": Car,
                                   "spaceship": Spaceship, "cursor": Cursor}

_RUNNING_STATE = {"hop_held", "last_hop", "thrust_left", "hops", "forced_left", "chain"}


def listener_from_config(mapping: Mapping[str, Any], source_name: str = "<config>") -> Any:
    """A listener component from a configuration table such as ``{"type": "hopper", "walk_speed": 8}``.

    Errors name ``source_name``, the bad entry and what is allowed.
    """
    if not isinstance(mapping, Mapping):
        raise v.ComponentValueError(f"{source_name}: listener must be a table with a 'type', got {mapping!r}")
    data = dict(mapping)
    kind = data.pop("type", None)
    cls = LISTENER_TYPES.get(str(kind).lower()) if kind is not None else None
    if cls is None:
        raise v.ComponentValueError(f"{source_name}: listener type {kind!r} is unknown; "
                                    f"known types: {', '.join(LISTENER_TYPES)}")
    tunables = [f.name for f in fields(cls) if f.name not in _RUNNING_STATE]
    for key in data:
        if key not in tunables:
            raise v.ComponentValueError(f"{source_name}: listener {kind!r} has no setting {key!r}; "
                                        f"settings: {', '.join(tunables)}")
    try:
        return cls(**data)
    except v.ComponentValueError as exc:
        raise v.ComponentValueError(f"{source_name}: {exc}") from None


class ListenerSystem(System):
    """Runs every listener component on its body once per step (priorities.LISTENERS).

    A listener on an entity without a body is ignored. ``types`` lists the
    listener component types to run, in order. Each type runs over all of
    its bodies at once: ``listen_many(listeners, state, columns, rows, dt,
    now)`` (Hopper, Arrow and Scooter have one). A game's own listener type
    (any @component dataclass) may define ``listen_many`` too; one with
    only ``listen(state, columns, row, dt, now)`` is called once per body.

    The listeners and their rows come from cached index arrays (see
    :meth:`popecs.ecs.World.ids_with`), rebuilt only when entities or components
    come or go, so a step with nothing new does no per-entity look-up.
    """

    priority = priorities.LISTENERS

    def __init__(self, world: Any, types: tuple[type, ...] | None = None) -> None:
        super().__init__(world)
        self.types = tuple(types) if types is not None else tuple(LISTENER_TYPES.values())

    def listeners(self, listener_type: type) -> tuple[list[Any], np.ndarray]:
        """The ``listener_type`` components on bodies and their rows (cached until entities or components change)."""
        for kind, comps, rows in self._kinds():
            if kind is listener_type:
                return comps, rows
        return self._find(listener_type)

    def _find(self, listener_type: type) -> tuple[list[Any], np.ndarray]:
        world = self.world
        ids = world.ids_with(listener_type)
        rows = world.rows_of(ids, missing=-1)
        keep = rows >= 0
        # one component look-up per listener, only when the index changed (bounded by the listeners)
        return [world.component(e, listener_type) for e in ids[keep].tolist()], rows[keep]

    def _kinds(self) -> list[tuple[type, list[Any], np.ndarray]]:
        """(kind, components, rows) of every kind in ``types`` that has listeners on bodies, in order."""
        def build() -> list[tuple[type, list[Any], np.ndarray]]:
            found = [(kind, *self._find(kind)) for kind in self.types]  # bounded by the listener kinds
            return [(kind, comps, rows) for kind, comps, rows in found if comps]

        kinds: list[tuple[type, list[Any], np.ndarray]] = self.world.cached(("listeners", self.types), build)
        return kinds

    def process(self, dt: float) -> None:
        world = self.world
        batch = world.batch
        if batch is not None and batch.hoppers is not None:  # a batch of worlds: its players' hoppers, as arrays
            rows = batch.player_rows_now()
            walk_dir, held = batch.input.hopper_inputs(batch.hoppers.hoppers, rows)
            batch.hoppers.step(walk_dir, held, world.columns, rows, dt, batch.time_of_rows(rows))
            return
        kinds = self._kinds()
        if not kinds:
            return
        state = batch.input if batch is not None and getattr(batch, "input", None) is not None else InputState.of(world)
        cols = world.columns
        now: Any = world.time
        for listener_type, comps, rows in kinds:  # bounded by the listener kinds (three built in)
            if listener_type is Hopper:
                for hopper in comps:  # bounded by the hoppers: the None grounds once, then never again
                    if hopper.ground is None:
                        hopper.ground = float(world.border.ymin)  # a hopper stands on the border's bottom
            bulk = getattr(listener_type, "listen_many", None)
            if listener_type is Cursor:  # the cursor is clamped into the world's border
                Cursor.listen_many(comps, state, cols, rows, dt, now, border=world.border)
            elif bulk is not None:
                bulk(comps, state, cols, rows, dt, now if batch is None else batch.time_of_rows(rows))
            else:
                for listener, row in zip(comps, rows.tolist(), strict=True):  # a game's own per-row listener
                    listener.listen(state, cols, row, dt, now)
