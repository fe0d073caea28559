"""The [env] table: its keys take, and a bad value stops at load (or at make()) naming the file and the key."""
from __future__ import annotations

from pathlib import Path

import pytest

import popecs.envs as envs
from games.ballworld import CONFIG
from popecs.config.errors import ConfigError
from popecs.config.loader import load_config

REPO = Path(__file__).resolve().parents[2]


def with_env(tmp_path, table: str) -> Path:
    """A copy of Ballworld's configuration with an [env] table appended (model paths still resolve)."""
    folder = tmp_path / "games" / "ballworld"
    folder.mkdir(parents=True)
    (tmp_path / "content").symlink_to(REPO / "content")
    path = folder / "world.toml"
    path.write_text(CONFIG.read_text() + "\n[env]\n" + table + "\n")
    return path


def test_the_table_of_a_configuration_shapes_the_env(tmp_path):
    path = with_env(tmp_path, 'nearest = 3\nframe_skip = 2\nplayer = ["position"]\nbodies = ["offset"]\n'
                              'kinds = ["ball"]\nactions = ["right", "hop"]\nreward = { jumps = 1.0 }\n'
                              'max_frames = 9')
    env = envs.make(path)
    s = env.settings
    assert (s.nearest, s.frame_skip, s.max_frames) == (3, 2, 9)
    assert env.observation_space.shape == (2 + 3 * 3,)
    assert env.action_space.n == 4 and s.actions == ("right", "hop")
    assert s.kinds == ("ball",) and s.reward_fields == ("jumps",)
    env.reset(seed=0)
    env.step(0)
    assert env.game.world.step_count == 2
    assert envs.make(path, frame_skip=5).settings.frame_skip == 5  # make()'s options win over the table


@pytest.mark.parametrize("table,key,expected", [
    ("nearst = 3", "env.nearst", "unknown key; expected one of: action_space, actions, alive_reward"),
    ('observation = "sound"', "env.observation", "must be one of 'bodies', 'pixels', got 'sound'"),
    ("nearest = -1", "env.nearest", "must be at least 0, got -1"),
    ("frame_skip = 0", "env.frame_skip", "must be at least 1, got 0"),
    ('player = ["position", "mood"]', "env.player",
     "unknown feature 'mood'; expected any of: position, velocity, heading, health"),
    ('kinds = ["bal"]', "env.kinds", "unknown prefab 'bal' (did you mean 'ball'?); known: player, ball, hoop"),
    ('kinds = ["ball", "ball"]', "env.kinds", "names a prefab twice"),
    ('actions = ["jump"]', "env.actions", "unknown action 'jump'"),
    ('actions = ["left", "right", "up", "down", "hop", "fire", "pause", "restart", "mute", "quit", "zoom_in"]',
     "env.actions", "11 actions make 2**11 discrete actions; expected at most 10 (or action_space"),
    ('reward = { score = "lots" }', "env.reward.score", "must be a finite number (the weight of the 'score'"),
    ("pixels = [84.5, 84]", "env.pixels", "must be whole pixels [width, height], got [84.5, 84]"),
    ("sight = -2.0", "env.sight", "must be a number >= 0 (or inf), got -2.0"),
])
def test_a_bad_value_is_a_config_error_naming_the_key(tmp_path, table, key, expected):
    path = with_env(tmp_path, table)
    with pytest.raises(ConfigError) as info:
        load_config(path)
    assert info.value.key == key and info.value.file == str(path)
    assert expected in str(info.value), str(info.value)


def test_options_of_make_are_checked_like_the_table():
    with pytest.raises(ConfigError, match=r"\[env \(with make\(\)'s options\)\.nearest\] must be at least 0"):
        envs.make("ballworld", nearest=-1)
    with pytest.raises(ConfigError, match=r"\[env \(with make\(\)'s options\)\.frame_skp\] unknown key"):
        envs.make("ballworld", frame_skp=2)


def test_a_reward_field_the_game_does_not_report_is_refused_when_the_env_is_made():
    with pytest.raises(ConfigError, match=r"\[env.reward.jumpz\] is not a number of this game's status .*jumps"):
        envs.make("ballworld", reward={"jumpz": 1.0})


def test_a_game_whose_player_reads_no_keys_asks_for_actions():
    with pytest.raises(ConfigError, match=r"\[env.actions\] the player's listener reads no actions"):
        envs.make("airhockey")  # a cursor: the mouse moves it
