"""Determinism, state digests, and save / load / continue = never saved."""
import io

import numpy as np
import pytest

from popecs.ecs import Counters, Health, Score, System, World, tag
from popecs.ecs.persist import SaveFileError, StateError, dumps, load, loads, save, state_digest
from popecs.loop import Game
from popecs.physics import Border, Drag, Gravity

Ball = tag("Ball")


class Spawner(System):
    """Random spawns and deletes every few steps, driven by the world's seeded RNG."""

    priority = 650

    def process(self, dt):
        w = self.world
        if w.step_count % 7 == 0:
            w.spawn_later(Ball(), Health(value=3), body=dict(
                position=(w.rng.uniform(1, 99), w.rng.uniform(1, 11)), velocity=w.rng.normal(size=2) * 4,
                radius=w.rng.uniform(0.3, 0.8), bounciness=0.9, forces=("gravity", "drag"), edge=("die", "bounce")))
        if w.step_count % 11 == 0 and len(w.columns):
            w.delete_later(int(w.columns.entity[w.rng.integers(len(w.columns))]))


def make_game(seed=42):
    world = World(seed=seed, border=Border.sized(100, 12))
    world.add_force("gravity", Gravity(25, (-0.3, -1)))
    world.add_force("drag", Drag(0.2))
    world.spawn(Score(), Counters(), body=dict(position=(2, 1), edge="clamp"))
    return Game(world, [Spawner(world)])


def test_same_seed_same_digest_and_different_seed_differs():
    a, b, c = make_game(1), make_game(1), make_game(2)
    for g in (a, b, c):
        g.run_steps(500)
    assert state_digest(a.world) == state_digest(b.world)
    assert state_digest(a.world) != state_digest(c.world)
    assert len(a.world.columns) > 10


def test_save_load_continue_equals_never_saved(tmp_path):
    never = make_game()
    never.run_steps(1200)
    saved = make_game()
    saved.run_steps(600)
    path = tmp_path / "game.sav"
    save(saved.world, path, game="test")
    resumed = make_game(seed=999)  # a different game object; everything comes from the file
    resumed.world.spawn(Ball(), body=dict(position=(5, 5)))
    load(resumed.world, path, game="test")
    assert state_digest(resumed.world) == state_digest(saved.world)
    resumed.run_steps(600)
    assert state_digest(resumed.world) == state_digest(never.world)
    # entity ids survive, and new ones continue the sequence
    assert resumed.world.entities() == never.world.entities()


@pytest.mark.parametrize("damage", ["truncate", "flip", "magic", "append", "game", "empty"])
def test_bad_save_files_raise_and_leave_game_untouched(damage):
    g = make_game()
    g.run_steps(100)
    data = bytearray(dumps(g.world, game="test"))
    other = make_game(seed=5)
    other.run_steps(50)
    before = state_digest(other.world)
    game_name = "test"
    if damage == "truncate":
        data = data[: len(data) // 2]
    elif damage == "flip":
        data[len(data) // 2] ^= 0x40
    elif damage == "magic":
        data[:4] = b"PK\x03\x04"
    elif damage == "append":
        data += b"junk"
    elif damage == "game":
        game_name = "other-game"
    elif damage == "empty":
        data = b""
    with pytest.raises(SaveFileError) as info:
        loads(other.world, bytes(data), game=game_name, where="slot1.sav")
    assert "slot1.sav" in str(info.value)
    assert state_digest(other.world) == before
    other.run_steps(10)  # still runs


def test_missing_file_and_unsaveable_component(tmp_path):
    g = make_game()
    with pytest.raises(SaveFileError, match="cannot read save file"):
        load(g.world, tmp_path / "nope.sav")

    class Opaque:
        pass

    g.world.spawn(Opaque())
    with pytest.raises(StateError, match=r"Opaque.*not registered"):
        dumps(g.world)


def test_save_to_file_object_and_digest_ignores_world_name():
    g = make_game()
    g.run_steps(30)
    buf = io.BytesIO()
    save(g.world, buf)
    h = make_game()
    buf.seek(0)
    load(h.world, buf)
    assert h.world.name != g.world.name
    assert state_digest(h.world) == state_digest(g.world)
    assert np.array_equal(h.world.columns.pos, g.world.columns.pos)


def _forged(data: bytes, edit) -> bytes:
    """A save whose document was changed and whose checksum was recomputed (SHA-256 is no signature)."""
    import hashlib
    import json
    import struct

    from popecs.ecs.persist import _PREFIX

    magic, version, header_len = _PREFIX.unpack_from(data)
    header = json.loads(data[_PREFIX.size:_PREFIX.size + header_len])
    payload = data[_PREFIX.size + header_len:]
    (body_len,) = struct.unpack_from("<Q", payload)
    doc = json.loads(payload[8:8 + body_len])
    npz = payload[8 + body_len:]
    cols = dict(np.load(io.BytesIO(npz)))
    edit(doc, cols)
    buf = io.BytesIO()
    np.savez(buf, **cols)
    body = json.dumps(doc).encode()
    payload = struct.pack("<Q", len(body)) + body + buf.getvalue()
    header.update(length=len(payload), sha256=hashlib.sha256(payload).hexdigest())
    h = json.dumps(header).encode()
    return _PREFIX.pack(magic, version, len(h)) + h + payload


@pytest.mark.parametrize("what", ["seed", "nan_position", "negative_radius", "resources", "hook", "next_entity",
                                  "health_text", "ghost_delete"])
def test_forged_saves_with_valid_checksums_are_refused_whole(what):
    from popecs.collisions.system import collision_plugin

    g = make_game()
    collision_plugin(g.world)
    g.run_steps(50)

    def edit(doc, cols):
        if what == "seed":
            doc["seed"] = "abc"
        elif what == "nan_position":
            cols["pos"][0, 0] = np.nan
        elif what == "negative_radius":
            cols["radius"][0] = -1.0
        elif what == "resources":
            doc["resources"] = 5
        elif what == "hook":
            doc["hooks"]["collisions.touching"] = ["not", "keys"]
        elif what == "next_entity":
            doc["next_entity"] = 0  # new spawns would reuse live ids
        elif what == "health_text":
            healths = [comp for _, comps in doc["entities"] for comp in comps if comp[0] == "Health"]
            assert healths
            healths[0][1]["value"] = "x"
        elif what == "ghost_delete":
            doc["pending_deletes"] = [999]

    data = _forged(dumps(g.world, game="test"), edit)
    other = make_game(seed=5)
    collision_plugin(other.world)
    other.run_steps(20)
    before, rows = state_digest(other.world), len(other.world.columns)
    with pytest.raises(SaveFileError, match=r"forged\.sav"):
        loads(other.world, data, game="test", where="forged.sav")
    assert state_digest(other.world) == before and len(other.world.columns) == rows
    other.run_steps(5)


def _big_world(name: str, n: int = 3000) -> World:
    """A few thousand bodies of mixed components (one changed through esper), some entities without a body."""
    import esper

    from popecs.ecs import BodySpec, Name

    world = World(name=name, seed=9, border=Border.sized(400, 12))
    rng = np.random.default_rng(4)
    pos = np.column_stack([rng.uniform(1, 399, n), rng.uniform(1, 11, n)])
    world.spawn_many(n, lambda: (Ball(), Health(value=2)), body=BodySpec(bounciness=0.7), positions=pos,
                     velocities=rng.normal(size=(n, 2)), columns={"radius": rng.uniform(0.2, 0.6, n)})
    world.spawn_many(10, lambda: (Name("scenery"),))
    world.spawn(Score(value=12), Counters({"hoops": 3}), body=dict(position=(2, 1)))
    world.delete_rows_later(rng.choice(n, 200, replace=False))  # holes filled from the tail: ids out of row order
    world.flush()
    world.activate()
    esper.add_component(int(world.columns.entity[5]), Score(value=1))  # a body changed through esper
    return world


def _components_by_entity(world: World) -> dict:
    import dataclasses

    return {e: sorted((type(c).__name__, dataclasses.asdict(c)) for c in comps)
            for e, comps in world._components_of_all()}


def test_a_save_of_thousands_of_bodies_loads_in_bulk_to_the_same_state():
    import esper

    saved = _big_world("persist-big")
    data, digest = dumps(saved), state_digest(saved)
    expected_cols, expected_comps = saved.columns.snapshot(), _components_by_entity(saved)
    expected_ids = saved.entities()
    other = World(name="persist-big-load", seed=1, border=Border.sized(400, 12))
    stale = other.body(other.spawn(body=dict(position=(1, 1))))
    loads(other, data)
    assert state_digest(other) == digest
    assert other.entities() == expected_ids
    got = other.columns.snapshot()
    assert got.keys() == expected_cols.keys()
    for name, column in expected_cols.items():
        np.testing.assert_array_equal(got[name], column, err_msg=name)
    assert _components_by_entity(other) == expected_comps
    for e in other.columns.entity[::97].tolist():  # handles onto the loaded rows
        assert other.body(e).row == other.row_of(e)
        assert tuple(other.transform(e).position) == tuple(got["pos"][other.row_of(e)])
    assert not stale.alive  # a handle from before the load is dead, not reading someone else's row
    other.activate()
    # esper tables only for the body-less entities and the two bodies of a kind of their own (the player, the
    # body given a Score through esper): the 2,799 others were loaded packed
    assert dict.__len__(esper._entities) == 12 and len(other.columns) == 2801
    assert other.ids_with(Score).tolist() == saved.ids_with(Score).tolist()
    assert int(saved.columns.entity[5]) in other.ids_with(Score).tolist()
    saved.close()
    other.close()
