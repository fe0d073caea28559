"""Same seed and actions, same run; an env action is exactly those keys held; a recording replays to the digest."""
from __future__ import annotations

import numpy as np

import popecs.envs as envs
from popecs.config.game import ConfiguredGame
from popecs.ecs.persist import state_digest
from popecs.input.recording import ReplaySource
from popecs.input.sources import ScriptedInput


def _play(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    observations, rewards = [obs], []
    for a in actions:
        obs, r, terminated, truncated, _ = env.step(a)
        observations.append(obs)
        rewards.append(r)
        if terminated or truncated:
            break
    return env.state_digest(), np.array(observations), np.array(rewards)


def test_reset_with_a_seed_reproduces_the_run_exactly():
    env = envs.make("ballworld")
    actions = np.random.default_rng(3).integers(0, env.action_space.n, 60)
    first = _play(env, 11, actions)
    _play(env, 12, actions)  # something else in between
    again = _play(env, 11, actions)
    assert first[0] == again[0]
    assert np.array_equal(first[1], again[1]) and np.array_equal(first[2], again[2])
    other = _play(env, 12, actions)
    assert other[0] != first[0]  # the seed matters
    fresh = envs.make("ballworld")
    assert _play(fresh, 11, actions)[0] == first[0]  # and a new env agrees


def _seeds_after(env, first):
    env.reset(seed=first)
    seeds = []
    for _ in range(3):
        env.reset()
        seeds.append(env.seed_of_run)
    return seeds


def test_reset_without_a_seed_follows_the_first_seed():
    seeds = _seeds_after(envs.make("arena"), 5)
    assert seeds == _seeds_after(envs.make("arena"), 5)
    assert len(set(seeds)) == 3 and seeds != _seeds_after(envs.make("arena"), 6)


def test_a_recording_of_the_envs_input_replays_to_the_same_digest(tmp_path):
    env = envs.make("ballworld", record=True, frame_skip=3)
    actions = np.random.default_rng(0).integers(0, env.action_space.n, 100)
    digest, _, _ = _play(env, 21, actions)
    path = env.recorder.save(tmp_path / "env.json")
    game = ConfiguredGame(env.config, seed=21)
    replay = ReplaySource.load(path, game="ballworld", dt=game.dt, seed=21)
    assert replay.steps == env.game.world.step_count == 300
    game.input.source = replay
    game.run_steps(replay.steps)
    assert state_digest(game.world) == digest


def test_an_env_action_is_those_keys_held_for_frame_skip_steps():
    """The same keys scripted as held key events give the same state digest as the env's actions."""
    env = envs.make("arena", frame_skip=5)
    presses = [{"up"}, {"up", "left"}, {"left"}, set(), {"down", "right"}, {"up"}] * 6
    env.reset(seed=4)
    for keys in presses:
        env.step(env.action_for(keys))
    events = [(i * 5, key, 5) for i, keys in enumerate(presses) for key in sorted(keys)]
    game = ConfiguredGame(env.config, seed=4)
    game.input.source = ScriptedInput.steps(events)
    game.run_steps(5 * len(presses))
    assert state_digest(game.world) == env.state_digest()


def test_multibinary_actions_press_the_same_keys_as_discrete_ones():
    discrete = envs.make("ballworld")
    multi = envs.make("ballworld", action_space="multibinary")
    assert multi.action_space.n == len(multi.settings.actions) == 3
    keys = [{"right"}, {"right", "hop"}, {"hop"}, set(), {"left"}] * 8
    discrete.reset(seed=9)
    multi.reset(seed=9)
    for k in keys:
        discrete.step(discrete.action_for(k))
        multi.step(multi.action_for(k))
    assert discrete.state_digest() == multi.state_digest()


def test_reward_is_score_gained_minus_health_lost_and_the_game_over_terminates():
    env = envs.make("ballworld", max_frames=5000)
    env.reset(seed=1)
    total, info, terminated = 0.0, {}, False
    start = env.game.status()
    while not terminated:  # standing still: bumped until the game is over (bounded: health 5, balls keep coming)
        _, r, terminated, truncated, info = env.step(0)
        total += r
        assert not truncated
    end = env.game.status()
    assert end["game_over"] and end["health"] == 0
    assert total == (end["score"] - start["score"]) - (start["health"] - end["health"])
    assert info["health"] == 0.0 and info["score"] == end["score"]


def test_truncated_at_max_frames_and_the_weights_come_from_the_table():
    env = envs.make("ballworld", max_frames=7, reward={"score": 2.0}, alive_reward=0.5)
    env.reset(seed=2)
    results = [env.step(env.action_for({"right"})) for _ in range(7)]
    assert [r[3] for r in results] == [False] * 6 + [True]
    assert not any(r[2] for r in results)
    assert all(r[1] == 0.5 for r in results)  # no points yet (grace period): just the alive reward
