"""Static walls: reflection (tangential kept, normal times bounciness), no tunnelling, corners, sensors, wraps."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.collisions import Wall
from popecs.ecs import BodySpec, ComponentValueError
from popecs.physics import Border, Gravity


def test_fast_body_never_tunnels_through_a_thin_wall(make_sim):
    sim = make_sim(border=Border.sized(20, 10, (-10, -5)))
    sim.collisions.add_wall(0.0, -5.0, 0.01, 5.0, layer=0b10)  # 1 cm thick, across the whole world
    rng = np.random.default_rng(7)
    for _ in range(50):
        x = rng.uniform(-9, -1)
        v = rng.uniform(-1, 1, 2) * 200  # up to ~3 units a step at 1/60 s, radius 0.1
        sim.world.spawn(body=BodySpec(position=(x, rng.uniform(-4, 4)), velocity=tuple(v), radius=0.1,
                                      max_speed=400, layer=0b01, mask=0b10))  # walls only
    cols = sim.world.columns
    hits = 0
    for _ in range(600):
        sim.step(dt=1 / 60)
        hits += sim.collisions.stats.wall_hits
        assert (cols.pos[:, 0] <= 0.0 - 0.1 + 1e-9).all()
    assert hits > 100
    assert sim.collisions.stats.pairs == 0
    assert np.isfinite(cols.pos).all()


def test_reflection_keeps_tangential_and_scales_normal(make_sim):
    sim = make_sim(border=Border.sized(20, 20, (-10, -10)))
    sim.collisions.add_wall(-5, -1, 5, 0, bounciness=0.5)  # a floor slab, top face at y = 0
    ball = sim.world.spawn(body=BodySpec(position=(0, 0.6), velocity=(1.0, -12.0), radius=0.5,
                                         bounciness=0.8, max_speed=50))
    sim.step(dt=1 / 60)
    vel = sim.world.velocity(ball)
    assert vel.x == pytest.approx(1.0)
    assert vel.y == pytest.approx(12.0 * 0.5 * 0.8)
    assert sim.world.transform(ball).position.y >= 0.5
    assert sim.collisions.stats.wall_hits == 1


def test_ball_rests_on_a_wall_under_gravity(make_sim):
    sim = make_sim(border=Border.sized(20, 20, (-10, -10)))
    sim.world.add_force("gravity", Gravity(9.8))
    sim.collisions.add_wall(-5, -1, 5, 0, bounciness=0.0)
    ball = sim.world.spawn(body=BodySpec(position=(0, 3), radius=0.5, forces=("gravity",), max_speed=50))
    sim.step(600)
    assert sim.world.transform(ball).position.y == pytest.approx(0.5, abs=1e-6)
    assert abs(sim.world.velocity(ball).y) < 0.2


def test_fast_ball_stays_in_a_closed_box_of_walls_corners_included(make_sim):
    sim = make_sim(border=Border.sized(20, 20, (-10, -10)))
    for box in ((-5, -1, 5, 0), (-6, -1, -5, 6), (5, -1, 6, 6), (-6, 5, 6, 6)):  # floor, left, right, ceiling
        sim.collisions.add_wall(*box)
    ball = sim.world.spawn(body=BodySpec(position=(-3, 2), velocity=(-90, -89), radius=0.3, max_speed=200))
    hits = 0
    for _ in range(300):
        sim.step(dt=1 / 60)
        hits += sim.collisions.stats.wall_hits
        x, y = sim.world.transform(ball).position
        assert -5 + 0.3 - 1e-9 <= x <= 5 - 0.3 + 1e-9
        assert 0 + 0.3 - 1e-9 <= y <= 5 - 0.3 + 1e-9
    assert hits > 50


def test_body_starting_inside_a_wall_is_pushed_out_the_nearest_face(make_sim):
    sim = make_sim(border=Border.sized(20, 20, (-10, -10)))
    sim.collisions.add_wall(-5, -1, 5, 0)
    ball = sim.world.spawn(body=BodySpec(position=(0, -0.2), radius=0.5))
    sim.step()
    assert sim.world.transform(ball).position.y == pytest.approx(0.5)


def test_sensors_fixed_bodies_and_masked_layers_pass_through(make_sim):
    sim = make_sim(border=Border.sized(20, 20, (-10, -10)))
    sim.collisions.add_wall(-0.05, -10, 0.05, 10, layer=0b100)
    start = dict(position=(-1, 0), velocity=(4, 0), radius=0.2, max_speed=10)
    sensor = sim.world.spawn(body=BodySpec(**start, extra={"solid": False}))
    masked = sim.world.spawn(body=BodySpec(**start, mask=0b011, layer=0b1000))
    solid = sim.world.spawn(body=BodySpec(**start, layer=0b1000))
    sim.step(90)
    assert sim.world.transform(sensor).position.x > 1.0
    assert sim.world.transform(masked).position.x > 1.0
    assert sim.world.transform(solid).position.x < -0.2


def test_wrapping_body_is_not_swept_across_the_world(make_sim):
    sim = make_sim(border=Border.sized(20, 10, (-10, -5)))
    sim.collisions.add_wall(-1, -5, 1, 5)  # a wall in the middle the wrap path would cross
    ball = sim.world.spawn(body=BodySpec(position=(9.95, 0), velocity=(6, 0), radius=0.2, edge="wrap",
                                         max_speed=10))
    sim.step(dt=1 / 60)
    x = sim.world.transform(ball).position.x
    assert x < -9.0  # wrapped, not stopped by the wall
    assert sim.world.velocity(ball).x == pytest.approx(6)


def test_wall_validation():
    with pytest.raises(ComponentValueError, match="xmax > xmin"):
        Wall(1, 0, 0, 1)
    with pytest.raises(ComponentValueError, match="bounciness"):
        Wall(0, 0, 1, 1, bounciness=2)
    with pytest.raises(ComponentValueError, match="axis-aligned"):
        Wall.segment((0, 0), (1, 1))
    w = Wall.segment((0, 2), (4, 2), thickness=0.2)
    assert (w.xmin, w.ymin, w.xmax, w.ymax) == pytest.approx((0, 1.9, 4, 2.1))


def test_replace_swaps_every_wall_at_once_and_a_moved_wall_stops_bodies_where_it_now_is(make_sim):
    sim = make_sim(border=Border.sized(20, 10, (-10, -5)))
    walls = sim.collisions.walls
    walls.add(Wall(-10.0, -1.0, 10.0, -0.9))                  # a floor at y = -1
    body = sim.world.spawn(body=BodySpec(position=(0.0, 2.0), velocity=(0.0, -5.0), radius=0.2, max_speed=50))
    walls.replace([Wall(-10.0, 0.9, 10.0, 1.0), Wall(-10.0, -4.0, -9.0, -3.0)])   # the floor moved up to y = 1
    assert len(walls) == 2 and [w.ymax for w in walls] == [1.0, -3.0]
    for _ in range(60):
        sim.step(dt=1 / 60)
        assert sim.world.body(body).position.y >= 1.0 + 0.2 - 1e-9   # it never reaches the old floor's height
    walls.replace([])
    assert len(walls) == 0
    with pytest.raises(TypeError, match="list of Wall"):
        walls.replace([(0, 0, 1, 1)])  # type: ignore[list-item]
