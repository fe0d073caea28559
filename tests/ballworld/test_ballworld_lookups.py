"""A Ballworld step finds its entities from cached index arrays: no esper query or scan of the entities per step."""
from __future__ import annotations

import collections

import esper

from games.ballworld.autopilot import autopilot
from games.ballworld.rules import Ball
from popecs.ecs.world import World

from ballworld_helpers import clear_balls, make_game

# World.first is not here: it answers from the cached index (World.ids_with), no scan
SCANS = {"get_component": esper, "get_components": esper, "query": World, "entities": World}


def _count_scans(monkeypatch):
    calls: collections.Counter[str] = collections.Counter()
    for name, owner in SCANS.items():
        real = getattr(owner, name)

        def counted(*args, _real=real, _name=name, **kwargs):
            types = [a.__name__ for a in args if isinstance(a, type)]
            calls[f"{_name}({', '.join(types)})"] += 1
            return _real(*args, **kwargs)

        monkeypatch.setattr(owner, name, counted)
    return calls


def test_steady_steps_and_status_scan_no_entities(monkeypatch):
    """With nothing spawned or deleted, 20 steps with the autopilot plus the HUD status ask esper for no query."""
    game = make_game(autopilot, seed=1)
    try:
        clear_balls(game)
        game.run_steps(3)
        calls = _count_scans(monkeypatch)
        game.run_steps(20)
        game.status()
        assert sum(calls.values()) == 0, dict(calls)
    finally:
        game.world.close()


def test_index_changes_rebuild_only_from_the_holders(monkeypatch):
    """Steps with spawns and deletes rebuild the lookups from the holders of each type, never from every entity.

    The only query left is the animation's over the Health holders (the
    player), at most once a step and only when the index changed.
    """
    game = make_game(autopilot, seed=2, extra_balls=500)
    try:
        game.run_steps(30)
        calls = _count_scans(monkeypatch)
        game.run_steps(30)  # balls come and go every few steps
        assert set(calls) <= {"query(Health)", "get_component(Health)"}, dict(calls)  # world.query asks esper
        assert 0 < calls["query(Health)"] <= 30
        monkeypatch.undo()
        world = game.world
        assert world.ids_with(Ball).tolist() == sorted(e for e, _ in world.query(Ball))
        rows = world.rows_of(world.ids_with(Ball), missing=-1)
        assert (world.columns.entity[rows] == world.ids_with(Ball)).all()
    finally:
        game.world.close()
