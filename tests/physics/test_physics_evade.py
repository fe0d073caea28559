"""The evade force (Pop's class evade): flee the nearest body of a tag within the radius, dodge, dart."""
from __future__ import annotations

import math

import numpy as np
import pytest

from popecs.ecs.components import tag
from popecs.physics import Evade, ForceSystem
from popecs.physics.steering import DART_COLUMN

Bullet = tag("Bullet")


def pop_evade(pos, vel, max_speed, standard, enemy_pos, enemy_vel, enemy_heading, righty, force: Evade, dt):
    """force.cpp's cForceClassEvade::force for one body, transcribed: (acceleration, max speed after)."""
    if enemy_pos is None:
        return (0.0, 0.0), standard
    d = math.dist(pos, enemy_pos)
    if d == 0:
        return (0.0, 0.0), standard
    ex, ey = (pos[0] - enemy_pos[0]) / d, (pos[1] - enemy_pos[1]) / d
    speed = math.hypot(*enemy_vel)
    tx, ty = (enemy_vel[0] / speed, enemy_vel[1] / speed) if speed > 0 else (math.cos(enemy_heading),
                                                                                math.sin(enemy_heading))
    c = ex * tx + ey * ty
    if c < force.ignore_cos:
        return (0.0, 0.0), standard
    if c > force.dodge_cos:
        ex, ey = (-ey, ex) if righty else (ey, -ex)
    s = force.dart * standard
    fx, fy = s * ex - vel[0], s * ey - vel[1]
    f = math.sqrt(fx * fx + fy * fy)
    if f == 0:
        return (0.0, 0.0), s
    a = min(force.intensity, f / dt)
    return (a * (fx / f), a * (fy / f)), s


def test_an_evader_opens_the_distance_only_within_its_radius(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("flee", Evade(tag="Bullet", radius=5.0, intensity=20.0))
    bullet = w.spawn(Bullet(), body=dict(position=(0.0, 0.0), velocity=(0.0, 0.0), fixed=True))
    near = w.spawn(body=dict(position=(3.0, 1.0), forces=("flee",), max_speed=3.0))
    far = w.spawn(body=dict(position=(-8.0, 0.0), forces=("flee",), max_speed=3.0))
    start_near = math.dist(w.columns.pos[w.row_of(near)], (0, 0))
    sim.step(60)
    assert math.dist(w.columns.pos[w.row_of(near)], (0, 0)) > start_near + 1.0  # fled
    assert tuple(w.columns.pos[w.row_of(far)]) == (-8.0, 0.0)  # out of reach: never moved
    assert w.columns.pos[w.row_of(bullet)][0] == 0.0


def test_it_ignores_an_enemy_moving_away_and_dodges_one_coming_straight_on(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("flee", Evade(intensity=10.0))
    w.spawn(Bullet(), body=dict(position=(0.0, 0.0), velocity=(-5.0, 0.0)))  # moving away from the body at +x
    calm = w.spawn(body=dict(position=(2.0, 0.0), forces=("flee",)))
    ForceSystem(w).process(1 / 120)
    assert tuple(w.columns.force_acc[w.row_of(calm)]) == (0.0, 0.0)
    w.columns.vel[0] = (5.0, 0.0)  # now straight at it: it jumps off the line, sideways
    ForceSystem(w).process(1 / 120)
    ax, ay = w.columns.force_acc[w.row_of(calm)]
    assert abs(ay) > 5.0 and abs(ax) < abs(ay)
    w.columns.vel[0] = (5.0, 3.0)  # coming on at an angle (cos 0.86 < cos(pi/40)): it flees straight away
    ForceSystem(w).process(1 / 120)
    ax, ay = w.columns.force_acc[w.row_of(calm)]
    assert ax > 5.0 and abs(ay) < 1e-9


def test_darting_raises_max_speed_while_fleeing_and_gives_it_back(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("flee", Evade(radius=4.0, dart=2.5))
    bullet = w.spawn(Bullet(), body=dict(position=(0.0, 0.0), fixed=True))
    e = w.spawn(body=dict(position=(1.0, 0.0), forces=("flee",), max_speed=2.0))
    sim.step(1)
    assert w.columns.max_speed[w.row_of(e)] == 5.0 and w.columns.column(DART_COLUMN)[w.row_of(e)] == 2.0
    fastest = 0.0
    for _ in range(240):  # it darts away, out of the radius
        sim.step(1)
        fastest = max(fastest, float(np.hypot(*w.columns.vel[w.row_of(e)])))
    assert math.dist(w.columns.pos[w.row_of(e)], (0, 0)) > 4.0
    assert fastest > 4.0  # faster than its standard speed while fleeing ...
    assert np.hypot(*w.columns.vel[w.row_of(e)]) <= 2.0  # ... and no faster once out of reach
    w.delete(bullet)
    w.flush()
    sim.step(1)
    assert w.columns.max_speed[w.row_of(e)] == 2.0  # ... and back to it once nothing is to be fled
    assert math.isnan(w.columns.column(DART_COLUMN)[w.row_of(e)])


def test_bulk_equals_pop_one_body_at_a_time(make_sim):
    sim = make_sim()
    w = sim.world
    force = Evade(radius=6.0, intensity=12.0, dart=1.5)
    w.add_force("flee", force)
    rng = np.random.default_rng(2)
    nb, n = 40, 400
    w.spawn_many(nb, lambda: (Bullet(),), positions=rng.uniform(-20, 20, (nb, 2)),
                 velocities=rng.normal(0, 5, (nb, 2)) * (rng.random((nb, 1)) < 0.8), body=dict())
    w.columns.heading[:nb] = rng.uniform(-3, 3, nb)
    ids = w.spawn_many(n, positions=rng.uniform(-20, 20, (n, 2)), velocities=rng.normal(0, 2, (n, 2)),
                       body=dict(forces=("flee",), max_speed=3.0))
    rows = w.rows_of(ids)
    cols = w.columns
    before = {name: cols.column(name).copy() for name in ("pos", "vel", "heading", "max_speed")}
    dt = 1 / 120
    ForceSystem(w).process(dt)
    bullets = np.arange(nb)
    for entity, row in zip(ids, rows, strict=True):
        d = np.hypot(*(before["pos"][bullets] - before["pos"][row]).T)
        j = int(np.argmin(d)) if d.min() <= 6.0 else None
        righty = bool(((int(entity) * 0x9E3779B97F4A7C15) % 2**64) >> 63)  # the personality bit's hash
        acc, speed = pop_evade(before["pos"][row], before["vel"][row], 3.0, 3.0,
                               None if j is None else before["pos"][j], None if j is None else before["vel"][j],
                               None if j is None else before["heading"][j], righty, force, dt)
        assert tuple(cols.force_acc[row]) == pytest.approx(acc, rel=1e-12, abs=1e-12), entity
        assert cols.max_speed[row] == speed
    # one entity at a time gives what the bulk pass gave (the standard speed is kept, so it is the same call again)
    bulk = cols.force_acc[rows].copy()
    for entity, expected in zip(ids[:30], bulk[:30], strict=True):
        assert force.acceleration_of(w, entity, dt) == tuple(expected)
