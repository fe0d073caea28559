"""Dambuilder's rules as scenarios: the flow, the mouse's wall editing, and the score for a slow (not stopped) flow."""
from __future__ import annotations

import numpy as np
import pytest

from games.dambuilder import CONFIG, CONTROLS, SUMMARY
from games.dambuilder.autopilot import LAYOUT, autopilot
from games.dambuilder.rules import Critter, DamWall, wall_ids
from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.input import InputSample, ScriptedInput, mouse_axes


def make_game(plan=None, **rules):
    """Dambuilder with ``plan(step) -> (actions, mouse point)`` as its hand, and some rules changed."""
    cfg = load_config(CONFIG)
    cfg.rules.update(rules)

    def hand(world, step):
        actions, point = plan(step) if plan is not None else (set(), None)
        return InputSample.of(actions, mouse_axes(*point) if point is not None else mouse_axes())

    return ConfiguredGame(cfg, input_source=ScriptedInput.autopilot(hand))


def build(game, layout):
    """Replace the dam with walls at ``layout`` ((x, y, upright) each), as if dragged there."""
    world = game.world
    for wall in world.ids_with(DamWall).tolist():
        world.delete(wall)
    for x, y, up in layout:
        game.prefabs.spawn("wall_upright" if up else "wall", (x, y))


def centres(game):
    rows = game.world.rows_of(wall_ids(game.world))
    return game.world.columns.pos[rows].copy()


def boxes(game):
    return [(w.xmin, w.ymin, w.xmax, w.ymax) for w in game.collisions.walls]


def test_the_contract_lines_are_there():
    assert SUMMARY and CONTROLS and CONFIG.name == "world.toml"


def test_critters_fall_and_pass_the_dam_scoring_their_seconds():
    game = make_game()
    build(game, [])
    game.run_steps(1200)  # 10 s
    s = game.summary(digest=False)
    assert s["passed"] > 5 and s["stuck"] == 0
    # each passed critter scores its seconds in the basin (points_per_second = 1), rounded
    assert abs(s["score"] - s["passed"] * s["mean_transit"]) <= s["passed"] * 0.5 + 1e-9
    assert 2.0 < s["mean_transit"] < 8.0   # a free fall through the 18-high basin, with drag


def test_a_dragged_wall_follows_the_mouse_and_stays_where_let_go():
    start = (3.0, 3.0)   # the first parked wall (world.toml)

    def plan(step):
        if step < 5:
            return set(), start                                     # over the wall, button up
        if step < 45:
            return {"mouse_left", "grab"}, (start[0] + 0.25 * (step - 5), start[1] + 0.1 * (step - 5))
        return set(), (20.0, 15.0)                                  # let go, cursor away

    game = make_game(plan)
    first = int(wall_ids(game.world)[0])
    assert game.world.body(first).position == pytest.approx(start)
    game.run_steps(30)
    assert game.world.body(first).position == pytest.approx((3.0 + 0.25 * 24, 3.0 + 0.1 * 24))   # being carried
    game.run_steps(30)
    end = (3.0 + 0.25 * 39, 3.0 + 0.1 * 39)
    assert game.world.body(first).position == pytest.approx(end)       # let go there
    assert boxes(game)[0] == pytest.approx((end[0] - 2.0, end[1] - 0.2, end[0] + 2.0, end[1] + 0.2))
    assert game.world.resources["dam"]["grab"] == -1


def test_replicate_adds_a_wall_beside_the_one_under_the_cursor_and_a_new_one_on_empty_water():
    def plan(step):
        if step == 3:
            return {"replicate"}, (3.5, 7.0)     # over the second parked wall
        if step == 6:
            return {"replicate"}, (16.0, 12.0)   # over open water
        return set(), (16.0, 12.0)

    game = make_game(plan)
    game.run_steps(10)
    got = centres(game)
    assert len(got) == 6 and len(game.collisions.walls) == 6
    assert got[4] == pytest.approx([3.0, 7.0 - 1.2])   # the copy: replicate_offset from the copied wall
    assert got[5] == pytest.approx([16.0, 12.0])
    assert game.summary(digest=False)["walls_added"] == 2


def test_replicate_stops_at_max_walls():
    game = make_game(lambda step: ({"replicate"} if step % 2 else set(), (16.0, 12.0)), max_walls=5)
    game.run_steps(40)
    assert len(wall_ids(game.world)) == 5


def test_a_pin_click_removes_the_wall_under_the_cursor_and_its_collision_wall():
    def plan(step):
        return ({"mouse_right", "remove"} if step == 3 else set()), (29.0, 7.1)   # the fourth parked wall

    game = make_game(plan)
    game.run_steps(10)
    np.testing.assert_allclose(centres(game), [[3.0, 3.0], [3.0, 7.0], [29.0, 3.0]])
    assert len(game.collisions.walls) == 3
    assert game.summary(digest=False)["walls_removed"] == 1


def test_rotate_turns_the_wall_under_the_cursor_upright():
    game = make_game(lambda step: ({"rotate"} if step == 3 else set(), (3.0, 3.0)))
    game.run_steps(10)
    x0, y0, x1, y1 = boxes(game)[0]
    assert (x1 - x0, y1 - y0) == pytest.approx((0.4, 4.0))
    assert y0 >= 0.0   # kept inside the basin


def test_a_wall_stops_critters_where_it_now_is():
    game = make_game()
    build(game, [(16.0, 8.0, False), (12.0, 8.0, False), (20.0, 8.0, False), (8.0, 8.0, False),
                 (24.0, 8.0, False)])
    game.run_steps(1200)
    cols = game.world.columns
    rows = game.world.rows_of(game.world.ids_with(Critter))
    x, y = cols.pos[rows, 0], cols.pos[rows, 1]
    under = (np.abs(x - 16.0) < 9.5) & (y < 8.0)
    assert not under.any(), "a critter got through the wall"


def test_a_fully_blocking_dam_scores_nothing():
    game = make_game(drown_time=6.0, blocked_after=3.0)
    build(game, [(2.0 + 4.0 * i, 10.0, False) for i in range(8)])   # wall to wall across the basin
    game.run_steps(1500)
    s = game.summary(digest=False)
    assert s["score"] == 0 and s["passed"] == 0
    assert s["stuck"] > 5            # the drowned critters go, scoring nothing
    assert s["blocked"] and "blocked" in game.message


def test_a_slower_flow_scores_more_than_a_fast_one():
    results = {}
    for name, layout in (("open", []), ("staircase", list(LAYOUT))):
        game = make_game()
        build(game, layout)
        game.run_steps(4800)  # 40 s
        results[name] = game.summary(digest=False)
    assert results["staircase"]["mean_transit"] > 2 * results["open"]["mean_transit"]
    assert results["staircase"]["score"] > results["open"]["score"] > 0


def test_bad_rules_are_refused_with_where_and_what():
    with pytest.raises(ConfigError, match=r"rules\.drain_height.*inside the world's height"):
        make_game(drain_height=40.0)
    with pytest.raises(ConfigError, match=r"rules\.min_walls.*at most max_walls"):
        make_game(min_walls=5, max_walls=3)


def test_the_dam_survives_save_and_load():
    game = make_game()
    build(game, LAYOUT[:3])
    game.run_steps(600)
    data = game.save_bytes()
    again = make_game()
    again.load_bytes(data)
    game.run_steps(120)
    again.run_steps(120)
    assert boxes(again) == boxes(game)
    assert again.summary()["state_digest"] == game.summary()["state_digest"]


def test_the_autopilot_builds_its_dam_and_scores_the_same_twice():
    digests, scores = [], []
    for _ in range(2):
        game = ConfiguredGame(CONFIG, seed=1, input_source=ScriptedInput.autopilot(autopilot))
        game.run_steps(2400)  # 20 s (the command line's 3600 frames are 60 s)
        s = game.summary()
        digests.append(s["state_digest"])
        scores.append(s["score"])
        np.testing.assert_allclose(centres(game), [w[:2] for w in LAYOUT], atol=1e-6)   # built by mouse
        assert s["walls_added"] == 2 and s["passed"] > 0
    assert scores[0] > 0 and digests[0] == digests[1]


def test_enter_starts_over_at_any_time_with_the_parked_walls():
    game = make_game(lambda step: ({"restart"} if step == 900 else set(), (16.0, 12.0)))
    build(game, LAYOUT[:1])
    game.run_steps(890)
    assert game.summary(digest=False)["passed"] > 0
    game.run_steps(20)
    s = game.summary(digest=False)
    assert s["restarts"] == 1 and s["score"] == 0 and s["passed"] == 0
    np.testing.assert_allclose(centres(game), [[3.0, 3.0], [3.0, 7.0], [29.0, 3.0], [29.0, 7.0]])
    assert len(game.collisions.walls) == 4
