"""PickNPop's rules as scenarios, played with the mouse (scripted mouse samples, one per step)."""
from __future__ import annotations

import numpy as np
import pytest

from games.picknpop import CONFIG
from games.picknpop import rules as pnp
from games.picknpop.autopilot import autopilot
from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.input import InputSample, ScriptedInput, mouse_axes
from popecs.render.components import KIND_CODES


class Mouse:
    """A scripted mouse: whatever ``set`` said last is each step's sample."""

    def __init__(self) -> None:
        self.sample = InputSample.of((), mouse_axes())

    def set(self, x: float | None = None, y: float | None = None, *actions: str, wheel: float = 0.0) -> None:
        self.sample = InputSample.of(actions, mouse_axes(x, y, wheel=wheel))

    def __call__(self, world, step):
        return self.sample


def make(seed: int = 1, policy=None) -> tuple[ConfiguredGame, Mouse]:
    mouse = Mouse()
    game = ConfiguredGame(CONFIG, seed=seed, input_source=ScriptedInput.autopilot(policy or mouse))
    return game, mouse


def step(game: ConfiguredGame, mouse: Mouse, n: int = 1, *args, **kw) -> None:
    mouse.set(*args, **kw)
    game.run_steps(n)


def rows_of(game: ConfiguredGame, tag) -> np.ndarray:
    world = game.world
    rows = world.rows_of(world.ids_with(tag), missing=-1)
    return rows[rows >= 0]


def state(game):
    return pnp.round_state(game.world)


def score(game) -> int:
    return game.status()["score"]


def isolate(game: ConfiguredGame, row: int, at: tuple[float, float]) -> None:
    """Put bubble ``row`` still at ``at`` and every other loose bubble far from it (in the packing box's corner)."""
    cols = game.world.columns
    others = np.setdiff1d(rows_of(game, pnp.Bubble), [row])
    cols.pos[others] = (2.0, 2.0) + np.c_[np.arange(len(others)) % 5, np.arange(len(others)) // 5] * 1.25
    cols.vel[others] = 0.0
    cols.pos[row] = at
    cols.vel[row] = 0.0
    cols.prev_pos[:] = cols.pos


def test_a_click_on_a_peanut_pops_it_and_only_it():
    game, mouse = make()
    peanuts, jewels = rows_of(game, pnp.Peanut), rows_of(game, pnp.Jewel)
    n_peanuts, n_jewels = len(peanuts), len(jewels)
    row = int(peanuts[0])
    victim = int(game.world.columns.entity[row])
    isolate(game, row, (10.0, 8.0))
    step(game, mouse, 2, 10.1, 8.1)                   # hover: no click, nothing pops
    assert len(rows_of(game, pnp.Peanut)) == n_peanuts
    step(game, mouse, 1, 10.1, 8.1, "mouse_left")      # the pin's click
    step(game, mouse, 3, 10.1, 8.1, "mouse_left")      # held on: still one click, one pop
    assert not game.world.exists(victim)
    assert len(rows_of(game, pnp.Peanut)) == n_peanuts - 1
    assert len(rows_of(game, pnp.Jewel)) == n_jewels
    values = state(game)["values"]
    assert score(game) == values["peanut"] and game.status()["peanuts_popped"] == 1
    step(game, mouse, 1, 10.1, 8.1)
    step(game, mouse, 1, 10.1, 8.1, "mouse_left")      # a click on empty space pops nothing
    assert len(rows_of(game, pnp.Peanut)) == n_peanuts - 1 and score(game) == values["peanut"]


def test_of_two_touching_bubbles_the_click_pops_the_one_whose_centre_is_nearer():
    game, mouse = make()
    a, b = (int(r) for r in rows_of(game, pnp.Peanut)[:2])
    ea, eb = (int(game.world.columns.entity[r]) for r in (a, b))
    isolate(game, a, (9.0, 8.0))
    game.world.columns.pos[b] = (9.9, 8.0)              # overlapping a
    step(game, mouse, 1, 9.5, 8.0)
    step(game, mouse, 1, 9.55, 8.0, "mouse_left")
    assert game.world.exists(ea) and not game.world.exists(eb)


def test_popping_a_jewel_costs():
    game, mouse = make()
    row = int(rows_of(game, pnp.Jewel)[0])
    jewel = int(game.world.columns.entity[row])
    isolate(game, row, (10.0, 8.0))
    step(game, mouse, 1, 10.0, 8.0)
    step(game, mouse, 1, 10.0, 8.0, "mouse_left")
    assert not game.world.exists(jewel)
    assert score(game) == -state(game)["values"]["penalty"] == -50
    assert game.status()["jewels_popped"] == 1


def grab_and_drop(game, mouse, row: int, at: tuple[float, float]) -> None:
    """With the hand: take bubble ``row`` by its centre, carry it so its centre is at ``at``, let go."""
    step(game, mouse, 1, None, None, "hand_tool")                     # key 4
    assert state(game)["tool"] == "hand"
    x, y = (float(v) for v in game.world.columns.pos[row])
    step(game, mouse, 1, x, y)
    step(game, mouse, 1, x, y, "mouse_left")
    entity = int(game.world.columns.entity[row])
    assert state(game)["held"] == entity
    for t in np.linspace(0.0, 1.0, 30)[1:]:                         # carried over 29 steps
        step(game, mouse, 1, x + t * (at[0] - x), y + t * (at[1] - y), "mouse_left")
    assert tuple(game.world.body(entity).position) == pytest.approx(at)
    step(game, mouse, 1, *at)                                         # let go
    assert state(game)["held"] == -1


def test_a_jewel_fully_inside_the_target_box_counts_and_changes_look():
    game, mouse = make()
    row = int(rows_of(game, pnp.Jewel)[0])
    jewel = int(game.world.columns.entity[row])
    isolate(game, row, (10.0, 6.0))
    color = game.world.columns.color[row].copy()
    assert game.world.columns.sprite_kind[row] == KIND_CODES["bubble"]
    grab_and_drop(game, mouse, row, (19.5, 6.0))                      # the target is x 15.75..23.25, y 2.5..9.5
    game.run_steps(120)
    r = game.world.row_of(jewel)
    cols = game.world.columns
    assert tuple(cols.pos[r]) == pytest.approx((19.5, 6.0))          # it stays in the box
    assert cols.sprite_kind[r] == KIND_CODES["composite"]             # the boxed look ...
    assert cols.sprite_layer[r] == game.prefabs.book_layer["boxed_jewel"]
    assert np.array_equal(cols.color[r], color)                       # ... in its own colour
    assert cols.column(pnp.STATE_COLUMN)[r] == pnp.BOXED
    assert score(game) == state(game)["values"]["jewel"] and game.status()["jewels_boxed"] == 1
    step(game, mouse, 1, 19.5, 6.0, "mouse_left")                     # a boxed jewel can't be taken out again
    assert state(game)["held"] == -1


@pytest.mark.parametrize("edge_x", [15.75, 15.4])                     # centre just inside / just outside the edge
def test_a_jewel_partly_inside_the_target_box_flies_back_out(edge_x):
    game, mouse = make()
    row = int(rows_of(game, pnp.Jewel)[0])
    jewel = int(game.world.columns.entity[row])
    isolate(game, row, (10.0, 6.0))
    grab_and_drop(game, mouse, row, (edge_x, 6.0))                    # radius 0.6 across the target's left side
    cols = game.world.columns
    r = game.world.row_of(jewel)
    target = pnp._box(game.config.rules, "target_box")
    assert pnp.overlaps(cols.pos[r:r + 1], cols.radius[r:r + 1], target)[0]
    assert cols.vel[r, 0] < 0                                          # flying back toward the packing box
    assert game.status()["fly_outs"] == 1 and game.status()["jewels_boxed"] == 0
    game.run_steps(120)                                                # a second later
    r = game.world.row_of(jewel)
    assert not pnp.overlaps(cols.pos[r:r + 1], cols.radius[r:r + 1], target)[0]
    box = pnp._box(game.config.rules, "packing_box")
    assert box[0] <= cols.pos[r, 0] <= box[2] and box[1] <= cols.pos[r, 1] <= box[3]
    assert cols.sprite_kind[r] == KIND_CODES["bubble"] and score(game) == 0


def test_a_peanut_fully_inside_the_target_box_never_counts():
    game, mouse = make()
    row = int(rows_of(game, pnp.Peanut)[0])
    peanut = int(game.world.columns.entity[row])
    isolate(game, row, (10.0, 6.0))
    grab_and_drop(game, mouse, row, (19.5, 6.0))
    game.run_steps(240)
    r = game.world.row_of(peanut)
    target = pnp._box(game.config.rules, "target_box")
    cols = game.world.columns
    assert not pnp.overlaps(cols.pos[r:r + 1], cols.radius[r:r + 1], target)[0]
    assert score(game) == 0 and game.status()["fly_outs"] == 1


def test_the_tools_by_keys_wheel_toolbar_and_z_is_the_left_button():
    game, mouse = make()
    assert state(game)["tool"] == "pin"
    step(game, mouse, 1, None, None, "hand_tool")
    assert state(game)["tool"] == "hand"
    step(game, mouse, 1, None, None, "pin_tool")
    assert state(game)["tool"] == "pin"
    step(game, mouse, 1, 5.0, 5.0, wheel=1.0)
    assert state(game)["tool"] == "hand"
    step(game, mouse, 1, 5.0, 5.0, wheel=-1.0)
    assert state(game)["tool"] == "pin"
    hx, hy = pnp.toolbar_positions(game.config.rules)[1]
    step(game, mouse, 1, hx, hy)
    step(game, mouse, 1, hx, hy, "mouse_left")                       # a click on the hand's button
    assert state(game)["tool"] == "hand"
    ring = game.prefab_rows("tool_ring")
    assert tuple(game.world.columns.pos[ring[0]]) == pytest.approx((hx, hy))
    assert "mouse_left" in game.config.key_bindings.actions_for_keys(["Z"])


def test_the_round_ends_at_45_seconds_and_the_background_fades_to_black():
    game, mouse = make()
    steps = round(45.0 / game.dt)
    step(game, mouse, steps - 1, 5.0, 5.0)
    assert not game.game_over and game.status()["left"] == 1
    assert game.world.resources[pnp.BACKGROUND] == [1.0, 1.0, 1.0]
    game.run_steps(1)
    assert game.game_over and game.status()["round_end"] == "time"
    assert game.world.time == pytest.approx(45.0)
    assert game.status()["left"] == 0 and score(game) == 0 and "Time!" in game.message
    game.run_steps(60)                                                   # half of fade_seconds
    assert game.world.resources[pnp.BACKGROUND][0] == pytest.approx(0.5, abs=0.01)
    game.run_steps(120)
    assert game.world.resources[pnp.BACKGROUND] == [0.0, 0.0, 0.0]
    step(game, mouse, 1, 5.0, 5.0, "restart")                           # Enter: a new round, white again
    assert not game.game_over and game.world.resources[pnp.BACKGROUND] == [1.0, 1.0, 1.0]


def test_the_values_always_add_up_to_exactly_1000():
    rules = load_config(CONFIG).rules
    for peanuts in range(1, 60):
        for jewels in range(1, 12):
            v = pnp.values(rules, peanuts, jewels)
            assert v["correction"] >= 0
            assert peanuts * v["peanut"] + jewels * v["jewel"] + rules["time_share"] + v["correction"] == 1000
    assert pnp.time_bonus(rules, 10.0) == pnp.time_bonus(rules, 30.0) == 100
    assert pnp.time_bonus(rules, 37.5) == 50 and pnp.time_bonus(rules, 45.0) == 0


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_perfect_game_scores_exactly_1000(seed):
    game, _ = make(seed, autopilot)                                      # it boxes every jewel, pops every peanut
    for _ in range(round(30.0 / game.dt)):
        game.step()
        if game.game_over:
            break
    status = game.status()
    assert status["round_end"] == "cleared" and status["jewels_popped"] == 0
    assert status["peanuts"] == 0 and status["jewels_boxed"] == status["jewels_total"]
    assert status["score"] == pnp.MAXSCORE == 1000
    assert "Perfect!" in game.message


def test_a_clear_with_a_popped_jewel_scores_less():
    game, mouse = make(1)
    row = int(rows_of(game, pnp.Jewel)[0])
    isolate(game, row, (10.0, 8.0))
    step(game, mouse, 1, 10.0, 8.0)
    step(game, mouse, 1, 10.0, 8.0, "mouse_left")                        # pop one jewel on purpose ...
    game.input.source = ScriptedInput.autopilot(autopilot)               # ... then play the rest perfectly
    game.run_steps(round(30.0 / game.dt))
    status = game.status()
    assert status["round_end"] == "cleared" and status["end_bonus"] == 0
    v = state(game)["values"]
    assert status["score"] == (status["peanuts_total"] * v["peanut"] + (status["jewels_total"] - 1) * v["jewel"]
                               - v["penalty"]) < 1000


def test_bad_boxes_are_a_config_error(tmp_path):
    text = CONFIG.read_text().replace("target_box = [15.75, 2.5, 23.25, 9.5]", "target_box = [20.0, 2.5, 15.0]")
    bad = tmp_path / "world.toml"
    bad.write_text(text)
    with pytest.raises(ConfigError, match=r"rules\.target_box.*\[xmin, ymin, xmax, ymax\]"):
        ConfiguredGame(bad)
