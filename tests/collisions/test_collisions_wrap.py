"""Bodies that wrap collide across the border too, measured the short way round."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from popecs.collisions.system import collision_plugin
from popecs.ecs import World
from popecs.ecs.components import tag
from popecs.physics import Border

Rock = tag("Rock")


BORDER = Border(0, 0, 10, 6)


def world_with(bodies, border=BORDER):
    world = World(border=border)
    for spec in bodies:
        world.spawn(Rock(), body=dict(max_speed=100.0, **spec))
    system = collision_plugin(world)
    return world, system


def test_discs_straddling_the_wrapping_edge_bounce_apart():
    world, system = world_with([dict(position=(9.9, 3), velocity=(2, 0), radius=0.3, edge="wrap"),
                                dict(position=(0.1, 3), velocity=(-2, 0), radius=0.3, edge="wrap")])
    system.process(1 / 120)
    assert system.stats.physical == 1
    a, b = world.entities()
    assert world.body(a).velocity.x < 0 < world.body(b).velocity.x  # equal masses swap: they bounce back
    # measured across the edge: pushed apart the short way, still inside the border
    assert 0 <= world.body(a).position.x < 10 and 0 <= world.body(b).position.x < 10


def test_handlers_see_contacts_across_the_edge_with_the_short_normal():
    world, system = world_with([dict(position=(3, 5.9), radius=0.3, edge="wrap", fixed=True),
                                dict(position=(3, 0.1), radius=0.3, edge="wrap", fixed=True)])
    seen = []
    system.on(Rock, Rock, lambda w, c: seen.append(c))
    system.process(0.0)
    assert len(seen) == 1
    lo_y = world.body(seen[0].entity_a).position.y
    assert seen[0].normal[1] == pytest.approx(1.0 if lo_y > 3 else -1.0)  # up across the top edge, not down 5.8
    assert seen[0].depth == pytest.approx(0.4)


def test_non_wrapping_bodies_do_not_meet_across_the_edge():
    _, system = world_with([dict(position=(9.9, 3), radius=0.3, edge="bounce"),
                            dict(position=(0.1, 3), radius=0.3, edge="wrap")])
    system.process(0.0)
    assert system.stats.contacts == 0


def brute_force_wrapped(pos, r, width, height):
    """Every overlapping pair, minimum image on both axes (all bodies wrap)."""
    d = pos[None, :, :] - pos[:, None, :]
    d[..., 0] -= width * np.round(d[..., 0] / width)
    d[..., 1] -= height * np.round(d[..., 1] / height)
    dist = np.hypot(d[..., 0], d[..., 1])
    hit = (dist < r[:, None] + r[None, :]) & np.triu(np.ones((len(r), len(r)), bool), 1)
    return set(zip(*np.nonzero(hit), strict=True))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(2, 150))
def test_wrapped_contacts_match_brute_force(seed, n):
    rng = np.random.default_rng(seed)
    border = Border(0, 0, 12, 8)
    world = World(border=border)
    for _ in range(n):
        world.spawn(body=dict(position=(rng.uniform(0, 12), rng.uniform(0, 8)), radius=rng.uniform(0.2, 0.9),
                              edge="wrap", fixed=True))
    system = collision_plugin(world)
    system.process(0.0)
    contacts = system.last_contacts
    got = {(int(a), int(b)) for a, b, dep in zip(contacts.i, contacts.j, contacts.depth, strict=True) if dep > 0}
    want = {(int(a), int(b)) for a, b in brute_force_wrapped(world.columns.pos, world.columns.radius, 12, 8)}
    assert got == want


def test_arena_rocks_collide_across_its_wrapping_edges():
    from games.arena import CONFIG
    from games.arena.rules import Rock as ArenaRock
    from popecs.config.game import ConfiguredGame

    game = ConfiguredGame(CONFIG)
    w = game.world
    rocks = sorted(e for e, _ in w.query(ArenaRock))
    a, b = rocks[:2]
    for e in rocks[2:]:
        w.delete(e)
    b_ = w.border
    w.body(a).position, w.body(a).velocity = (b_.xmax - 0.5, 0.0), (2.0, 0.0)
    w.body(b).position, w.body(b).velocity = (b_.xmin + 0.5, 0.0), (-2.0, 0.0)
    w.body(game.player).position = (0.0, 6.0)
    game.run_steps(60)
    assert w.body(a).velocity.x < 0 < w.body(b).velocity.x
