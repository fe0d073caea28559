"""Ballworld's and Arena's bulk rules against the one-pair handlers they replaced: identical games."""
from __future__ import annotations

import pytest

from games.arena import CONFIG as ARENA
from games.arena.rules import Gem, Rock
from games.ballworld import CONFIG as BALLWORLD
from games.ballworld.rules import Ball, Hoop, is_jump, replace_ball
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.ecs import Counters, Health, Player, Score
from popecs.ecs.persist import state_digest
from popecs.input import ScriptedInput


def _swap_in(game, pairs: dict) -> None:
    """Replace the game's bulk rules for these kinds by one-pair handlers."""
    for rule in list(game.collisions.rules):
        if (rule.type_a, rule.type_b) in pairs:
            assert rule.bulk, "the game's own rule should be the bulk form"
            game.collisions.remove(rule.handler)
    for (a, b), handler in pairs.items():
        game.collisions.on(a, b, handler)


def ballworld_per_pair(game) -> None:
    """Ballworld's rules as they were written before the bulk form (one call per contact)."""
    rules = game.config.rules

    def player_meets_ball(world, contact):
        player, ball = contact.entity_a, contact.entity_b
        counters = world.component(player, Counters)
        if is_jump(world.body(player).bottom, world.body(ball).position.y):
            world.component(player, Score).add(rules["jump_score"], world.component(player, Health))
            counters.bump("jumps")
        else:
            world.component(player, Health).damage(rules["bump_damage"], world.time)
            counters.bump("bumps")
        world.delete_later(ball)
        replace_ball(game)

    def player_reaches_hoop(world, contact):
        player = contact.entity_a
        world.component(player, Score).add(rules["hoop_score"], world.component(player, Health))
        world.component(player, Counters).bump("hoops")
        body = world.body(player)
        body.position = tuple(rules["start"])
        body.velocity = (0.0, 0.0)
        world.columns.prev_pos[body.row] = body.position

    _swap_in(game, {(Player, Ball): player_meets_ball, (Player, Hoop): player_reaches_hoop})


def arena_per_pair(game) -> None:
    """Arena's rules as they were written before the bulk form."""
    rules = game.config.rules

    def take_gem(world, contact):
        ship, gem = contact.entity_a, contact.entity_b
        world.component(ship, Score).add(rules["gem_score"])
        world.component(ship, Counters).bump("gems")
        world.delete_later(gem)
        game.spawners.spawn_one(game.config.spawners["gems"])

    def rock_hits_ship(world, contact):
        world.component(contact.entity_a, Health).damage(rules["rock_damage"], world.time)

    _swap_in(game, {(Player, Gem): take_gem, (Player, Rock): rock_hits_ship})


def hop_right(world, step):
    return {"right"} | ({"hop"} if step % 50 < 25 else set())


@pytest.mark.parametrize("seed", [1, 2])
def test_ballworld_bulk_rules_play_exactly_like_the_one_pair_rules(seed):
    games = []
    for per_pair in (False, True):
        cfg = load_config(BALLWORLD)
        cfg.rules.update(grace=0.5, first_balls=12, first_balls_x=[8.0, 30.0])
        game = ConfiguredGame(cfg, seed=seed, input_source=ScriptedInput.autopilot(hop_right))
        if per_pair:
            ballworld_per_pair(game)
        game.run_steps(1500)
        games.append(game)
    bulk, pair = games
    counters = bulk.world.component(bulk.player, Counters)
    assert counters["jumps"] + counters["bumps"] > 3, "the script should meet balls"
    assert counters.values == pair.world.component(pair.player, Counters).values
    assert state_digest(bulk.world) == state_digest(pair.world)


def test_arena_bulk_rules_play_exactly_like_the_one_pair_rules():
    def drive(world, step):
        ship = world.first(Player)
        if step % 40 == 0 and ship is not None:  # every so often, put a gem (and, later, a rock) in the ship's way
            kind = Gem if step % 120 else Rock
            target = min((e for e, _ in world.query(kind)), default=None)
            if target is not None and not world.pending_delete(target):
                x, y = world.body(ship).position
                world.body(target).position = (x + 0.3, y)
        return {"up", "left"} if (step // 60) % 2 else {"up"}

    games = []
    for per_pair in (False, True):
        game = ConfiguredGame(ARENA, seed=5, input_source=ScriptedInput.autopilot(drive))
        if per_pair:
            arena_per_pair(game)
        game.run_steps(1500)
        games.append(game)
    bulk, pair = games
    assert bulk.world.component(bulk.player, Counters)["gems"] > 0, "the drive should pick up gems"
    assert bulk.world.component(bulk.player, Health).value < bulk.world.component(bulk.player, Health).maximum
    assert state_digest(bulk.world) == state_digest(pair.world)
