"""Listeners: Pop's controls as components (hopper, arrow, scooter), run by one ListenerSystem.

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
from dataclasses import dataclass, fields
from typing import Any
from collections.abc import Mapping

from popecs.ecs import priorities
from popecs.ecs import validate as v
from popecs.ecs.components import component
from popecs.ecs.handles import Body
from popecs.ecs.system import System
from popecs.input.state import InputState

_EPS = 1e-9


def _direction(state: InputState, left: str, right: str, down: str = "", up: str = "") -> tuple[float, float]:
    x = (1.0 if state.is_down(right) else 0.0) - (1.0 if state.is_down(left) else 0.0)
    y = (1.0 if up and state.is_down(up) else 0.0) - (1.0 if down and state.is_down(down) else 0.0)
    return x, y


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
        """Set this step's vx and own acceleration for the body at ``row``."""
        x, _ = _direction(state, self.left_action, self.right_action)
        cols.vel[row, 0] = x * self.walk_speed
        held = state.any_down(self.hop_actions)
        if self.standing(cols, row):
            self.chain = 0
        chain_ok = self.max_chain == 0 or self.chain < self.max_chain
        if held and not self.hop_held and chain_ok and now - self.last_hop >= self.hop_wait - _EPS:
            self.last_hop = now
            self.chain += 1
            self.thrust_left = self.hop_time
            self.forced_left = self.hop_min_time
            self.hops += 1
        if not held:  # released: the hop ends once its minimum thrust is spent
            self.thrust_left = min(self.thrust_left, self.forced_left)
        ay = 0.0
        if self.thrust_left > _EPS and dt > 0:
            used = min(dt, self.thrust_left)
            ay = self.hop_acceleration * used / dt
            self.thrust_left = max(0.0, self.thrust_left - used)
            self.forced_left = max(0.0, self.forced_left - used)
            ay = self._under_ceiling(ay, cols, row, dt)
        self.hop_held = held
        cols.acc[row] = (0.0, ay)

    def standing(self, cols: Any, row: int) -> bool:
        """Whether the body at ``row`` stands on the ground (its bottom there, not rising)."""
        if self.ground is None:
            return False
        bottom = float(cols.pos[row, 1]) - float(cols.radius[row])
        return bottom <= self.ground + 1e-6 and float(cols.vel[row, 1]) <= _EPS

    def _under_ceiling(self, ay: float, cols: Any, row: int, dt: float) -> float:
        """The thrust ``ay`` cut so that the coming rise keeps the body's top at or below ``ceiling``."""
        if self.ceiling == math.inf:
            return ay
        room = self.ceiling - float(cols.pos[row, 1]) - float(cols.radius[row])
        g = -float(cols.force_acc[row, 1])  # the downward pull
        vy = float(cols.vel[row, 1])
        if room <= 0:
            return 0.0
        if g <= _EPS:  # nothing pulls down: rise at most to the ceiling in this step
            return max(0.0, min(ay, (room / dt - vy) / dt))
        # semi-implicit Euler rises about v^2/(2g) + v dt/2 from speed v: the largest v that stays under
        # (the root of v^2 + g dt v - 2 g room = 0), less one step of gravity as a margin
        gdt = g * dt
        v_max = (-gdt + math.sqrt(gdt * gdt + 8.0 * g * room)) / 2.0 - gdt
        return max(0.0, min(ay, (v_max - vy) / dt + g))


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
        """Set this step's velocity or own acceleration for the body at ``row``."""
        x, y = _direction(state, "left", "right", "down", "up")
        norm = math.hypot(x, y)
        if norm:
            x, y = x / norm, y / norm
            if self.face:
                cols.heading[row] = math.atan2(y, x)
        if self.mode == "velocity":
            cols.acc[row] = (0.0, 0.0)
            if norm or self.stop_when_idle:
                cols.vel[row] = (x * self.speed, y * self.speed)
        else:
            cols.acc[row] = (x * self.acceleration, y * self.acceleration)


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
        """Turn, then set this step's own acceleration for the body at ``row``."""
        turn, push = _direction(state, "right", "left", "down", "up")  # left = +1 (counter-clockwise)
        heading = float(cols.heading[row]) + turn * self.turn_rate * dt
        cols.heading[row] = heading
        hx, hy = math.cos(heading), math.sin(heading)
        vx, vy = cols.vel[row]
        speed = math.hypot(vx, vy)
        if self.align_velocity and speed:
            sign = 1.0 if vx * hx + vy * hy >= 0 else -1.0
            cols.vel[row] = (sign * speed * hx, sign * speed * hy)
            vx, vy = cols.vel[row]
        ax = ay = 0.0
        if push > 0:
            ax, ay = self.thrust * hx, self.thrust * hy
        elif push < 0 and speed:
            if speed <= self.brake * dt:
                cols.vel[row] = (0.0, 0.0)
            else:
                ax, ay = -self.brake * vx / speed, -self.brake * vy / speed
        cols.acc[row] = (ax, ay)


#: configuration name -> listener component type
LISTENER_TYPES: dict[str, type] = {"hopper": Hopper, "arrow": Arrow, "scooter": Scooter}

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
    listener component types to run (a game may add its own: any @component
    dataclass with ``listen(state, columns, row, dt, now)``).
    """

    priority = priorities.LISTENERS

    def __init__(self, world: Any, types: tuple[type, ...] | None = None) -> None:
        super().__init__(world)
        self.types = tuple(types) if types is not None else tuple(LISTENER_TYPES.values())

    def process(self, dt: float) -> None:
        world = self.world
        state = InputState.of(world)
        cols = world.columns
        now = world.time
        for listener_type in self.types:
            for _entity, (listener, body) in world.query(listener_type, Body):
                if isinstance(listener, Hopper) and listener.ground is None:
                    listener.ground = float(world.border.ymin)  # a hopper stands on the border's bottom
                listener.listen(state, cols, body.row, dt, now)
