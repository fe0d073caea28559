"""A body with a composite Sprite component saves, loads and digests (its Parts are plain data in a save)."""
from popecs.ecs import World
from popecs.ecs.persist import dumps, loads, state_digest
from popecs.physics import Border
from popecs.render.components import Sprite, add_sprite_columns
from popecs.render.sprite_book import Part


def test_a_composite_sprite_component_round_trips_through_a_save():
    world = World(seed=1, border=Border(0, 0, 10, 10))
    add_sprite_columns(world)
    parts = (Part("circle"), Part("line", start=(-1.0, 0.0), end=(1.0, 0.0), width=0.5, color=(1.0, 0.0, 0.0, 1.0)))
    entity = world.spawn(Sprite(kind="composite", parts=parts), body=dict(position=(5.0, 5.0)))
    digest = state_digest(world)                       # refused before: "Object of type Part is not JSON serializable"
    data = dumps(world, game="t")
    again = World(seed=1, border=Border(0, 0, 10, 10))
    add_sprite_columns(again)
    loads(again, data, game="t")
    sprite = again.component(entity, Sprite)
    assert sprite.parts == parts and all(isinstance(p, Part) for p in sprite.parts)
    assert state_digest(again) == digest
