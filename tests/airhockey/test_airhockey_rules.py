"""Airhockey's rules as scenarios: goals score for the right side, halves, hard hits, the robot, first to 7."""
import numpy as np

from popecs.config.game import ConfiguredGame
from popecs.input import InputSample, ScriptedInput, mouse_axes

from games.airhockey import CONFIG
from games.airhockey.autopilot import autopilot
from games.airhockey.rules import Puck, Robot, Score, goals_scored

DT = 1.0 / 120.0


def game_with(fn=None):
    return ConfiguredGame(CONFIG, input_source=ScriptedInput.autopilot(fn or (lambda w, s: InputSample.of(()))))


def puck_row(game):
    return int(game.world.rows_with(Puck)[0])


def place(game, row, pos, vel=(0.0, 0.0)):
    cols = game.world.columns
    cols.pos[row] = pos
    cols.prev_pos[row] = pos
    cols.vel[row] = vel


def scores(game):
    st = game.status()
    return st["score"], st["robot_score"]


def test_a_goal_scores_for_the_right_side():
    game = game_with()
    robot = game.world.row_of(game.world.first(Robot))
    place(game, robot, (9.0, 5.0))                           # out of the way
    place(game, puck_row(game), (10.5, 0.0), (20.0, 0.0))    # into the robot's goal
    game.run_steps(30)
    assert scores(game) == (1, 0)
    x = game.world.columns.pos[puck_row(game), 0]
    assert x == game.config.rules["faceoff_x"]               # faced off on the robot's (conceding) side
    me = game.world.row_of(game.player)
    place(game, me, (-9.0, 5.0))
    place(game, puck_row(game), (-10.5, 0.5), (-20.0, 0.0))  # into your goal
    game.run_steps(30)
    assert scores(game) == (1, 1)


def test_a_puck_off_the_mouth_bounces_off_the_end_wall():
    game = game_with()
    place(game, game.world.row_of(game.world.first(Robot)), (9.0, -5.0))
    place(game, puck_row(game), (10.5, 3.5), (20.0, 0.0))    # at the wall beside the mouth
    game.run_steps(30)
    assert scores(game) == (0, 0)
    assert game.world.columns.vel[puck_row(game), 0] < 0
    assert goals_scored(np.array([[12.2, 1.9], [12.2, 2.1], [11.9, 0.0]]), np.array([[-12.0, 0.0], [12.0, 0.0]]),
                        12.0, 2.0).tolist() == [1, -1, -1]


def test_strikers_never_cross_the_centre_line():
    far = lambda w, s: InputSample.of((), mouse_axes(8.0, 3.0 * np.sin(s / 20)))  # noqa: E731 - mouse deep in the robot's half
    game = game_with(far)
    cols, world = game.world.columns, game.world
    me, robot = world.row_of(game.player), world.row_of(world.first(Robot))
    r = cols.radius[me]
    for _ in range(400):
        game.run_steps(1)
        assert cols.pos[me, 0] <= -r + 1e-9
        assert cols.pos[robot, 0] >= cols.radius[robot] - 1e-9
    assert cols.pos[me, 0] == -r                              # it went as far as the line lets it


def _hit_speed(hand_speed):
    """The puck's speed just after the striker, moving at ``hand_speed`` (the mouse ahead of it), first hits it."""
    game = game_with()
    world, cols = game.world, game.world.columns
    place(game, world.row_of(world.first(Robot)), (9.0, 5.0))
    place(game, world.row_of(game.player), (-8.0, 0.0))
    place(game, puck_row(game), (-5.0, 0.0))
    start = world.step_count
    game.input.source.fn = lambda w, s: InputSample.of((), mouse_axes(-8.0 + hand_speed * DT * (s + 1 - start), 0.0))
    for _ in range(2000):
        game.run_steps(1)
        if game.status().get("hits", 0):
            break
    game.run_steps(2)
    return float(np.hypot(*cols.vel[puck_row(game)]))


def test_a_faster_striker_hits_the_puck_harder():
    slow, fast = _hit_speed(4.0), _hit_speed(14.0)
    assert 4.0 < slow < 12.0 and fast > 3.0 * slow   # the heavy striker's speed carries into the puck (about 1.7x)


def test_the_robot_goes_for_the_puck():
    game = game_with()
    world, cols = game.world, game.world.columns
    robot = world.row_of(world.first(Robot))
    place(game, robot, (10.0, 4.0))
    place(game, puck_row(game), (4.0, -2.0))                 # at rest on the robot's half, the robot behind it
    game.run_steps(120)
    assert game.status()["robot_hits"] >= 1
    assert cols.vel[puck_row(game), 0] < 0 or scores(game) == (0, 1)   # knocked toward your goal


def test_first_to_7_ends_the_game_and_restart_resets_the_score():
    game = game_with()
    world = game.world
    place(game, world.row_of(world.first(Robot)), (9.0, 5.0))
    world.component(game.player, Score).value = 6
    place(game, puck_row(game), (10.5, 0.0), (20.0, 0.0))
    game.run_steps(30)
    assert scores(game) == (7, 0) and game.game_over and "You win" in game.message
    game.input.source.fn = lambda w, s: InputSample.of({"restart"})
    game.run_steps(2)
    assert not game.game_over and scores(game) == (0, 0) and game.restarts == 1


def test_autopilot_scores_and_repeats():
    runs = []
    for _ in range(2):
        game = ConfiguredGame(CONFIG, seed=1, input_source=ScriptedInput.autopilot(autopilot))
        game.run_steps(2400)
        runs.append(game.summary())
    assert runs[0]["score"] > 0 and runs[0]["hits"] > 0
    assert runs[0]["state_digest"] == runs[1]["state_digest"]


def test_a_saved_game_with_composite_sprites_loads_and_steps_alike(tmp_path):
    from popecs.render.sprite_book import Part
    from popecs.render.components import Sprite

    game = ConfiguredGame(CONFIG, seed=1, input_source=ScriptedInput.autopilot(autopilot))
    game.run_steps(200)
    path = tmp_path / "game.save"
    game.save(path)
    other = ConfiguredGame(CONFIG, seed=1, input_source=ScriptedInput.autopilot(autopilot))
    other.load(path)
    assert other.summary()["state_digest"] == game.summary()["state_digest"]
    sprite = other.world.component(other.player, Sprite)
    assert sprite.kind == "composite" and all(isinstance(p, Part) for p in sprite.parts) and len(sprite.parts) == 3
    game.run_steps(200)
    other.run_steps(200)
    assert other.summary()["state_digest"] == game.summary()["state_digest"]


def test_bad_goal_scorers_are_refused_with_the_key(tmp_path):
    import pytest

    from popecs.config.errors import ConfigError

    text = CONFIG.read_text().replace('goal_scorers = { goal_left = "robot"', 'goal_scorers = { goal_left = "robto"')
    bad = tmp_path / "world.toml"
    bad.write_text(text)
    with pytest.raises(ConfigError, match=r"rules\.goal_scorers\.goal_left.*'robto'.*not a prefab"):
        ConfiguredGame(bad)
    text = CONFIG.read_text().replace("end_wall_x = 12.0", "end_wall_x = 14.0")
    bad.write_text(text)
    with pytest.raises(ConfigError, match=r"rules\.end_wall_x.*inside the world"):
        ConfiguredGame(bad)
