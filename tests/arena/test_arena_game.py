"""The second game: a wrapping arena, scooter controls, solid rocks, gems to collect; all from its configuration."""
import math

import numpy as np
import pytest

from games.arena import CONFIG
from games.arena.rules import Gem, Rock
from popecs.config.game import ConfiguredGame
from popecs.ecs import Counters, Health, Score
from popecs.ecs.persist import state_digest
from popecs.input import ScriptedInput


def make(actions=None, seed=None):
    source = ScriptedInput.autopilot(actions) if actions is not None else None
    return ConfiguredGame(CONFIG, seed=seed, input_source=source)


def test_the_ship_wraps_around_the_arena():
    game = make(lambda w, s: {"up"})  # full thrust along heading 0 (+x)
    w, ship = game.world, game.player
    for e, _ in list(w.query(Rock)) + list(w.query(Gem)):
        w.delete(e)
    game.config.spawners["rocks"]["rate"] = 0.0
    xs = []
    for _ in range(int(8 / game.dt)):
        game.step()
        xs.append(w.body(ship).position.x)
    xs = np.array(xs)
    assert (np.diff(xs) < -10).any(), "the ship never wrapped from the right edge to the left"
    assert xs.min() >= w.border.xmin and xs.max() < w.border.xmax


def test_scooter_turns_left_counter_clockwise():
    game = make(lambda w, s: {"left"})
    game.run_steps(int(0.5 / game.dt))
    heading = game.world.body(game.player).row
    assert game.world.columns.heading[heading] == pytest.approx(3.5 * 0.5, rel=0.02)


def test_touching_a_gem_scores_and_a_new_gem_appears():
    game = make()
    w, ship = game.world, game.player
    gems = sorted(e for e, _ in w.query(Gem))
    target = gems[0]
    w.body(ship).position = tuple(w.body(target).position)
    game.step()
    assert not w.exists(target)
    assert w.component(ship, Score).value == 1 and w.component(ship, Counters)["gems"] == 1
    assert len(list(w.query(Gem))) == len(gems)


def test_rocks_bounce_off_each_other_and_hurt_the_ship():
    game = make()
    w, ship = game.world, game.player
    rocks = sorted(e for e, _ in w.query(Rock))
    a, b = rocks[:2]
    w.body(a).position, w.body(a).velocity = (-3.0, 5.0), (3.0, 0.0)
    w.body(b).position, w.body(b).velocity = (3.0, 5.0), (-3.0, 0.0)
    for e in rocks[2:]:
        w.delete(e)
    w.body(ship).position = (0.0, -6.0)
    game.run_steps(int(1.5 / game.dt))
    assert w.body(a).velocity.x < 0 < w.body(b).velocity.x, "the rocks did not bounce apart"
    w.body(a).position, w.body(a).velocity = (0.0, -4.0), (0.0, -3.0)
    health = w.component(ship, Health).value
    game.run_steps(int(1.0 / game.dt))
    assert w.component(ship, Health).value == health - 1


def test_same_seed_same_digest():
    def drive(w, s):
        return {"up", "left"} if (s // 60) % 2 else {"up"}

    a, b = make(drive), make(drive)
    a.run_steps(600)
    b.run_steps(600)
    assert state_digest(a.world) == state_digest(b.world)
    assert all(math.isfinite(v) for v in a.world.columns.pos.ravel())


def test_gems_taken_in_one_step_score_each_and_come_back_in_one_spawn(monkeypatch):
    """Several gems under the ship in one step: each scores, and all come back through one bulk spawner call."""
    game = make(seed=3)
    w, ship = game.world, game.player
    for e, _ in list(w.query(Rock)) + list(w.query(Gem)):
        w.delete(e)
    game.config.spawners["rocks"]["rate"] = 0.0
    spec = game.config.spawners["gems"]
    game.spawners.spawn_many(spec, 4, later=False)
    gems = sorted(e for e, _ in w.query(Gem))
    at = w.body(ship).position
    for k, gem in enumerate(gems):
        body = w.body(gem)
        body.position = (at.x + 0.1 * k, at.y)
        body.velocity = (0.0, 0.0)
    calls = []
    real = game.spawners.spawn_many
    monkeypatch.setattr(game.spawners, "spawn_many", lambda s, n, **kw: calls.append(n) or real(s, n, **kw))
    before = w.component(ship, Score).value
    game.step()
    assert calls == [4]
    assert w.component(ship, Score).value == before + 4 * game.config.rules["gem_score"]
    assert w.component(ship, Counters)["gems"] == 4
    assert sorted(e for e, _ in w.query(Gem)) != gems and len(list(w.query(Gem))) == 4
    w.close()


def test_the_autopilot_collects_gems_and_its_run_is_reproducible():
    from games.arena.autopilot import autopilot

    digests = []
    for _ in range(2):
        game = make(autopilot, seed=1)
        game.run_steps(2400)  # 20 s of game time
        summary = game.summary()
        assert summary["gems"] >= 3 and summary["score"] == summary["gems"] and not summary["game_over"]
        digests.append(summary["state_digest"])
    assert digests[0] == digests[1]
