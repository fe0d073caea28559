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
    ('shape = "xscroller"', 'shape = "spiral"', "world.shape", "must be one of 'rect', 'xscroller', 'yscroller'"),
    ("hopper.md2", "nobody.md2", "prefabs.player.sprite.model", "no file 'models/nobody.md2' in package 'content'"),
    ("radius = 0.4", "radius = -0.4", "prefabs.player.radius", "must be a number > 0, got -0.4"),
    ("bounciness = 0.9\n", "bounciness = 1.9\n", "prefabs.ball.bounciness", "must be a number in [0, 1], got 1.9"),
    ('edge = "clamp"', 'edge = "sticky"', "prefabs.player.edge",
     "must be one of bounce, wrap, clamp, die, got 'sticky'"),
    ('forces = ["gravity"]', 'forces = ["antigravity"]', "prefabs.player.forces", "unknown force 'antigravity'"),
    ('layer = ["ball"]', 'layer = ["balls"]', "prefabs.ball.layer", "unknown collision layer 'balls'"),
    ("walk_speed = 6.0", "walk_sped = 6.0", "prefabs.player.listener", "has no setting 'walk_sped'"),
    ('prefab = "ball"', 'prefab = "bal"', "spawners.balls.prefab", "unknown prefab 'bal'"),
    ("jump_score = 1", "jump_score = 1.5", "rules.jump_score", "must be an integer, got 1.5"),
    ("rate = 0.5", "rate = -0.5", "spawners.balls.rate", "must be a finite number >= 0, got -0.5"),
    # key bindings: checked at load, headless too, with the known names
    ('pause = ["P"]', "pause = 5", "input.bindings.pause", "must list key names, got 5"),
    ('pause = ["P"]', 'paws = ["P"]', "input.bindings.paws", "unknown action 'paws'"),
    ('pause = ["P"]', 'pause = ["PP"]', "input.bindings.pause", "unknown key 'PP' (did you mean 'P'?)"),
    ('pause = ["P"]', 'gamepad = { hop = ["Z"] }', "input.bindings.gamepad.hop", "unknown gamepad button 'Z'"),
    # listener actions
    ("walk_speed = 6.0", 'walk_speed = 6.0, left_action = "lft"', "prefabs.player.listener.left_action",
     "unknown action 'lft' (did you mean 'left'?); known actions: left, right"),
    ("walk_speed = 6.0", 'walk_speed = 6.0, hop_actions = ["hop", "jmp"]', "prefabs.player.listener.hop_actions",
     "unknown action 'jmp'"),
    ("walk_speed = 6.0", "walk_speed = 6.0, right_action = 3", "prefabs.player.listener.right_action",
     "must be an action name, got 3"),
    # numbers: finite where infinity means nothing
    ("rate = 0.5", "rate = inf", "spawners.balls.rate", "must be a finite number >= 0, got inf"),
    ("value = 5, maximum", "value = inf, maximum", "prefabs.player.health.value", "must be a finite number >= 0"),
    ("safe_wait = 0.3", "safe_wait = inf", "prefabs.player.health.safe_wait", "must be a finite number >= 0"),
    ("radius = 0.4", "radius = 1e200", "prefabs.player.radius", "expected a finite mass > 0"),
    ("radius = 0.4", "radius = 1e-200", "prefabs.player.radius", "expected a finite mass > 0"),
    ("radius = [0.3, 0.8]", "radius = [0.3, 1e120]", "spawners.balls.radius", "expected a finite mass > 0"),
    # shapes and sizes of values
    ("position = [2.0, 0.4]\n", "position = [2.0, 0.4]\nvelocity = 3\n", "spawn[0].velocity",
     "must be a pair of numbers like [1.0, 2.0], got 3"),
    ("x = [12.0, 22.0]", "x = [22.0, 12.0]", "spawners.balls.x", "must be [min, max] with min <= max"),
    ("vy = [-1.0, 1.0]", "vy = [1.0, -1.0]", "spawners.balls.vy", "must be [min, max] with min <= max"),
    ("radius = [0.3, 0.8]", "radius = [0.8, 0.3]", "spawners.balls.radius", "0 < min <= max"),
    ("position = [97.0, 3.2]\n", "position = [97.0, 3.2]\ncount = -1\n", "spawn[1].count", "must be at least 0"),
    ("position = [97.0, 3.2]\n", "position = [97.0, 3.2]\ncount = 10000000\n", "spawn[1].count",
     "must be at most 1e+06"),
    ("start_count = 0", "start_count = 2000000", "spawners.balls.start_count", "must be at most 1e+06"),
    ("max_alive = 8", "max_alive = -1", "spawners.balls.max_alive", "must be at least 0"),
    ("window = [1280, 720]", "window = [0, 720]", "game.window", "must be at least 1"),
    ("step = 0.008333333333333333", "step = 1e-9", "game.step", "must be at least 0.0001"),
    ("step = 0.008333333333333333", "step = 10.0", "game.step", "must be at most 0.1"),
    ("zoom = 3.5", "zoom = 1e9", "camera.zoom", "must be at most 1000"),
    ("zoom = 3.5", "zoom = 1e-9", "camera.zoom", "must be at least 0.001"),
    ("value = 5, maximum", "value = 9, maximum", "prefabs.player.health.value", "must be <= maximum (5), got 9"),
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
                           str(path)], cwd=REPO, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "[world.height] must be a number > 0, got 0" in lines[0]


def test_infinity_still_means_forever_for_lifetime_and_max_speed(tmp_path):
    path = broken(tmp_path, "max_speed = 7.0", "max_speed = inf\nlifetime = inf")
    ball = load_config(path).prefabs["ball"]
    assert ball["max_speed"] == float("inf") and ball["lifetime"] == float("inf")


def test_hud_fields_must_be_status_names(tmp_path):
    from popecs.config.loader import check_hud_fields
    path = broken(tmp_path, 'fields = ["score", "health", "hoops"]', 'fields = ["score", "mana"]')
    cfg = load_config(path)
    game = ConfiguredGame(cfg)
    with pytest.raises(ConfigError) as info:
        check_hud_fields(cfg, game.status())
    message = str(info.value)
    assert str(path) in message and "[hud.fields] unknown field 'mana'" in message
    assert "available:" in message and "hoops" in message and "score" in message


def test_ballworld_hud_fields_are_all_available():
    from popecs.config.loader import check_hud_fields
    cfg = load_config(CONFIG)
    check_hud_fields(cfg, ConfiguredGame(cfg).status())  # no error


def test_checked_bindings_are_kept_on_the_config():
    from popecs.input import Bindings
    cfg = load_config(CONFIG)
    assert isinstance(cfg.key_bindings, Bindings)
    assert cfg.key_bindings.keys["hop"] == ("UP", "W", "SPACE")
    assert "left" in cfg.actions and "quit" in cfg.actions


def test_one_hop_action_as_a_string_is_one_action(tmp_path):
    from popecs.input import Hopper
    assert Hopper(hop_actions="hop").hop_actions == ("hop",)
    path = broken(tmp_path, "walk_speed = 6.0", 'walk_speed = 6.0, hop_actions = "hop"')
    game = ConfiguredGame(load_config(path))
    assert game.world.component(game.player, Hopper).hop_actions == ("hop",)


def test_hop_actions_must_be_names():
    from popecs.ecs.validate import ComponentValueError
    from popecs.input import Hopper
    with pytest.raises(ComponentValueError, match="hop_actions must be an action name or a list of them"):
        Hopper(hop_actions=5)


def test_load_config_overrides_are_applied_not_kept():
    import inspect
    assert list(inspect.signature(load_config).parameters) == ["path", "overrides"]  # popecs sweep's --set
    cfg = load_config(CONFIG, {"rules.grace": 1.0})
    assert cfg.rules["grace"] == 1.0 and not hasattr(cfg, "overrides")


def test_a_game_can_declare_its_own_actions(tmp_path):
    path = broken(tmp_path, "[input.bindings]",
                  '[input]\nactions = ["dash"]\n\n[input.bindings]\ndash = ["LEFT_SHIFT"]')
    cfg = load_config(path)
    assert "dash" in cfg.actions and "dash" in cfg.key_bindings.actions
    bad = broken(tmp_path / "b", "[input.bindings]", '[input.bindings]\ndash = ["LEFT_SHIFT"]')
    with pytest.raises(ConfigError, match=r"\[input.bindings.dash\]"):
        load_config(bad)
