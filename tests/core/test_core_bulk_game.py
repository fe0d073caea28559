"""Bulk spawning in configured games: spawners, prefabs, Ballworld's --balls, and the HUD status."""
from __future__ import annotations

import dataclasses

import esper
import numpy as np
import pytest

from games.ballworld import CONFIG
from games.ballworld import rules as ballworld_rules
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.ecs.persist import state_digest


def _game(extra_balls: int = 0, first_balls: int = 0) -> ConfiguredGame:
    cfg = load_config(CONFIG)
    cfg.rules["extra_balls"] = extra_balls
    cfg.rules["first_balls"] = first_balls
    return ConfiguredGame(cfg)


def _state(game: ConfiguredGame) -> tuple[dict, dict, str, dict]:
    w = game.world
    w.activate()
    comps = {e: [(type(c).__name__, dataclasses.asdict(c)) for c in esper.components_for_entity(e)
                 if dataclasses.is_dataclass(c)] for e in w.entities()}
    return w.columns.snapshot(), comps, state_digest(w), w.rng.bit_generator.state


def _same(a: tuple, b: tuple) -> None:
    snap_a, comps_a, digest_a, rng_a = a
    snap_b, comps_b, digest_b, rng_b = b
    assert snap_a.keys() == snap_b.keys()
    for name in snap_a:
        assert np.array_equal(snap_a[name], snap_b[name]), name
    assert comps_a == comps_b
    assert rng_a == rng_b
    assert digest_a == digest_b


@pytest.mark.parametrize("later", [False, True])
def test_spawner_spawn_many_makes_what_spawn_one_makes_one_at_a_time(later):
    spec = _game().config.spawners["balls"]  # player-relative x, a radius range and colours
    states = []
    for bulk in (False, True):
        game = _game()
        game.spawners.tune("balls", speed=1.5)  # tuned speed and max_speed too
        if bulk:
            game.spawners.spawn_many(spec, 25, later=later)
        else:
            for _ in range(25):
                game.spawners.spawn_one(spec, later=later)
        if later:
            assert game.spawners._queued("ball") == 25
            assert game.world.flush() == (0, 25)
        states.append(_state(game))
        assert game.world.resources["spawned"]["ball"] == 25
        game.world.close()
    _same(*states)
    snap = states[1][0]
    balls = snap["prefab"] == list(load_config(CONFIG).prefabs).index("ball")
    assert balls.sum() == 25
    assert len(np.unique(snap["color"][balls], axis=0)) > 1        # colours drawn per ball
    assert len(np.unique(snap["radius"][balls])) == 25              # radius drawn per ball ...
    assert np.allclose(snap["mass"][balls], snap["radius"][balls] ** 3)  # ... and mass follows it


def test_ballworld_balls_in_chunks_make_the_same_world(monkeypatch):
    """--balls spawns in bulk chunks (the progress bar moves per chunk); the chunking changes nothing."""
    whole = _game(extra_balls=60, first_balls=3)
    expected = _state(whole)
    whole.world.close()
    monkeypatch.setattr(ballworld_rules, "POPULATE_CHUNK", 7)
    chunked = _game(extra_balls=60, first_balls=3)
    _same(_state(chunked), expected)
    assert len(chunked.world.columns) == 60 + 3 + 2  # the balls, the first balls, the player and the hoop
    chunked.world.close()


def test_prefab_component_factory_gives_fresh_components_like_build():
    game = _game()
    make = game.prefabs.component_factory("ball")
    built, _ = game.prefabs.build("ball", (0.0, 0.0))
    a, b = make(), make()
    assert [dataclasses.asdict(c) for c in a] == [dataclasses.asdict(c) for c in built]
    assert [type(c) for c in a] == [type(c) for c in built]
    for x, y in zip(a, b, strict=False):
        assert x is not y
        for f in dataclasses.fields(x):
            value = getattr(x, f.name)
            if isinstance(value, (dict, list, set)):
                assert value is not getattr(y, f.name), f"{type(x).__name__}.{f.name} is shared"
    game.world.close()


def test_hud_status_counts_entities_without_listing_them(monkeypatch):
    game = _game(extra_balls=20)
    n = len(game.world.entities())

    def no_listing() -> list[int]:
        raise AssertionError("status() must not list (and sort) every entity each frame")

    monkeypatch.setattr(game.world, "entities", no_listing)
    assert game.status()["entities"] == n == game.world.entity_count()
    game.world.close()
