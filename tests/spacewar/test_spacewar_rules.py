"""Spacewar's rules as explicit scenarios: splitting, the smallest dying, waves, touch damage (with safe-wait),
homing missiles, the ship's own shots, game over and restart, the click that aims."""
from __future__ import annotations

import numpy as np
import pytest

from games.spacewar import CONFIG, rules
from popecs.config.errors import ConfigError
from popecs.config.loader import load_config
from popecs.config.game import ConfiguredGame
from popecs.ecs.components import Health, Score
from popecs.input import mouse_axes
from popecs.input.state import InputSample

from tests.spacewar.spacewar_helpers import RIGHT, bare_game, place, radii, ship

BIG = 0.9            # world.toml: prefabs.asteroid.radius
FACTOR = 0.65        # rules.split_factor
MIN_R = 0.35         # rules.min_radius


def run_until(game, done, limit=600):
    """Step until ``done()`` (at most ``limit`` steps: a bound on work, not time); the steps run."""
    for n in range(limit):
        if done():
            return n
        game.step()
    raise AssertionError(f"not done after {limit} steps")


def test_a_shot_asteroid_splits_into_two_smaller_ones():
    game = bare_game([(0, "fire", 1)])          # one shot, along the heading
    ship(game, (-4.0, 0.0), RIGHT)
    place(game, "asteroid", (-1.5, 0.0))
    run_until(game, lambda: len(radii(game)) != 1)
    game.step()                                 # the pieces appear at the step's flush
    assert radii(game) == pytest.approx([BIG * FACTOR] * 2)
    status = game.status()
    assert status["score"] == 1 and status["asteroids_shot"] == 1 and status["splits"] == 1
    rows = game.prefab_rows("asteroid")
    cols = game.world.columns
    assert np.all(cols.mass[rows] == pytest.approx((BIG * FACTOR) ** 3))   # mass = density * r**3
    gap = np.hypot(*(cols.pos[rows[0]] - cols.pos[rows[1]])) - 2 * BIG * FACTOR
    assert gap > -0.05                          # side by side, not inside each other
    speed = cols.vel[rows]
    assert np.dot(speed[0] - speed[1], cols.pos[rows[0]] - cols.pos[rows[1]]) > 0   # flying apart


def test_the_smallest_asteroid_just_dies_and_scores_most():
    small = BIG * FACTOR * FACTOR               # 0.38: its pieces would be 0.25 < min_radius
    assert small * FACTOR < MIN_R <= small
    game = bare_game([(0, "fire", 1)])
    ship(game, (-4.0, 0.0), RIGHT)
    place(game, "asteroid", (-2.0, 0.0), radius=small, mass=small ** 3)
    place(game, "asteroid", (5.0, 3.5))          # another, so no new wave comes
    run_until(game, lambda: len(radii(game)) == 1)
    game.step()
    assert radii(game) == [BIG]
    assert game.status()["score"] == 3          # asteroid_score[2]: a second-generation piece
    assert game.status()["splits"] == 0


def test_a_new_wave_comes_when_all_are_gone_and_it_is_bigger():
    game = ConfiguredGame(CONFIG)
    assert game.status()["wave"] == 1 and len(radii(game)) == rules.wave_size(game.config.rules, 1) == 4
    player = np.array(game.world.body(game.player).position)
    world = game.world
    world.delete_many_later([int(e) for e in world.columns.entity[game.prefab_rows("asteroid")]])
    game.step()                                 # the rules see none left: wave 2 comes at the flush
    game.step()
    assert game.status()["wave"] == 2 and game.status()["waves_cleared"] == 1
    assert game.events.totals["wave"] == 1      # the wave event (its sound: the fanfare)
    assert len(radii(game)) == 5 and radii(game) == pytest.approx([BIG] * 5)
    cols = game.world.columns
    size = np.array([16.0, 9.0])
    off = rules.wrapped(cols.pos[game.prefab_rows("asteroid")] - player, size)
    assert np.hypot(off[:, 0], off[:, 1]).min() >= game.config.rules["spawn_clearance"] - 0.5  # moved a step
    assert [rules.wave_size(game.config.rules, w) for w in (1, 2, 3, 9, 10, 30)] == [4, 5, 6, 12, 12, 12]
    assert [rules.ufo_limit(game.config.rules, w) for w in (1, 2, 3, 4, 6, 20)] == [0, 1, 1, 2, 3, 3]
    assert game.spawners.tuning("ufos")["rate"] == 1.0      # UFOs from wave 2 on


def test_an_asteroid_touch_costs_one_health_with_the_safe_wait():
    game = bare_game()
    player = ship(game, (0.0, 0.0), RIGHT)
    place(game, "asteroid", (1.2, 0.0), velocity=(-1.4, 0.0))
    health = game.world.component(player, Health)
    run_until(game, lambda: health.value < 10)
    assert health.value == 9
    # a second asteroid meets the ship within the 0.3 s safe-wait: no more damage
    place(game, "asteroid", (0.0, 1.25), velocity=(0.0, -1.4))
    game.run_steps(20)                          # 1/6 s: inside the safe-wait
    assert health.value == 9
    game.world.component(player, Health).last_hit = -10.0  # the safe-wait over, a fresh touch hurts again
    place(game, "asteroid", (0.0, -1.25), velocity=(0.0, 1.4))
    run_until(game, lambda: health.value < 9, limit=240)
    assert health.value == 8


def test_ufo_missiles_home_on_the_ship():
    game = bare_game()
    ship(game, (0.0, 0.0), RIGHT)
    ufo = place(game, "ufo", (-6.0, 3.0))
    game.world.columns.fixed[game.world.row_of(ufo)] = True   # it stays put: only its missiles move
    run_until(game, lambda: len(game.prefab_rows("missile")) > 0, limit=1200)
    cols = game.world.columns
    row = game.prefab_rows("missile")[0]
    missile = int(cols.entity[row])
    d0 = float(np.hypot(*cols.pos[row]))
    game.run_steps(60)
    row = game.world.row_of(missile)
    to_ship = -cols.pos[row] / np.hypot(*cols.pos[row])
    along = float(np.dot(cols.vel[row], to_ship)) / max(float(np.hypot(*cols.vel[row])), 1e-9)
    assert along > 0.95, "the missile does not head for the ship"
    assert float(np.hypot(*cols.pos[row])) < d0 - 1.0


def test_the_ships_bullets_never_hit_it():
    # fire for a second while flying into its own stream: thrust forward, then reverse through the shots
    game = bare_game([(0, "fire", 120), (0, "up", 40), (40, "down", 80)])
    player = ship(game, (0.0, 0.0), RIGHT)
    game.run_steps(120)
    assert game.world.resources["combat"]["shots"] > 10
    assert game.world.component(player, Health).value == 10
    assert game.world.resources["combat"]["hits"] == 0


def test_game_over_at_zero_health_and_enter_restarts():
    game = bare_game()
    player = ship(game)
    health = game.world.component(player, Health)
    health.value = 1.0
    game.world.component(player, Score).add(7)
    place(game, "asteroid", (1.2, 0.0), velocity=(-1.4, 0.0))
    run_until(game, lambda: game.game_over)
    assert health.value == 0 and game.status()["game_over"]
    game.input.source.events.append((game.world.step_count + 1, "restart", 2))
    game.run_steps(3)
    status = game.status()
    assert not status["game_over"] and status["restarts"] == 1
    assert status["health"] == 10 and status["score"] == 0 and status["wave"] == 1 and status["asteroids"] == 4


def test_a_left_click_turns_the_ship_to_the_cursor_and_fires():
    def click(world, step):
        return InputSample.of({"mouse_left", "fire"}, mouse_axes(0.0, 3.0))   # straight above the ship

    game = bare_game(fn=click)
    player = ship(game, (0.0, 0.0), RIGHT)
    game.run_steps(3)
    assert game.world.columns.heading[game.world.row_of(player)] == pytest.approx(np.pi / 2)
    rows = game.prefab_rows("shot")
    assert len(rows) >= 1
    v = game.world.columns.vel[rows[0]]
    assert v[0] == pytest.approx(0.0, abs=1e-9) and v[1] > 9.0


def test_asteroids_spin_and_seek_the_ship():
    game = bare_game()
    ship(game, (0.0, 0.0), RIGHT)
    rock = place(game, "asteroid", (-5.0, 0.0))
    heading = game.world.columns.heading
    h0 = float(heading[game.world.row_of(rock)])
    game.run_steps(240)
    assert float(heading[game.world.row_of(rock)]) != pytest.approx(h0)
    assert game.world.body(rock).velocity.x > 0.5   # drifting toward the ship


@pytest.mark.parametrize("key, value, message", [
    ("asteroid_score", [], "must be a non-empty list of whole numbers"),
    ("spawn_clearance", 9.0, "at most a quarter of the world's longer side"),
    ("min_radius", 2.0, "is larger than an asteroid"),
    ("spin", [2.0, 1.0], "min <= max"),
])
def test_bad_rules_are_refused_with_the_key(key, value, message):
    cfg = load_config(CONFIG)
    cfg.rules[key] = value
    with pytest.raises(ConfigError) as err:
        ConfiguredGame(cfg)
    assert f"rules.{key}" in str(err.value) and message in str(err.value)
