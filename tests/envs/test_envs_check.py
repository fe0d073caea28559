"""The environments pass Gymnasium's own checker, are registered for the gallery, and render headless frames."""
from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import popecs.envs as envs
from popecs.config.errors import ConfigError
from popecs.gallery import discover


@pytest.mark.parametrize("game,options", [("ballworld", {}), ("arena", {}),
                                          ("arena", {"action_space": "multibinary", "nearest": 3})])
def test_check_env_passes_without_warnings(game, options):
    env = envs.make(game, max_frames=50, **options)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a checker warning is a failure here
        check_env(env, skip_render_check=True)
    env.close()


@pytest.mark.gl
def test_rgb_array_frames_come_from_the_headless_renderer_and_pass_the_render_check():
    env = gymnasium.make("popecs/Ballworld-v0", render_mode="rgb_array", render_size=[160, 90], max_frames=20).unwrapped
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env)  # includes the render checks
    env.reset(seed=2)
    frame = env.render()
    assert frame.shape == (90, 160, 3) and frame.dtype == np.uint8
    sky = np.median(frame[:30].reshape(-1, 3), axis=0)  # most of the top third (the HUD text and clouds aside)
    assert sky[2] > sky[0] + 50 and sky[2] > 150  # Ballworld's light-blue sky, not a black or empty frame
    ground = np.median(frame[-1].reshape(-1, 3), axis=0)
    assert ground[1] > ground[0] + 30 and ground[1] > ground[2] + 30  # the green ground strip along the bottom
    assert envs.make("ballworld").render() is None  # no render_mode: no frames
    other = envs.make("arena", render_mode="rgb_array", render_size=[160, 90])
    other.reset(seed=0)
    other.render()
    other.close()  # another env's GL context came and went: this env's frames are still its own
    assert np.array_equal(env.render(), frame)
    env.close()


@pytest.mark.gl
def test_pixel_observations_are_pictures_of_the_configured_size():
    env = envs.make("ballworld", observation="pixels", pixels=[48, 32], max_frames=5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)
    obs, _ = env.reset(seed=1)
    assert env.observation_space.shape == (32, 48, 3) and obs.shape == (32, 48, 3)
    assert env.observation_space.contains(obs)
    assert obs.std() > 5  # sky, hills, ground: a real picture
    obs2, *_ = env.step(env.action_for({"right"}))
    assert obs2.shape == obs.shape
    env.close()


def test_every_gallery_game_is_registered_and_gymnasium_make_builds_it():
    names = [g.name for g in discover() if g.config is not None]
    assert {"ballworld", "arena"} <= set(names)
    for name in names:
        assert envs.env_id(name) in gymnasium.registry
    assert envs.env_id("ballworld") == "popecs/Ballworld-v0"
    env = gymnasium.make("popecs/Ballworld-v0", max_frames=10)
    assert env.unwrapped.config.game["name"] == "ballworld"
    assert env.unwrapped.settings.max_frames == 10
    env.close()
    other = gymnasium.make("popecs.envs:popecs/Arena-v0")  # the one-call form imports popecs.envs itself
    assert other.unwrapped.config.game["name"] == "arena"
    other.close()


def test_every_gallery_game_makes_an_env_or_says_why_not():
    """Every game but a mouse-only one (Air Hockey: a cursor listener) is an env whose steps stay in its spaces."""
    for info in discover():
        if info.config is None:
            continue
        try:
            env = envs.make(info.name, max_frames=3)
        except ConfigError as exc:
            assert info.name == "airhockey", f"{info.name}: {exc}"
            assert "env.actions" in str(exc) and "cursor" in str(exc)
            continue
        obs, _ = env.reset(seed=0)
        assert env.observation_space.contains(obs), info.name
        for _ in range(3):
            obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            assert env.observation_space.contains(obs) and np.isfinite(reward), info.name
        assert truncated or terminated, info.name  # max_frames = 3
        env.close()


def test_a_world_toml_path_and_an_unknown_name():
    from games.arena import CONFIG
    env = envs.make(CONFIG)
    assert env.config.game["name"] == "arena"
    from popecs.gallery import UnknownGame
    with pytest.raises(UnknownGame, match="ballworld"):
        envs.make("balworld")
