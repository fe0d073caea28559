"""Worms' rules as scenarios: splitting where shot, sides lost, touches, eating by size squared, faces, bubbles."""
import math

import numpy as np
import pytest
from worms_helpers import Bubble, Face, alive, bare_game, place_worm, target_of

from games.worms.rules import RELOAD_COLUMN, SIDE_COLUMN, SIDES_COLUMN, counters, worm_count
from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.ecs import Health, Score
from games.worms import CONFIG


def sides(game, entity):
    return int(game.world.columns.column(SIDES_COLUMN)[game.world.row_of(entity)])


def test_a_shot_segment_loses_one_side():
    # the worm lies along y = 0; the player is below its third segment and fires straight up at it
    game = bare_game(fire_at=(1.8, 0.0), player_at=(1.8, -4.0))
    worm = place_worm(game, (0.0, 0.0), 6)
    assert [sides(game, e) for e in worm] == [5] * 6
    game.run_steps(60)
    assert [sides(game, e) for e in worm] == [5, 5, 4, 5, 5, 5]
    assert counters(game.world)["segments_shot"] == 1 and worm_count(game.world) == 1


def test_a_worm_splits_where_it_is_shot_and_the_rest_follows_its_new_leader():
    game = bare_game(fire_at=(1.8, 0.0), player_at=(1.8, -4.0))
    worm = place_worm(game, (0.0, 0.0), 6)
    game.world.columns.column(SIDES_COLUMN)[game.world.row_of(worm[2])] = 3  # one more hit takes it below three sides
    game.run_steps(60)
    assert not alive(game, worm[2]), "a segment shot below three sides dies"
    assert all(alive(game, e) for e in worm[:2] + worm[3:])
    assert target_of(game, worm[3]) == -1, "the segment behind the dead one leads the rest now"
    assert [target_of(game, e) for e in worm[4:]] == worm[3:5], "the rest still follow in order"
    assert [target_of(game, e) for e in worm[:2]] == [-1, worm[0]], "the front half is untouched"
    assert worm_count(game.world) == 2 and counters(game.world)["splits"] == 1
    mask = game.world.columns.column("forces")
    lead_bit, link_bit = (1 << game.world.force_bits[name] for name in ("worm_lead", "worm_link"))
    assert mask[game.world.row_of(worm[3])] & lead_bit and not mask[game.world.row_of(worm[3])] & link_bit
    assert mask[game.world.row_of(worm[4])] & link_bit and not mask[game.world.row_of(worm[4])] & lead_bit
    # now let leaders seek the player: the new leader goes for it and its followers keep after it
    game.world.forces["worm_lead"].intensity = 6.0
    start = np.array(game.world.body(worm[3]).position)
    game.run_steps(240)
    cols = game.world.columns
    moved = np.array(game.world.body(worm[3]).position) - start
    assert moved[1] < -1.5, "the new leader seeks the player below it"
    rear = cols.pos[game.world.rows_of(worm[3:])]
    gaps = np.hypot(*np.diff(rear, axis=0).T)
    assert np.all(gaps < 1.3), f"the rear worm's segments keep following each other: gaps {gaps}"


def test_touching_a_segment_costs_one_health():
    game = bare_game(player_at=(0.0, 0.0))
    health = game.world.component(game.player, Health)
    before = health.value
    place_worm(game, (0.7, 0.0), 3)
    game.run_steps(5)
    assert health.value == before - 1
    assert counters(game.world)["touches"] == 1


@pytest.mark.parametrize("radius", [0.2, 0.4, 0.6])
def test_eating_a_bubble_scores_by_its_size_squared(radius):
    game = bare_game(player_at=(0.0, 0.0))
    game.prefabs.spawn_many("bubble", [(0.3, 0.0)], [(0.0, 0.0)], later=False, columns={"radius": [radius]})
    game.run_steps(3)
    assert game.world.component(game.player, Score).value == round(100.0 * radius * radius)
    assert len(game.world.rows_with(Bubble)) == 0 and counters(game.world)["eaten"] == 1


def test_a_shot_face_grows_then_pops():
    game = bare_game(fire_at=(0.0, 4.0), player_at=(0.0, 0.0), fire_steps=(0, 40))
    face = int(game.prefabs.spawn("face", (0.0, 4.0), (0.0, 0.0)))
    row = game.world.row_of(face)
    game.world.columns.column(RELOAD_COLUMN)[row] = 1e9  # it blows no bubbles in this test
    game.world.forces["flee_player"].radius = 0.0         # and stays put
    game.run_steps(40)
    assert game.world.columns.radius[game.world.row_of(face)] == pytest.approx(0.7 + 0.15)
    game.world.columns.radius[game.world.row_of(face)] = 1.55  # one more hit takes it past face_pop (1.6)
    game.run_steps(40)
    assert not alive(game, face) and counters(game.world)["faces_popped"] == 1


def test_a_segment_bumping_a_face_shrinks_it():
    game = bare_game(player_at=(-18.0, -10.0))
    face = int(game.prefabs.spawn("face", (5.0, 0.0), (0.0, 0.0)))
    game.world.columns.column(RELOAD_COLUMN)[game.world.row_of(face)] = 1e9
    place_worm(game, (5.9, 0.0), 2)
    game.run_steps(3)
    assert game.world.columns.radius[game.world.row_of(face)] == pytest.approx(0.7 - 0.1)


def test_faces_blow_bubbles_at_right_angles_to_the_player_bigger_faces_bigger_bubbles():
    game = bare_game(player_at=(0.0, 0.0))
    small = int(game.prefabs.spawn("face", (8.0, 0.0), (0.0, 0.0)))
    big = int(game.prefabs.spawn("face", (0.0, -8.0), (0.0, 0.0)))
    cols = game.world.columns
    cols.radius[game.world.row_of(big)] = 1.2
    for face, side in ((small, 1.0), (big, -1.0)):
        cols.column(RELOAD_COLUMN)[game.world.row_of(face)] = 0.005
        cols.column(SIDE_COLUMN)[game.world.row_of(face)] = side
    game.run_steps(1)  # they blow in this step; the bubbles appear at its end, as blown (no drag yet)
    rows = game.world.rows_with(Bubble)
    assert len(rows) == 2
    for row in rows:
        pos, vel = cols.pos[row], cols.vel[row]
        face = small if pos[1] > -4 else big
        to_player = -np.asarray(game.world.body(face).position)
        cos = float(np.dot(vel, to_player)) / (np.linalg.norm(vel) * np.linalg.norm(to_player))
        assert abs(cos) < 0.05, "a bubble leaves at right angles to the line from its face to the player"
        assert np.linalg.norm(vel) == pytest.approx(3.0, rel=0.05)
        face_r = cols.radius[game.world.row_of(face)]
        assert cols.radius[row] == pytest.approx(0.45 * face_r)
    # the line to the player turned a quarter turn counter-clockwise, times the face's side: the small face
    # (right of the player, side +1) blew toward -y, the big one (below it, side -1) toward +x
    r_small = next(r for r in rows if cols.pos[r, 1] > -4)
    r_big = next(r for r in rows if cols.pos[r, 1] <= -4)
    assert cols.vel[r_small] == pytest.approx((0.0, -3.0)) and cols.vel[r_big] == pytest.approx((3.0, 0.0))
    assert cols.radius[r_big] > cols.radius[r_small]
    assert len(game.world.rows_with(Face)) == 2


def test_bubbles_flee_the_player():
    game = bare_game(player_at=(0.0, 0.0))
    game.prefabs.spawn_many("bubble", [(2.0, 0.0)], [(0.0, 0.0)], later=False, columns={"radius": [0.3]})
    game.run_steps(120)
    # (the player faces it, so it darts sideways, Pop's dodge, as well as away); nothing else moves it
    assert np.hypot(*game.world.columns.pos[game.world.rows_with(Bubble)[0]]) > 2.2


def test_a_new_worm_comes_in_when_few_segments_are_left():
    game = ConfiguredGame(CONFIG, seed=1)
    w = game.world
    from games.worms.rules import Segment
    for e in w.ids_with(Segment).tolist():
        w.delete(e)
    game.run_steps(1)
    assert len(w.rows_with(Segment)) == 8 and worm_count(w) == 1   # one worm a step while below worm_floor (16)
    game.run_steps(5)
    assert len(w.rows_with(Segment)) == 16 and worm_count(w) == 2 and counters(w)["worms_spawned"] == 2


def test_a_rules_force_that_does_not_exist_is_a_config_error():
    config = load_config(CONFIG)
    config.rules["lead_force"] = "wiggle"
    with pytest.raises(ConfigError, match=r"rules\.lead_force.*wiggle"):
        ConfiguredGame(config)


def test_wander_swings_leaders_sideways_only():
    game = bare_game(still_worms=False, player_at=(-18.0, -10.0))
    worm = place_worm(game, (5.0, 5.0), 3)
    game.world.forces["worm_lead"].intensity = 0.0
    row = game.world.row_of(worm[0])
    game.world.columns.vel[row] = (2.0, 0.0)
    game.run_steps(1)
    vel = game.world.columns.vel[game.world.row_of(worm[0])]
    assert abs(vel[1]) > 0 and math.isfinite(vel[0])


def test_staying_on_a_segment_keeps_costing_health_each_safe_wait():
    game = bare_game(player_at=(0.0, 0.0))
    health = game.world.component(game.player, Health)
    place_worm(game, (0.7, 0.0), 1)
    game.run_steps(int(2.0 * 120))  # 2 s on it: hits at 0, 0.75 and 1.5 s
    assert health.value == health.maximum - 3


def test_the_players_colour_cycles_through_the_hues():
    import colorsys
    game = bare_game(player_at=(0.0, 0.0))
    row = game.world.row_of(game.player)
    hues = []
    for _ in range(5):
        game.run_steps(60)  # 0.5 s: a fifth of a turn at 0.4 turns a second
        r, g, b = game.world.columns.color[row, :3].tolist()
        hues.append(colorsys.rgb_to_hsv(r, g, b)[0])
    turns = np.diff(hues) % 1.0
    assert np.allclose(turns, 0.2, atol=0.01), hues
