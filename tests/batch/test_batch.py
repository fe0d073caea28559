"""Batched stepping (issue 16): K worlds in one set of columns step exactly as K single games."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.config.batch import BatchGame, world_digest
from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.ecs.worlds import WORLD
from popecs.input.state import InputSample

BALLWORLD = "games/ballworld/world.toml"
ACTIONS = ("left", "right", "hop")


class _Scripted:
    """Plays one world's column of a (steps, K, 3) action table into a single game, from step ``start``."""

    def __init__(self, table: np.ndarray, k: int, start: int = 0) -> None:
        self.table, self.k, self.t = table, k, start

    def sample(self, world: object) -> InputSample:
        row = self.table[self.t, self.k]
        self.t += 1
        return InputSample.of([a for a, on in zip(ACTIONS, row, strict=True) if on])


def _single(table: np.ndarray, k: int, seed: int, start: int = 0) -> ConfiguredGame:
    game = ConfiguredGame(BALLWORLD, seed=seed)
    game.input.source = _Scripted(table, k, start)
    return game


def test_batch_world_digest_equals_single_game_through_game_over_and_reset() -> None:
    """World k of a batch (seed s, actions a) has the single game's world digest, also after a game over + reset."""
    k_worlds, steps = 3, 3600
    table = np.random.default_rng(7).random((steps, k_worlds, 3)) < np.array([0.1, 0.3, 0.3])
    batch = BatchGame(BALLWORLD, k_worlds, seed=10)
    singles = [_single(table, k, 10 + k) for k in range(k_worlds)]
    assert [world_digest(batch, k) for k in range(k_worlds)] == [world_digest(g) for g in singles]
    resets = 0
    for t in range(steps):
        batch.actions.held[:, :3] = table[t]  # type: ignore[union-attr]
        over = batch.game_overs
        batch.step()
        for k, game in enumerate(singles):
            if not over[k]:
                game.step()
        if over.any():  # the step after a game over resets the world (next-step autoreset)
            worlds = np.flatnonzero(over)
            batch.reset_worlds(worlds)
            for k in worlds.tolist():
                singles[k] = _single(table, k, int(batch.batch.seeds[k]), t + 1)  # type: ignore[union-attr]
            resets += len(worlds)
        if t % 600 == 599:
            assert [world_digest(batch, k) for k in range(k_worlds)] == [world_digest(g) for g in singles], t
    assert resets >= 1  # the run went through a game over and a reset
    assert sum(g.status()["score"] for g in singles) > 0  # balls were met (the rules ran)
    assert len({world_digest(batch, k) for k in range(k_worlds)}) == k_worlds  # the worlds differ


def test_world_digest_of_a_single_game_is_stable_and_sensitive() -> None:
    """The world digest of one game: the same for the same seed, different for another seed."""
    a, b, c = (ConfiguredGame(BALLWORLD, seed=s) for s in (3, 3, 4))
    for g in (a, b, c):
        g.run_steps(30)
    assert world_digest(a) == world_digest(b) != world_digest(c)


def test_bodies_of_different_worlds_never_meet() -> None:
    """Every contact of a batch is between bodies of one world, though the worlds overlap in space."""
    batch = BatchGame(BALLWORLD, 4, seed=1)
    batch.actions.held[:, 1] = True  # type: ignore[union-attr]  # everyone walks right into the balls
    found = batch.collisions._contacts
    met = []

    def contacts(*args: object) -> object:  # the contacts as the collision step sees them (rows before the flush)
        out = found(*args)  # type: ignore[arg-type]
        w = batch.world.columns.column(WORLD)
        met.append(w[out[0].i] == w[out[0].j])
        return out

    batch.collisions._contacts = contacts  # type: ignore[method-assign]
    batch.run_steps(900)
    together = np.concatenate(met)
    assert len(together) > 0 and together.all()


def test_rules_that_are_not_batch_ready_are_refused() -> None:
    """A game whose rules keep one world's state cannot be batched: a ConfigError says what is missing."""
    with pytest.raises(ConfigError, match="not batch-ready"):
        BatchGame("games/spacewar/world.toml", 2)


def test_batch_of_one_is_the_single_game() -> None:
    """K = 1: the batch's only world digests as the single game does after the same steps."""
    table = np.zeros((300, 1, 3), dtype=bool)
    table[::7, 0, 2] = True
    batch = BatchGame(load_config(BALLWORLD), 1, seed=2)
    single = _single(table, 0, 2)
    for t in range(300):
        batch.actions.held[:, :3] = table[t]  # type: ignore[union-attr]
        batch.step()
        single.step()
    assert world_digest(batch, 0) == world_digest(single)


def test_arena_is_refused_with_every_piece_named() -> None:
    """Arena is not batch-ready yet: the error names its rules, its scooter, its wrapping edges and solid rocks."""
    with pytest.raises(ConfigError) as err:
        BatchGame("games/arena/world.toml", 2)
    text = str(err.value)
    for piece in ("game.rules", "'scooter' listener", "prefabs.ship.edge", "prefabs.rock.solid"):
        assert piece in text
