"""Physics: bounce, wrap, clamp, free fall, max speed, fixed bodies."""
import math

import numpy as np
import pytest

from popecs.ecs import World
from popecs.loop import Game
from popecs.physics import Border, Gravity
import itertools


def one_body(edge="bounce", **body):
    world = World(border=Border(0, 0, 10, 10))
    spec = dict(position=(5, 5), radius=0.5, max_speed=math.inf, edge=edge)
    spec.update(body)
    entity = world.spawn(body=spec)
    return Game(world), world, entity


def test_bounce_keeps_bounciness_share_of_normal_speed_per_hit():
    game, world, e = one_body(velocity=(10.0, 3.0), bounciness=0.9, edge=("bounce", "wrap"))
    body = world.body(e)
    speeds = []
    prev_sign = 1
    for _ in range(2000):
        game.step()
        vx = body.velocity.x
        if np.sign(vx) != prev_sign:
            speeds.append(abs(vx))
            prev_sign = np.sign(vx)
        if len(speeds) == 4:
            break
    assert speeds[0] == pytest.approx(9.0)
    for before, after in itertools.pairwise(speeds):
        assert after == pytest.approx(0.9 * before)
    assert body.velocity.y == pytest.approx(3.0)  # tangential part untouched


def test_wrap_moves_centre_to_other_side():
    game, world, e = one_body(position=(9.9, 5), velocity=(6.0, 0), edge="wrap")
    game.run_steps(5)  # 5 * 6/120 = 0.25 -> crosses x = 10
    x = world.body(e).position.x
    assert 0 <= x < 10
    assert x == pytest.approx(9.9 + 0.25 - 10)
    assert world.body(e).velocity.x == 6.0


def test_clamp_stops_at_edge_and_kills_outward_speed():
    game, world, e = one_body(velocity=(50.0, 0), edge="clamp")
    game.run_steps(60)
    b = world.body(e)
    assert b.position.x == pytest.approx(10 - 0.5)
    assert b.velocity.x == 0.0


def test_die_edge_deletes_at_the_flush():
    game, world, e = one_body(velocity=(-50.0, 0), edge=("die", "bounce"))
    handle = world.body(e)
    game.run_steps(30)
    assert not world.exists(e)
    assert not handle.alive


@pytest.mark.parametrize("speed", [1e3, 1e6, 1e12])
def test_nothing_ever_leaves_the_border(speed):
    world = World(border=Border(0, 0, 10, 10), seed=4)
    rng = np.random.default_rng(4)
    for i in range(400):
        world.spawn(body=dict(position=rng.uniform(1, 9, 2), velocity=rng.normal(size=2) * speed,
                              radius=rng.uniform(0.1, 0.8), max_speed=math.inf, bounciness=rng.uniform(0, 1),
                              edge=["bounce", "wrap", "clamp"][i % 3]))
    game = Game(world)
    for _ in range(50):
        game.step()
        pos, r = world.columns.pos, world.columns.radius
        assert np.isfinite(pos).all() and np.isfinite(world.columns.vel).all()
        assert (pos >= 0).all() and (pos <= 10).all()
        not_wrap = world.columns.edge_x != 1
        assert (pos[not_wrap, 0] - r[not_wrap] >= -1e-9).all()
        assert (pos[not_wrap, 0] + r[not_wrap] <= 10 + 1e-9).all()


def test_free_fall_matches_analytic_within_integration_error():
    world = World(border=Border(-100, -1000, 100, 1000))
    world.add_force("gravity", Gravity(25.0, (0, -1)))
    e = world.spawn(body=dict(position=(0, 500), radius=0.5, max_speed=math.inf, forces=("gravity",)))
    game = Game(world, step=1 / 120)
    t = 2.0
    game.run_steps(240)
    y = world.body(e).position.y
    analytic = 500 - 0.5 * 25 * t * t
    # semi-implicit Euler overshoots by g*t*dt/2
    assert abs(y - analytic) <= 25 * t * (1 / 120) * 0.51 + 1e-9
    assert world.body(e).velocity.y == pytest.approx(-25 * t)


def test_max_speed_clamps_and_fixed_bodies_do_not_move():
    world = World(border=Border(-100, -100, 100, 100))
    world.add_force("gravity", Gravity(25.0))
    a = world.spawn(body=dict(position=(0, 0), max_speed=3.0, forces=("gravity",)))
    f = world.spawn(body=dict(position=(5, 5), fixed=True, velocity=(1, 1), forces=("gravity",)))
    Game(world).run_steps(120)
    assert world.body(a).speed == pytest.approx(3.0)
    assert tuple(world.body(f).position) == (5.0, 5.0)


def test_drag_slows_toward_wind():
    from popecs.physics import Drag
    world = World(border=Border(-1000, -1000, 1000, 1000))
    world.add_force("drag", Drag(0.5, wind=(1.0, 0.0)))
    e = world.spawn(body=dict(velocity=(10, 0), mass=1.0, max_speed=math.inf, forces=("drag",)))
    Game(world).run_steps(120 * 20)
    assert world.body(e).velocity.x == pytest.approx(1.0, abs=1e-3)


def test_collisions_never_push_bodies_out_of_the_border():
    from popecs.collisions.system import collision_plugin
    from popecs.physics import Gravity

    world = World(border=Border(0, 0, 10, 10), seed=2)
    world.add_force("gravity", Gravity(25))
    rng = np.random.default_rng(2)
    for i in range(600):
        world.spawn(body=dict(position=rng.uniform(0.3, 9.7, 2), radius=0.3, bounciness=0.5,
                              forces=("gravity",), edge=["bounce", "clamp"][i % 2]))
    game = Game(world, [collision_plugin(world)])
    for _ in range(120):
        game.step()
        pos, r = world.columns.pos, world.columns.radius
        assert (pos - r[:, None] >= -1e-9).all() and (pos + r[:, None] <= 10 + 1e-9).all()
