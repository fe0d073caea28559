"""popecs.envs.make_vec: a Gymnasium VectorEnv over a batch, world i = the single env with seed s + i."""
from __future__ import annotations

import numpy as np
from gymnasium.vector import AutoresetMode

import popecs.envs as E
from popecs.config.batch import world_digest


def test_vector_env_matches_single_envs_step_for_step() -> None:
    """Observations, rewards, terminations and world digests equal K single envs', autoresets included."""
    k = 3
    vec = E.make_vec("ballworld", num_envs=k, max_frames=150)
    assert vec.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    singles = [E.make("ballworld", max_frames=150) for _ in range(k)]
    obs, _ = vec.reset(seed=5)
    for i, env in enumerate(singles):
        assert np.array_equal(env.reset(seed=5 + i)[0], obs[i])
    assert vec.observation_space.shape == (k, *singles[0].observation_space.shape)
    rng = np.random.default_rng(1)
    done = [False] * k
    ends = 0
    for _ in range(320):
        actions = rng.integers(0, vec.single_action_space.n, k)
        obs, rewards, terminated, truncated, _ = vec.step(actions)
        for i, env in enumerate(singles):
            if done[i]:
                o, r, te, tr = env.reset()[0], 0.0, False, False
            else:
                o, r, te, tr, _ = env.step(int(actions[i]))
            done[i] = te or tr
            ends += done[i]
            assert np.array_equal(o, obs[i]) and r == rewards[i] and (te, tr) == (terminated[i], truncated[i])
    assert ends >= k  # every world ended an episode (truncated at 150 frames) and was reset
    assert [world_digest(vec.game, i) for i in range(k)] == [world_digest(e.game) for e in singles]


def test_compiled_observation_equals_the_bulk_numpy_one() -> None:
    """The batch's compiled observation is exactly spec.observe (and its numpy reference) over its columns."""
    from popecs.config.spawners import PREFAB_COLUMN
    from popecs.ecs.components import Health
    from popecs.ecs.worlds import WORLD
    from popecs.envs import spec as S

    vec = E.make_vec("ballworld", num_envs=16, frame_skip=1, player=["position", "velocity", "heading", "health"],
                     nearest=3)
    vec.reset(seed=3)
    rng = np.random.default_rng(2)
    seen = 0
    for t in range(600):
        vec.step(rng.integers(0, vec.single_action_space.n, 16))
        if t % 100 == 99:
            batch, cols = vec.game.batch, vec.game.world.columns
            rows = batch.player_rows_now()
            health = batch.player_values(Health, "value") / batch.player_values(Health, "maximum", 1.0)
            bodies = S.Bodies(cols.pos, cols.vel, cols.heading, cols.radius, cols.column(PREFAB_COLUMN),
                              cols.column(WORLD))
            want = S.observe(vec.settings, bodies, rows.astype(np.int64), health)
            assert np.array_equal(want, S.observe_reference(vec.settings, bodies, rows.astype(np.int64), health))
            assert np.array_equal(vec._observe_compiled(rows, health), want)
            seen += int(want[:, vec.settings.player_width].sum())  # worlds with a body in their first slot
    assert seen > 0


def test_registered_ids_make_batched_vector_envs() -> None:
    """gymnasium.make_vec on a registered id gives the batched env (the vector entry point)."""
    import gymnasium

    vec = gymnasium.make_vec("popecs/Ballworld-v0", num_envs=4, vectorization_mode="vector_entry_point")
    assert isinstance(vec, E.vector.PopVectorEnv)
    obs, _ = vec.reset(seed=1)
    assert obs.shape == (4, *vec.single_observation_space.shape) and vec.observation_space.contains(obs)
    obs, rewards, terminated, truncated, _ = vec.step(vec.action_space.sample())
    assert vec.observation_space.contains(obs) and rewards.shape == terminated.shape == truncated.shape == (4,)
