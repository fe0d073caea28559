"""Compiled loops of the listeners (see :mod:`popecs.input.listeners`): one call per listener kind and step.

Each takes the kind's settings and running state as arrays (one row per
listener), the rows of the bodies they drive and the columns, and writes
the columns (and the running state) in place. They are the bulk form of
Pop's per-body listeners, in the same order of operations, so one body
through a kernel gets exactly what the per-body code gave it.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel

#: columns of the hopper settings array
WALK, HOP_ACC, HOP_TIME, HOP_WAIT, HOP_MIN, CEILING, GROUND, MAX_CHAIN = range(8)
#: columns of the hopper running-state array
HELD, LAST_HOP, THRUST, HOPS, FORCED, CHAIN = range(6)

_EPS = 1e-9


@kernel
def _under_ceiling(ay: float, ceiling: float, y: float, r: float, g: float, vy: float, dt: float) -> float:
    """The thrust ``ay`` cut so that the coming rise keeps the body's top at or below ``ceiling``."""
    if ceiling == math.inf:
        return ay
    room = ceiling - y - r
    if room <= 0:
        return 0.0
    if g <= _EPS:  # nothing pulls down: rise at most to the ceiling in this step
        return max(0.0, min(ay, (room / dt - vy) / dt))
    # semi-implicit Euler rises about v^2/(2g) + v dt/2 from speed v: the largest v that stays under
    # (the root of v^2 + g dt v - 2 g room = 0), less one step of gravity as a margin
    gdt = g * dt
    v_max = (-gdt + math.sqrt(gdt * gdt + 8.0 * g * room)) / 2.0 - gdt
    return max(0.0, min(ay, (v_max - vy) / dt + g))


@kernel
def hopper_step(settings: np.ndarray, state: np.ndarray, walk_dir: np.ndarray, held: np.ndarray,
                rows: np.ndarray, pos: np.ndarray, vel: np.ndarray, acc: np.ndarray, force_acc: np.ndarray,
                radius: np.ndarray, dt: float, now: np.ndarray) -> None:
    """One step of every hopper: walk, start / hold / end hops, thrust under the ceiling (see ``Hopper``).

    ``now`` is each hopper's game time (its own world's, in a batch of worlds).
    """
    for k in range(len(rows)):
        row = rows[k]
        s, st = settings[k], state[k]
        vel[row, 0] = walk_dir[k] * s[WALK]
        chain = st[CHAIN]
        ground = s[GROUND]  # NaN: no ground, never standing
        if pos[row, 1] - radius[row] <= ground + 1e-6 and vel[row, 1] <= _EPS:
            chain = 0.0
        max_chain = s[MAX_CHAIN]
        chain_ok = max_chain == 0 or chain < max_chain
        thrust, forced = st[THRUST], st[FORCED]
        if held[k] and st[HELD] == 0 and chain_ok and now[k] - st[LAST_HOP] >= s[HOP_WAIT] - _EPS:
            st[LAST_HOP] = now[k]
            chain += 1
            thrust = s[HOP_TIME]
            forced = s[HOP_MIN]
            st[HOPS] += 1
        if not held[k]:  # released: the hop ends once its minimum thrust is spent
            thrust = min(thrust, forced)
        ay = 0.0
        if thrust > _EPS and dt > 0:
            used = min(dt, thrust)
            ay = s[HOP_ACC] * used / dt
            thrust = max(0.0, thrust - used)
            forced = max(0.0, forced - used)
            ay = _under_ceiling(ay, s[CEILING], pos[row, 1], radius[row], -force_acc[row, 1], vel[row, 1], dt)
        st[HELD] = 1.0 if held[k] else 0.0
        st[THRUST], st[FORCED], st[CHAIN] = thrust, forced, chain
        acc[row, 0] = 0.0
        acc[row, 1] = ay


@kernel
def scooter_step(settings: np.ndarray, turn: float, push: float, rows: np.ndarray, vel: np.ndarray,
                 acc: np.ndarray, heading: np.ndarray, dt: float) -> None:
    """One step of every scooter: turn, align the velocity, thrust or brake (settings: turn_rate, thrust,
    brake, align_velocity as 0/1)."""
    for k in range(len(rows)):
        row = rows[k]
        turn_rate, thrust, brake, align = settings[k, 0], settings[k, 1], settings[k, 2], settings[k, 3]
        h = heading[row] + turn * turn_rate * dt
        heading[row] = h
        hx, hy = math.cos(h), math.sin(h)
        vx, vy = vel[row, 0], vel[row, 1]
        speed = math.hypot(vx, vy)
        if align != 0 and speed != 0:
            sign = 1.0 if vx * hx + vy * hy >= 0 else -1.0
            vx, vy = sign * speed * hx, sign * speed * hy
            vel[row, 0], vel[row, 1] = vx, vy
        ax = ay = 0.0
        if push > 0:
            ax, ay = thrust * hx, thrust * hy
        elif push < 0 and speed != 0:
            if speed <= brake * dt:
                vel[row, 0], vel[row, 1] = 0.0, 0.0
            else:
                ax, ay = -brake * vx / speed, -brake * vy / speed
        acc[row, 0], acc[row, 1] = ax, ay


#: columns of the steering inputs array (car and spaceship; see popecs.input._listen._steering)
TURN, HOLD, THROTTLE, ANALOG = range(4)
#: columns of the spaceship settings array
SHIP_THRUST, SHIP_REVERSE, SHIP_RATE0, SHIP_RATE, SHIP_RAMP = range(5)
#: columns of the car settings array
CAR_ACCEL, CAR_BRAKE, CAR_REVERSE, CAR_RATE0, CAR_RATE, CAR_RAMP = range(6)


@kernel
def turn_angle(turn: float, hold: float, analog: float, rate0: float, rate: float, ramp: float,
               dt: float) -> float:
    """How far one step turns: Pop's rate ``rate0`` while the key has been held under ``ramp`` s, then ``rate``.

    The step covers hold times ``[hold, hold + dt]``; the part before
    ``ramp`` turns at ``rate0`` and the rest at ``rate``, so the angle does
    not depend on where the step boundaries fall. An analog stick
    (``analog`` != 0) turns at ``rate`` times its lean, without the ramp.
    """
    if turn == 0.0:
        return 0.0
    if analog != 0.0:
        return turn * rate * dt
    slow = min(dt, max(0.0, ramp - hold))
    return turn * (rate0 * slow + rate * (dt - slow))


@kernel
def spaceship_step(settings: np.ndarray, inputs: np.ndarray, group: np.ndarray, rows: np.ndarray, acc: np.ndarray,
                   heading: np.ndarray, dt: float) -> None:
    """One step of every spaceship: turn the heading only (momentum is kept), thrust along it fore or aft.

    Ship ``k`` reads the steering inputs ``inputs[group[k]]`` (one row per distinct set of actions)."""
    for k in range(len(rows)):
        row = rows[k]
        s, u = settings[k], inputs[group[k]]
        h = heading[row] + turn_angle(u[TURN], u[HOLD], u[ANALOG], s[SHIP_RATE0], s[SHIP_RATE], s[SHIP_RAMP], dt)
        heading[row] = h
        throttle = u[THROTTLE]
        a = s[SHIP_THRUST] * throttle if throttle > 0 else s[SHIP_REVERSE] * throttle
        acc[row, 0] = a * math.cos(h)
        acc[row, 1] = a * math.sin(h)


@kernel
def car_step(settings: np.ndarray, inputs: np.ndarray, group: np.ndarray, rows: np.ndarray, vel: np.ndarray,
             acc: np.ndarray, heading: np.ndarray, dt: float) -> None:
    """One step of every car: the heading follows the motion, steer, the velocity turns with the heading,
    then accelerate, brake to a stop, or reverse (see ``Car``; car ``k`` reads ``inputs[group[k]]``)."""
    for k in range(len(rows)):
        row = rows[k]
        s, u = settings[k], inputs[group[k]]
        vx, vy = vel[row, 0], vel[row, 1]
        speed = math.hypot(vx, vy)
        h = heading[row]
        forward = 0.0  # signed speed along the heading (< 0: reversing)
        if speed > _EPS:
            if vx * math.cos(h) + vy * math.sin(h) >= 0.0:
                h, forward = math.atan2(vy, vx), speed
            else:
                h, forward = math.atan2(-vy, -vx), -speed
        h += turn_angle(u[TURN], u[HOLD], u[ANALOG], s[CAR_RATE0], s[CAR_RATE], s[CAR_RAMP], dt)
        hx, hy = math.cos(h), math.sin(h)
        heading[row] = h
        throttle = u[THROTTLE]
        a = 0.0
        if throttle > 0.0:
            if forward < -_EPS:  # moving backward: up brakes first
                a = s[CAR_BRAKE] * throttle
                if -forward <= a * dt + _EPS:  # within a step (and rounding) of a stop
                    forward, a = 0.0, 0.0
            else:
                a = s[CAR_ACCEL] * throttle
        elif throttle < 0.0:
            if forward > _EPS:  # moving forward: down brakes to a stop ...
                a = s[CAR_BRAKE] * throttle
                if forward <= -a * dt + _EPS:
                    forward, a = 0.0, 0.0
            else:  # ... and, held on once stopped, reverses
                a = s[CAR_REVERSE] * throttle
        vel[row, 0] = forward * hx
        vel[row, 1] = forward * hy
        acc[row, 0] = a * hx
        acc[row, 1] = a * hy


#: columns of the cursor settings array
CUR_CLAMP, CUR_MAX_SPEED, CUR_MIN_MOVE, CUR_FACE = range(4)


@kernel
def cursor_step(settings: np.ndarray, mx: float, my: float, bounds: np.ndarray, rows: np.ndarray,
                pos: np.ndarray, vel: np.ndarray, acc: np.ndarray, radius: np.ndarray, max_speed: np.ndarray,
                heading: np.ndarray, dt: float) -> None:
    """One step of every cursor listener toward the mouse at (mx, my) (see ``Cursor``; ``bounds`` is the
    border's xmin, xmax, ymin, ymax, NaN for none)."""
    for k in range(len(rows)):
        row = rows[k]
        s = settings[k]
        acc[row, 0] = 0.0
        acc[row, 1] = 0.0
        tx, ty = mx, my
        if s[CUR_CLAMP] != 0 and not math.isnan(bounds[0]):
            r = radius[row]
            lo_x, lo_y = bounds[0] + r, bounds[2] + r
            tx = min(max(tx, lo_x), max(lo_x, bounds[1] - r))  # a body wider than the world sits at its low edge
            ty = min(max(ty, lo_y), max(lo_y, bounds[3] - r))
        dx, dy = tx - pos[row, 0], ty - pos[row, 1]
        dist = math.hypot(dx, dy)
        cap = s[CUR_MAX_SPEED]
        if dist > 0 and dist >= s[CUR_MIN_MOVE]:
            speed = dist / dt
            scale = (cap / speed if speed > cap else 1.0) / dt
            vel[row, 0], vel[row, 1] = dx * scale, dy * scale
            if s[CUR_FACE] != 0:
                heading[row] = math.atan2(dy, dx)
        else:
            vel[row, 0], vel[row, 1] = 0.0, 0.0
        if max_speed[row] < cap:
            max_speed[row] = cap
