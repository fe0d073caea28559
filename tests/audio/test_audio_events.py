"""popecs.events: emit in bulk, a per-step queue for subscribers, and the events popecs raises itself.

Events are never simulation state: a world's digest is the same whatever was emitted.
"""
import numpy as np
import pytest

from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.ecs.components import Health, Score
from popecs.ecs.persist import state_digest
from popecs.ecs.system import System
from popecs.ecs.world import World
from popecs.events import GAME_EVENTS, EventQueue, emit, events_plugin, queue_of
from popecs.input import ScriptedInput
from popecs.loop.game import Game


def test_without_a_queue_emit_does_nothing():
    world = World()
    emit(world, "bump", 5)
    assert queue_of(world) is None


def test_a_step_s_events_reach_the_subscribers_once_then_the_queue_is_empty():
    game = Game(World(seed=2))
    queue = events_plugin(game)
    assert events_plugin(game) is queue  # one queue, one system
    seen = []
    queue.subscribe(seen.append)

    class Bumps(System):
        def process(self, dt):
            step = self.world.step_count
            if step in (3, 4):
                emit(self.world, "bump", count=1000, positions=np.full((1000, 2), float(step)))
                emit(self.world, "whoosh")
                assert queue.count("bump") == 1000 and len(queue.pending()) == 2

    game.add_system(Bumps(game.world))
    game.run_steps(6)
    assert len(seen) == 6 and [[(b.name, b.count, b.step) for b in batches] for batches in seen if batches] == [
        [("bump", 1000, 3), ("whoosh", 1, 3)], [("bump", 1000, 4), ("whoosh", 1, 4)]]
    assert seen[4][0].positions.shape == (1000, 2) and seen[4][0].positions[0, 0] == 4.0
    assert queue.totals == {"bump": 2000, "whoosh": 2} and queue.pending() == () and queue.last_step == []


def test_bad_events_are_refused_with_what_was_expected():
    queue = EventQueue()
    with pytest.raises(ValueError, match="non-empty string"):
        queue.emit("")
    with pytest.raises(ValueError, match="whole number >= 0"):
        queue.emit("bump", -1)
    with pytest.raises(ValueError, match="3 positions for 2 events"):
        queue.emit("bump", 2, [[0, 0], [1, 1], [2, 2]])
    queue.emit("bump", 0)
    assert queue.drain() == []
    with pytest.raises(TypeError):
        queue.subscribe(42)


def test_events_are_not_in_the_state_digest():
    a, b = World(seed=5), World(seed=5)
    for w in (a, b):
        w.spawn(Score(3), body={"position": (1.0, 2.0)})
    queue = queue_of(b, create=True)
    emit(b, "score", 7, np.zeros((7, 2)))
    assert len(queue.pending()) == 1
    assert state_digest(a) == state_digest(b)


ARENA = "games/arena/world.toml"


def test_ballworld_raises_hop_jump_score_hit_game_over_and_restart():
    """Hops (the first of a flight is also a jump), a ball jumped (score), balls taken (hit) to game over, restart."""
    from games.ballworld import CONFIG

    cfg = load_config(CONFIG)
    script = ScriptedInput.steps([(10, "hop", 5), (70, "hop", 5), (400, "restart", 2)])
    game = ConfiguredGame(cfg, input_source=script)
    got = []
    game.events.subscribe(lambda batches: got.extend((b.step, b.name, b.count) for b in batches))
    player = game.player
    game.run_steps(60)
    assert [(s, n) for s, n, _ in got] == [(10, "hop"), (10, "jump")]
    game.run_steps(40)  # a second hop in mid-air at step 70 (after hop_wait): a hop, not a jump
    assert [(s, n) for s, n, _ in got][2:] == [(70, "hop")]
    world = game.world
    world.component(player, Score).add(2)        # as a rule scores ...
    game.run_steps(1)
    world.component(player, Health).damage(1, world.time)  # ... and a ball bumps
    game.run_steps(1)
    assert [(n, c) for _, n, c in got][3:] == [("score", 1), ("hit", 1)]
    world.component(player, Health).damage(10, world.time + 1.0)
    game.run_steps(2)
    assert game.game_over and [n for _, n, _ in got][-2:] == ["hit", "game_over"]
    game.run_steps(400 - world.step_count + 3)
    assert not game.game_over and got[-1][1] == "restart" and got[-1][0] == 400
    assert [n for _, n, _ in got].count("game_over") == 1  # not once per frozen step


def test_arena_contacts_raise_pickup_and_bump_once_per_touch():
    cfg = load_config(ARENA)
    game = ConfiguredGame(cfg, input_source=ScriptedInput.autopilot(
        lambda world, step: {"up"} | ({"left"} if step % 200 < 40 else set())))
    got = []
    game.events.subscribe(lambda batches: got.extend((b.name, b.count) for b in batches))
    game.run_steps(2400)
    totals = game.events.totals
    assert totals["pickup"] >= 1 and totals["bump"] >= 1
    assert totals["pickup"] == game.status()["gems"]  # each gem taken is one pickup
    assert totals["score"] >= 1 and set(totals) <= set(GAME_EVENTS)


def test_fire_and_explode_follow_the_shooting_plugins_running_totals():
    """The armed system keeps totals of shots and kills in world.resources["combat"]; their rises are events."""
    from popecs.events.detect import EventDetector

    game = Game(World(seed=1))
    queue = events_plugin(game)
    game.add_system(EventDetector(game.world))
    script = {2: {"shots": 3, "kills": 0}, 3: {"shots": 3, "kills": 1}, 5: {"shots": 10, "kills": 3}}

    class Shooting(System):
        def process(self, dt):
            if self.world.step_count in script:
                self.world.resources["combat"] = dict(script[self.world.step_count])

    game.add_system(Shooting(game.world), priority=600)
    got = []
    queue.subscribe(lambda batches: got.extend((b.step, b.name, b.count) for b in batches))
    game.run_steps(7)
    assert got == [(2, "fire", 3), (3, "explode", 1), (5, "fire", 7), (5, "explode", 2)]
    assert game.world.resources["combat"] == {"shots": 10, "kills": 3}  # read, not changed
