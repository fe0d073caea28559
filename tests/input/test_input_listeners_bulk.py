"""Bulk listeners (one listen_many per kind) give what the old per-row listen() gave, over a recorded input script.

The reference below is the per-row code the listeners had before issue #12,
kept here verbatim (as functions of the listener). Two identical worlds of
many hoppers, arrows and scooters with varied settings run the same
recorded script: one with the ListenerSystem, one calling the reference on
each row. Hoppers and arrows agree bit for bit; scooters to 1e-12 (the
reference's ``math.hypot`` is CPython's own, the compiled kernel calls the
C library's: the two may differ in the last bit).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from popecs.ecs import Player, World
from popecs.ecs.components import tag
from popecs.ecs.handles import Body
from popecs.ecs.system import System
from popecs.input import Arrow, Hopper, Scooter, ScriptedInput, input_plugin
from popecs.input.listeners import ListenerSystem, _direction
from popecs.input.recording import Recorder, ReplaySource
from popecs.input.state import InputState
from popecs.loop.game import Game
from popecs.physics import Border, Gravity

DT = 1.0 / 120.0
_EPS = 1e-9
Crowd = tag("Crowd")


# -- the per-row reference (the listeners' listen() before issue #12) -------------------------------
def hopper_standing(self, cols, row):
    if self.ground is None:
        return False
    bottom = float(cols.pos[row, 1]) - float(cols.radius[row])
    return bottom <= self.ground + 1e-6 and float(cols.vel[row, 1]) <= _EPS


def hopper_under_ceiling(self, ay, cols, row, dt):
    if self.ceiling == math.inf:
        return ay
    room = self.ceiling - float(cols.pos[row, 1]) - float(cols.radius[row])
    g = -float(cols.force_acc[row, 1])
    vy = float(cols.vel[row, 1])
    if room <= 0:
        return 0.0
    if g <= _EPS:
        return max(0.0, min(ay, (room / dt - vy) / dt))
    gdt = g * dt
    v_max = (-gdt + math.sqrt(gdt * gdt + 8.0 * g * room)) / 2.0 - gdt
    return max(0.0, min(ay, (v_max - vy) / dt + g))


def hopper_listen(self, state, cols, row, dt, now):
    x, _ = _direction(state, self.left_action, self.right_action)
    cols.vel[row, 0] = x * self.walk_speed
    held = state.any_down(self.hop_actions)
    if hopper_standing(self, cols, row):
        self.chain = 0
    chain_ok = self.max_chain == 0 or self.chain < self.max_chain
    if held and not self.hop_held and chain_ok and now - self.last_hop >= self.hop_wait - _EPS:
        self.last_hop = now
        self.chain += 1
        self.thrust_left = self.hop_time
        self.forced_left = self.hop_min_time
        self.hops += 1
    if not held:
        self.thrust_left = min(self.thrust_left, self.forced_left)
    ay = 0.0
    if self.thrust_left > _EPS and dt > 0:
        used = min(dt, self.thrust_left)
        ay = self.hop_acceleration * used / dt
        self.thrust_left = max(0.0, self.thrust_left - used)
        self.forced_left = max(0.0, self.forced_left - used)
        ay = hopper_under_ceiling(self, ay, cols, row, dt)
    self.hop_held = held
    cols.acc[row] = (0.0, ay)


def arrow_listen(self, state, cols, row, dt, now):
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


def scooter_listen(self, state, cols, row, dt, now):
    turn, push = _direction(state, "right", "left", "down", "up")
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


REFERENCE = {Hopper: hopper_listen, Arrow: arrow_listen, Scooter: scooter_listen}


class ReferenceListenerSystem(System):
    """The ListenerSystem before issue #12: a query per kind and one listen() per row."""

    priority = ListenerSystem.priority

    def process(self, dt):
        world = self.world
        state = InputState.of(world)
        for kind, listen in REFERENCE.items():
            for _entity, (listener, body) in world.query(kind, Body):
                if isinstance(listener, Hopper) and listener.ground is None:
                    listener.ground = float(world.border.ymin)
                listen(listener, state, world.columns, body.row, dt, world.time)


# -- the scene ----------------------------------------------------------------------------------
def crowd(seed=0):
    """30 hoppers, 20 arrows and 20 scooters with varied settings, and a few listeners without bodies."""
    rng = np.random.default_rng(seed)
    made = []
    for k in range(30):
        made.append(Hopper(walk_speed=float(rng.uniform(2, 8)), hop_acceleration=float(rng.uniform(40, 90)),
                           hop_time=0.2, hop_min_time=float(rng.choice([0.0, 0.1, 0.15])),
                           hop_wait=float(rng.choice([0.0, 0.2, 0.4])),
                           ceiling=float(rng.choice([math.inf, 2.5, 4.0])), max_chain=int(rng.integers(0, 3)),
                           ground=None if k % 3 else float(rng.uniform(0.0, 0.5)),
                           left_action="left" if k % 4 else "right", right_action="right" if k % 4 else "left",
                           hop_actions=("hop", "up") if k % 2 else ("up",)))
    for k in range(20):
        made.append(Arrow(speed=float(rng.uniform(1, 6)), mode="velocity" if k % 2 else "accelerate",
                          acceleration=float(rng.uniform(1, 10)), stop_when_idle=bool(k % 3), face=bool(k % 5)))
    for k in range(20):
        made.append(Scooter(turn_rate=float(rng.uniform(0.5, 4)), thrust=float(rng.uniform(1, 10)),
                            brake=float(rng.uniform(1, 20)), align_velocity=bool(k % 3)))
    return made


SCRIPT = [(0, "right", 60), (10, "up", 8), (30, "hop", 40), (50, "up", 3), (70, "left", 90), (75, "up", 30),
          (120, "down", 50), (130, "right", 20), (180, "hop", 2), (185, "hop", 2), (190, "hop", 60),
          (200, "up", 100), (260, "left", 30), (260, "right", 30), (300, "down", 90)]


def build(listeners, reference, source):
    world = World(seed=1, border=Border(0.0, 0.0, 200.0, 30.0))
    world.add_force("gravity", Gravity(25.0))
    rng = np.random.default_rng(2)
    for listener in listeners:
        hopper = isinstance(listener, Hopper)
        world.spawn(Crowd(), listener, body=dict(position=(float(rng.uniform(20, 180)), 0.5 if hopper else 10.0),
                                                 velocity=(float(rng.normal(0, 2)), float(rng.normal(0, 2))),
                                                 heading=float(rng.uniform(-3, 3)), radius=0.5, max_speed=50.0,
                                                 edge="clamp", bounciness=0.0,
                                                 forces=("gravity",) if hopper else ()))
    world.spawn(Hopper())  # listeners without a body are ignored
    world.spawn(Arrow())
    game = Game(world, step=DT)
    if reference:
        input_plugin(game, source, listeners=False)
        game.add_system(ReferenceListenerSystem(world))
    else:
        input_plugin(game, source)
    return game


def _states(world, kind):
    return [dataclasses.astuple(c) for _, c in sorted(world.query(kind), key=lambda ec: ec[0])]


def test_bulk_listeners_match_per_row_listen_over_a_recorded_script(tmp_path):
    recorder = Recorder(ScriptedInput.steps(SCRIPT), game="crowd", dt=DT, seed=1)
    first = build(crowd(), reference=True, source=recorder)
    first.run_steps(400)
    recorder.save(tmp_path / "crowd.rec")
    replay = ReplaySource.load(tmp_path / "crowd.rec", game="crowd", dt=DT, seed=1)
    bulk = build(crowd(), reference=False, source=replay)
    ref = build(crowd(), reference=True, source=ReplaySource.load(tmp_path / "crowd.rec", game="crowd", dt=DT, seed=1))
    try:
        hops, top = 0, 0.0
        for _ in range(400):
            bulk.step()
            ref.step()
            a, b = bulk.world.columns, ref.world.columns
            assert np.array_equal(a.entity, b.entity)
            exact = np.ones(len(a), bool)
            exact[-20:] = False  # the scooters: the last 20 bodies
            for name in ("pos", "vel", "acc", "heading"):
                got, want = a.column(name), b.column(name)
                assert np.array_equal(got[exact], want[exact]), name
                assert np.allclose(got[~exact], want[~exact], rtol=1e-12, atol=1e-12), name
            assert _states(bulk.world, Hopper) == _states(ref.world, Hopper)
            hops = sum(h.hops for _, h in bulk.world.query(Hopper))
            top = max(top, float(a.pos[:30, 1].max()))
        assert hops > 30 and top > 2.0, "the script must make the hoppers hop, chain and hit their ceilings"
    finally:
        first.world.close()
        bulk.world.close()
        ref.world.close()


def test_one_row_listen_is_listen_many_of_one():
    """listen() on one body writes exactly what listen_many over that one row writes."""
    for listener in crowd(3)[::7]:
        worlds = []
        for use_many in (False, True):
            world = World(border=Border(0.0, 0.0, 50.0, 20.0))
            e = world.spawn(Player(), dataclasses.replace(listener), body=dict(position=(10.0, 3.0),
                                                                              velocity=(1.0, -2.0), heading=0.3))
            state = InputState.of(world)
            state.update(ScriptedInput.steps([(0, "up", 5), (0, "left", 5)]).sample(world), 0.0)
            comp = world.component(e, type(listener))
            if use_many:
                type(listener).listen_many([comp], state, world.columns, np.array([world.row_of(e)]), DT, 1.0)
            else:
                comp.listen(state, world.columns, world.row_of(e), DT, 1.0)
            worlds.append((world, comp))
        (w1, c1), (w2, c2) = worlds
        for name in ("pos", "vel", "acc", "heading"):
            assert np.array_equal(w1.columns.column(name), w2.columns.column(name)), (type(listener), name)
        assert dataclasses.astuple(c1) == dataclasses.astuple(c2)
        w1.close()
        w2.close()


def test_listener_lookups_are_cached_between_index_changes(monkeypatch):
    """A step with no entity or component change asks for no listener kind's ids (the rows come from the cache)."""
    from popecs.ecs.world import World

    game = build(crowd(), reference=False, source=ScriptedInput.steps(SCRIPT))
    try:
        game.run_steps(2)
        calls = []
        real = World.ids_with
        kinds = set(game.get_system(ListenerSystem).types)

        def counted(world, *types):
            if kinds.intersection(types):
                calls.append(types)
            return real(world, *types)

        monkeypatch.setattr(World, "ids_with", counted)
        game.run_steps(5)
        assert calls == []
        game.world.spawn(Hopper(), body=dict(position=(5.0, 0.5)))
        game.run_steps(1)
        assert len(calls) == len(kinds)  # one build per listener kind after the change
        assert len(game.get_system(ListenerSystem).listeners(Hopper)[0]) == 31
    finally:
        game.world.close()
