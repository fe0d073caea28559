"""The seek force: seekers close the distance to their target, whatever kind of target it is, in bulk."""
from __future__ import annotations

import math

import numpy as np
import pytest

from popecs.ecs.components import Name, Player, tag
from popecs.physics import Evade, ForceSystem, Seek
from popecs.physics.reference import seek_reference


def distances(world, rows, to):
    return np.hypot(*(world.columns.pos[rows] - to).T)


def test_seekers_close_the_distance_to_the_player(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("chase", Seek(intensity=5.0))
    player = w.spawn(Player(), body=dict(position=(20.0, 5.0), fixed=True))
    rng = np.random.default_rng(1)
    w.spawn_many(50, positions=rng.uniform(-60, 60, (50, 2)), velocities=rng.normal(0, 2, (50, 2)),
                 body=dict(forces=("chase",), max_speed=4.0))
    rows = np.arange(1, 51)
    target = w.columns.pos[w.row_of(player)].copy()
    start = distances(w, rows, target)
    sim.step(240)  # 2 s: every seeker has turned toward the player and gained on it
    mid = distances(w, rows, target)
    assert (mid < start).all()
    sim.step(2400)  # 20 s at up to 4 units/s: long enough to reach it from anywhere (then it circles it)
    assert (distances(w, rows, target) < 3.0).all()


def test_a_seeker_turns_and_speeds_to_max_speed_along_the_line(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("chase", Seek(intensity=20.0))
    w.spawn(Player(), body=dict(position=(50.0, 0.0), fixed=True))
    e = w.spawn(body=dict(position=(0.0, 0.0), velocity=(0.0, 3.0), forces=("chase",), max_speed=3.0))
    sim.step(120)
    vel = w.columns.vel[w.row_of(e)]
    to = np.array([50.0, 0.0]) - w.columns.pos[w.row_of(e)]
    assert np.hypot(*vel) == pytest.approx(3.0, abs=1e-9)  # full speed (no chatter around it) ...
    assert vel @ to / np.hypot(*to) == pytest.approx(3.0, abs=1e-6)  # ... straight at the target


def test_seek_targets_the_nearest_of_a_tag_a_named_entity_a_point_and_a_chain(make_sim):
    sim = make_sim()
    w = sim.world
    Rock = tag("Rock")
    w.add_force("rock", Seek(target="nearest", tag="Rock"))
    w.add_force("sun", Seek(target="entity", name="sun"))
    w.add_force("home", Seek(target="point", point=(-30.0, -30.0)))
    w.add_force("chain", Seek(target="chain"))
    rocks = [w.spawn(Rock(), body=dict(position=p, fixed=True)) for p in ((40.0, 0.0), (-40.0, 0.0))]
    sun = w.spawn(Name("sun"), body=dict(position=(0.0, 40.0), fixed=True))
    a = w.spawn(body=dict(position=(10.0, 0.0), forces=("rock",)))
    b = w.spawn(body=dict(position=(-10.0, 0.0), forces=("rock",)))
    c = w.spawn(body=dict(position=(0.0, 0.0), forces=("sun",)))
    d = w.spawn(body=dict(position=(0.0, 0.0), forces=("home",)))
    e = w.spawn(body=dict(position=(0.0, -10.0), forces=("chain",)))
    w.columns.column("target_entity")[w.row_of(e)] = sun
    sim.step(1)
    acc = {x: w.columns.force_acc[w.row_of(x)] for x in (a, b, c, d, e)}
    assert acc[a][0] > 0 and acc[b][0] < 0  # each toward its own nearest rock
    assert acc[c][1] > 0 and abs(acc[c][0]) < 1e-12  # up toward the sun
    assert acc[d][0] < 0 and acc[d][1] < 0  # toward (-30, -30)
    assert acc[e][1] > 0  # its chain target is the sun
    assert all(np.hypot(*acc[x]) == pytest.approx(5.0) for x in (a, b, c, d, e))  # intensity 5
    w.delete(rocks[1])
    w.flush()
    sim.step(1)
    assert w.columns.force_acc[w.row_of(b)][0] > 0  # the other rock is the nearest now


def test_no_target_means_no_force(make_sim):
    sim = make_sim()
    w = sim.world
    w.add_force("chase", Seek())
    w.add_force("far", Seek(target="point", point=(100.0, 0.0), max_distance=10.0))
    w.add_force("ghost", Seek(target="entity", name="nobody"))
    e = w.spawn(body=dict(position=(0.0, 0.0), forces=("chase", "far", "ghost")))
    sim.step(1)
    assert tuple(w.columns.force_acc[w.row_of(e)]) == (0.0, 0.0)  # no player, point out of reach, no such name


def test_bulk_equals_one_entity_and_the_numpy_reference(make_sim):
    sim = make_sim()
    w = sim.world
    force = Seek(intensity=7.0, speed=2.5)
    w.add_force("chase", force)
    w.spawn(Player(), body=dict(position=(3.0, -4.0), velocity=(1.0, 0.0)))
    rng = np.random.default_rng(5)
    n = 300
    speeds = rng.choice([1.0, 4.0, math.inf], n)
    ids = w.spawn_many(n, positions=rng.uniform(-20, 20, (n, 2)), velocities=rng.normal(0, 3, (n, 2)),
                       body=dict(forces=("chase",)), columns={"max_speed": speeds})
    ForceSystem(w).process(1 / 120)
    cols = w.columns
    rows = w.rows_of(ids)
    bulk = cols.force_acc[rows].copy()
    for entity, expected in zip(ids[:40], bulk[:40], strict=True):
        assert force.acceleration_of(w, entity, 1 / 120) == tuple(expected)
    want = seek_reference(cols.pos[rows], cols.vel[rows], cols.max_speed[rows],
                          np.broadcast_to(cols.pos[0], (n, 2)), np.ones(n, bool), 7.0, 2.5, 1 / 120)
    np.testing.assert_array_equal(bulk, want)


def test_without_the_world_a_targeted_force_says_so(make_sim):
    w = make_sim().world
    w.spawn(body=dict(position=(0.0, 0.0)))
    for force in (Seek(), Evade()):
        with pytest.raises(TypeError, match="in the world"):
            force.acceleration(w.columns, slice(None), 0.01)
        with pytest.raises(TypeError, match="in the world"):
            force.add_to(np.zeros((1, 2)), w.columns, np.ones(1, np.uint32), np.uint32(1), 0.01)
