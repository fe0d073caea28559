"""The bulk functions of popecs.envs.spec: K worlds in one set of rows give each world's own answer."""
from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

import popecs.envs as envs
from popecs.envs import spec as S


def _settings(game="ballworld", **options):
    return envs.make(game, **options).settings


def _random_bodies(rng, k, n, prefabs):
    world = rng.integers(-1, k, n)  # some rows belong to no world
    return S.Bodies(pos=rng.uniform(-20, 20, (n, 2)), vel=rng.normal(0, 5, (n, 2)),
                    heading=rng.uniform(-3, 3, n), radius=rng.uniform(0.1, 1.5, n),
                    prefab=rng.integers(-1, prefabs, n).astype(np.int16), world=world)


def _players(rng, bodies, k):
    rows = np.full(k, -1, np.int64)
    for w in range(k):  # bounded by K (a handful of worlds in a test)
        mine = np.flatnonzero(bodies.world == w)
        if len(mine) and rng.random() < 0.85:  # now and then a world has no player
            rows[w] = rng.choice(mine)
    return rows


@given(seed=st.integers(0, 2**32 - 1), k=st.integers(1, 6), n=st.integers(0, 60), nearest=st.integers(0, 5),
       sight=st.sampled_from([np.inf, 8.0]), wrap=st.booleans())
def test_the_compiled_observation_equals_the_numpy_reference(seed, k, n, nearest, sight, wrap):
    rng = np.random.default_rng(seed)
    s = _settings("arena" if wrap else "ballworld").replace(nearest=nearest, sight=sight)
    bodies = _random_bodies(rng, k, n, s.prefab_count)
    rows = _players(rng, bodies, k)
    health = rng.random(k)
    got = S.observe(s, bodies, rows, health)
    assert got.shape == (k, s.size_of_observation) and got.dtype == np.float32
    assert np.array_equal(got, S.observe_reference(s, bodies, rows, health))
    kind = s.kind_table[bodies.prefab.astype(np.int64)]
    for a, b in zip(S.nearest_rows(s, bodies, kind, rows), S.nearest_rows_reference(s, bodies, kind, rows),
                    strict=True):
        assert np.array_equal(a, b)


def test_k_worlds_in_one_set_of_rows_observe_as_each_world_alone():
    rng = np.random.default_rng(7)
    s = _settings("arena")
    k = 5
    bodies = _random_bodies(rng, k, 80, s.prefab_count)
    rows = _players(rng, bodies, k)
    rows[2] = -1
    health = rng.random(k)
    together = S.observe(s, bodies, rows, health)
    for w in range(k):  # each world's rows on their own, as a one-world env has them
        mine = np.flatnonzero(bodies.world == w)
        alone = S.Bodies(bodies.pos[mine], bodies.vel[mine], bodies.heading[mine], bodies.radius[mine],
                         bodies.prefab[mine], np.zeros(len(mine), np.int64))
        player = np.array([np.flatnonzero(mine == rows[w])[0] if rows[w] >= 0 else -1])
        assert np.array_equal(together[w], S.observe(s, alone, player, health[w:w + 1])[0]), w
    assert not together[2].any()  # no player: zeros


def test_observation_layout_and_meaning():
    s = _settings("ballworld", nearest=2, position_scale=4.0, velocity_scale=2.0, clip=3.0)
    names = s.feature_names()
    assert len(names) == s.size_of_observation == 5 + 2 * (1 + 2 + 2 + 1 + 2)
    # the player (prefab 0) at the world's centre, a ball (prefab 1) 2 to the right, the hoop far away
    cx, cy = 50.0, 6.0
    bodies = S.Bodies(pos=np.array([[cx, cy], [cx + 2.0, cy + 1.0], [cx + 40.0, cy]]),
                      vel=np.array([[1.0, 0.0], [-3.0, 0.0], [0.0, 0.0]]), heading=np.zeros(3),
                      radius=np.array([0.4, 0.8, 0.9]), prefab=np.array([0, 1, 2], np.int16), world=np.zeros(3, int))
    obs = dict(zip(names, S.observe(s, bodies, np.array([0]), np.array([0.6]))[0], strict=True))
    assert obs["player.position.x"] == 0.0 and obs["player.position.y"] == 0.0
    assert obs["player.velocity.x"] == 0.5 and abs(obs["player.health"] - 0.6) < 1e-6
    assert obs["body0.present"] == 1.0 and obs["body0.offset.x"] == 0.5 and obs["body0.offset.y"] == 0.25
    assert obs["body0.velocity.x"] == -2.0 and obs["body0.radius"] == 0.2
    assert obs["body0.kind.ball"] == 1.0 and obs["body0.kind.hoop"] == 0.0
    assert obs["body1.kind.hoop"] == 1.0 and obs["body1.offset.x"] == 3.0  # 40 / 4 = 10, clipped to 3


def test_wrapping_worlds_measure_offsets_the_short_way_round():
    s = _settings("arena", nearest=1)  # 32 x 18, wrapping edges
    assert s.wrap == (True, True)
    bodies = S.Bodies(pos=np.array([[-15.0, 0.0], [15.0, 0.0]]), vel=np.zeros((2, 2)), heading=np.zeros(2),
                      radius=np.ones(2), prefab=np.array([0, 2], np.int16), world=np.zeros(2, int))
    rows, offsets = S.nearest_rows(s, bodies, s.kind_table[bodies.prefab.astype(int)], np.array([0]))
    assert rows[0, 0] == 1 and np.allclose(offsets[0, 0], [-2.0, 0.0])  # 2 to the left across the edge, not 30


def test_reward_episode_end_and_actions_in_bulk():
    s = _settings("ballworld", reward={"score": 1.0, "health": 1.0}, alive_reward=0.25, max_frames=10)
    before = np.array([[0, 5], [3, 2], [1, 1]], float)
    after = np.array([[2, 4], [3, 2], [1, 0]], float)
    over = np.array([False, False, True])
    assert np.array_equal(S.reward(s, before, after, over), [1.25, 0.25, -1.0])
    term, trunc = S.episode_end(s, over, np.array([10, 3, 10]))
    assert term.tolist() == [False, False, True] and trunc.tolist() == [True, False, False]
    masks = S.action_masks(s, np.arange(s.action_count))
    assert masks.shape == (8, 3) and len({tuple(m) for m in masks}) == 8 and not masks[0].any() and masks[7].all()
    for a in range(s.action_count):
        pressed = {name for name, on in zip(s.actions, masks[a], strict=True) if on}
        assert S.action_of(s, pressed | {"pause"}) == a  # keys it has no action for are dropped
    multi = s.replace(action_space="multibinary")
    assert np.array_equal(S.action_masks(multi, np.array([[1, 0, 1], [0, 1, 0]])), [[1, 0, 1], [0, 1, 0]])


def test_the_one_world_readers_match_the_game():
    env = envs.make("ballworld")
    env.reset(seed=3)
    for _ in range(40):
        env.step(env.action_for({"right"}))
    g = env.game
    assert S.player_rows_of(g)[0] == g.world.row_of(g.player)
    status = g.status()
    assert S.tracked_of(g, env.settings).tolist() == [[status["score"], status["health"]]]
    assert S.health_of(g)[0] == status["health"] / 5.0
    assert len(S.bodies_of(g).pos) == status["entities"]


def test_default_actions_come_from_the_players_listener_and_weapons():
    assert _settings("ballworld").actions == ("left", "right", "hop")  # a hopper: its first hop action
    assert _settings("arena").actions == ("left", "right", "up", "down")  # a scooter
    assert _settings("spacewar").actions[-1] == "fire"  # armed: its weapon's fire action
    assert _settings("ballworld", actions=["right", "hop"]).action_count == 4
