"""A broken configuration stops at start-up with one message naming the file, the key and what was expected."""
import subprocess
import sys
from pathlib import Path

import pytest

from games.ballworld import CONFIG
from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config

REPO = Path(__file__).resolve().parents[2]
TEXT = CONFIG.read_text()


def broken(tmp_path, old, new, count=1):
    """A copy of Ballworld's configuration with one change, laid out so its model paths still resolve."""
    assert old in TEXT, old
    folder = tmp_path / "games" / "ballworld"
    folder.mkdir(parents=True)
    (tmp_path / "content").symlink_to(REPO / "content")
    path = folder / "world.toml"
    path.write_text(TEXT.replace(old, new, count))
    return path


@pytest.mark.parametrize("old,new,key,expected", [
    ("width = 100.0", "width = [100", "", "TOML syntax error"),
    ("width = 100.0", "widht = 100.0", "world.widht", "unknown key; expected one of: height, origin, shape, width"),
    ("width = 100.0", 'width = "wide"', "world.width", "must be a number > 0, got 'wide'"),
    ("height = 12.0", "height = -12.0", "world.height", "must be a number > 0, got -12.0"),
    ('shape = "xscroller"', 'shape = "spiral"', "world.shape", "must be one of rect, xscroller, yscroller"),
    ("hopper.md2", "nobody.md2", "prefabs.player.sprite.model", "file not found"),
    ("radius = 0.4", "radius = -0.4", "prefabs.player.radius", "must be a number > 0, got -0.4"),
    ("bounciness = 0.9\n", "bounciness = 1.9\n", "prefabs.ball.bounciness", "must be a number in [0, 1], got 1.9"),
    ('edge = "clamp"', 'edge = "sticky"', "prefabs.player.edge", "must be one of bounce, wrap, clamp, die, got 'sticky'"),
    ('forces = ["gravity"]', 'forces = ["antigravity"]', "prefabs.player.forces", "unknown force 'antigravity'"),
    ('layer = ["ball"]', 'layer = ["balls"]', "prefabs.ball.layer", "unknown collision layer 'balls'"),
    ("walk_speed = 6.0", "walk_sped = 6.0", "prefabs.player.listener", "has no setting 'walk_sped'"),
    ('prefab = "ball"', 'prefab = "bal"', "spawners.balls.prefab", "unknown prefab 'bal'"),
    ("jump_score = 1", "jump_score = 1.5", "rules.jump_score", "must be an integer, got 1.5"),
    ("rate = 0.8", "rate = -0.8", "spawners.balls.rate", "must be a number >= 0, got -0.8"),
])
def test_broken_configuration_names_file_key_and_expectation(tmp_path, old, new, key, expected):
    path = broken(tmp_path, old, new)
    with pytest.raises(ConfigError) as info:
        ConfiguredGame(load_config(path))
    message = str(info.value)
    assert str(path) in message
    assert f"[{key}]" in message if key else True
    assert expected in message


def test_missing_file():
    with pytest.raises(ConfigError, match="configuration file not found"):
        load_config(REPO / "nope.toml")


def test_command_line_stops_with_one_message_and_starts_nothing(tmp_path):
    path = broken(tmp_path, "height = 12.0", "height = 0")
    proc = subprocess.run([sys.executable, "-m", "games.ballworld", "--headless", "--frames", "5", "--config",
                           str(path)], cwd=REPO, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "[world.height] must be a number > 0, got 0" in lines[0]
