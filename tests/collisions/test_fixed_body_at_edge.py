"""A fixed body overlapping the border never moves, also on steps where the collisions push something."""
from popecs.collisions import collision_plugin
from popecs.ecs import World
from popecs.loop import Game
from popecs.physics import Border


def test_fixed_body_over_the_edge_stays_put_when_others_collide():
    world = World(seed=1, border=Border.sized(20, 10))
    game = Game(world)
    game.add_system(collision_plugin(world))
    marker = world.spawn(body=dict(position=(0.5, 5.0), radius=2.0, fixed=True, extra={"solid": False}))
    a = world.spawn(body=dict(position=(8.0, 5.0), velocity=(3.0, 0.0), radius=0.5))
    b = world.spawn(body=dict(position=(12.0, 5.0), velocity=(-3.0, 0.0), radius=0.5))
    game.run_steps(120)                       # a and b meet: the response runs, then the edge strategies
    assert world.body(a).velocity.x < 0 < world.body(b).velocity.x   # they did collide
    assert tuple(world.body(marker).position) == (0.5, 5.0)
    assert world.exists(marker)
