"""A composite sprite's parts survive the state digest, a save and a load (they are plain data in the file)."""
from __future__ import annotations

from popecs.ecs import BodySpec, World
from popecs.ecs.persist import dumps, loads, state_digest
from popecs.render.components import Sprite
from popecs.render.sprite_book import Part


def test_composite_parts_are_saved_digested_and_loaded_back_as_parts():
    parts = (Part(shape="line", start=(-1.0, 0.0), end=(1.0, 0.0), width=0.2),
             Part(shape="polygon", sides=5, offset=(0.5, 0.0), color=(0.2, 0.3, 0.4, 1.0)))
    world = World(seed=1)
    entity = world.spawn(Sprite(kind="composite", parts=parts), body=BodySpec(position=(1.0, 2.0)))
    digest = state_digest(world)                       # no "not serialisable" error
    data = dumps(world)
    again = World(seed=1)
    loads(again, data)
    sprite = again.component(entity, Sprite)
    assert sprite.parts == parts and all(isinstance(p, Part) for p in sprite.parts)
    assert state_digest(again) == digest
