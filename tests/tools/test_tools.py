"""Pop's cursor tools: pick, drag, pin, zap and replicate, driven by a scripted mouse through the fixed step."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.ecs.components import Health, Name
from popecs.ecs.persist import state_digest
from popecs.tools import TOOLS, ToolSystem, pick_row, tools_state

from tools_helpers import BOX, Rig


@pytest.fixture
def rig() -> Rig:
    return Rig()


# -- picking ------------------------------------------------------------------------------------------
def test_pick_row_is_the_nearest_centre_among_the_discs_holding_the_point():
    rng = np.random.default_rng(4)
    pos = rng.uniform(0, 20, (2000, 2))
    radius = rng.uniform(0.1, 1.0, 2000)
    for point in rng.uniform(0, 20, (200, 2)):
        hits = [(float(np.hypot(*(pos[i] - point))), i) for i in range(len(pos))
                if np.hypot(*(pos[i] - point)) <= radius[i]]
        expected = min(hits)[1] if hits else -1
        assert pick_row(pos, radius, tuple(point)) == expected
    assert pick_row(np.empty((0, 2)), np.empty(0), (0.0, 0.0)) == -1
    assert pick_row(np.array([[0.0, 0.0]]), np.array([0.5]), (0.6, 0.0)) == -1
    assert pick_row(np.array([[0.0, 0.0]]), np.array([0.5]), (0.6, 0.0), slop=0.2) == 0


def test_pick_row_measures_wrapping_bodies_the_short_way_round():
    pos = np.array([[0.2, 5.0], [19.9, 5.0], [10.0, 0.1]])
    radius = np.array([0.5, 0.5, 0.5])
    wrap_x, wrap_y = np.array([True, False, True]), np.array([False, False, True])
    size = (20.0, 10.0)
    # a click just past the right edge is on body 0's copy there (body 1, which does not wrap, is nearer it)
    assert pick_row(pos, radius, (20.3, 5.0), wrap=(wrap_x, wrap_y), size=size) == 0
    assert pick_row(pos, radius, (20.3, 5.0)) == 1
    assert pick_row(pos, radius, (10.0, 9.9), wrap=(wrap_x, wrap_y), size=size) == 2
    assert pick_row(pos, radius, (-0.2, 5.0), wrap=(wrap_x, wrap_y), size=size) == 0


def test_a_click_selects_the_body_under_it_and_not_its_neighbour(rig):
    left, right = rig.entity("ball", 0), rig.entity("ball", 1)
    assert rig.pos(left)[0] == 8.0 and rig.pos(right)[0] == 9.0  # touching: 0.5 + 0.5 apart
    rig.click((8.45, 0.5))
    assert rig.state()["selected"] == left
    rig.click((8.55, 0.55))
    assert rig.state()["selected"] == right
    rig.click((5.0, 5.0))  # empty space clears it
    assert rig.state()["selected"] == -1
    assert rig.world.entity_count() == 4  # picking changes nothing else


def test_the_tool_keys_choose_the_tool(rig):
    assert rig.state() == {"tool": "pick", "selected": -1, "drag": None, "pinned": [], "note": ""}
    for tool in TOOLS:
        rig.choose(tool)
        assert rig.state()["tool"] == tool


# -- drag ---------------------------------------------------------------------------------------------
def test_dragging_carries_the_body_to_the_cursor_and_letting_go_throws_it(rig):
    ball = rig.entity("ball", 0)
    rig.choose("drag")
    rig.mouse.cursor = (8.1, 0.4)  # grabbed 0.1 off its centre: it keeps that offset
    rig.mouse.held.add("mouse_left")
    rig.step()
    drag = rig.state()["drag"]
    assert drag["entity"] == ball
    assert drag["offset"] == pytest.approx((-0.1, 0.1), abs=0.01)
    ox, oy = drag["offset"]
    path = [(8.1 + 0.05 * k, 0.4 + 0.04 * k) for k in range(1, 121)]
    for x, y in path:  # up and to the right, against gravity, for a second
        rig.mouse.cursor = (x, y)
        rig.step()
        bx, by = rig.pos(ball)
        assert bx == pytest.approx(x + ox, abs=1e-12) and by == pytest.approx(y + oy, abs=1e-12)
    row = rig.world.row_of(ball)
    assert rig.world.columns.vel[row] == pytest.approx((0.05 / rig.game.dt, 0.04 / rig.game.dt))
    rig.mouse.held.discard("mouse_left")
    rig.step()
    assert rig.state()["drag"] is None and not rig.world.columns.fixed[rig.world.row_of(ball)]
    before = rig.pos(ball)
    rig.step(12)
    after = rig.pos(ball)
    assert after[0] - before[0] == pytest.approx(12 * 0.05, rel=0.05)  # thrown with the cursor's speed
    assert after[1] < before[1] + 12 * 0.04  # and gravity works on it again


def test_a_dragged_body_stays_inside_the_border(rig):
    ball = rig.entity("ball", 0)
    rig.choose("drag")
    rig.mouse.cursor = (8.0, 0.5)
    rig.mouse.held.add("mouse_left")
    rig.step()
    rig.mouse.cursor = (40.0, -7.0)
    rig.step()
    assert rig.pos(ball) == pytest.approx((19.5, 0.5))


# -- pin ----------------------------------------------------------------------------------------------
def test_a_pinned_body_stays_put_under_gravity_and_collisions_until_unpinned(rig):
    crate = rig.entity("crate")
    rig.choose("pin")
    where = rig.pos(crate)
    rig.click(where)
    assert rig.state()["pinned"] == [[crate, False]]
    held = rig.pos(crate)
    assert held[1] > 2.5  # pinned in mid-air
    # drop a ball on it: the ball lands on the crate and stays up there, the crate does not move
    ball = rig.game.prefabs.spawn("ball", (held[0], held[1] + 3.0))
    for _ in range(240):
        rig.step()
        assert rig.pos(crate) == held
    assert rig.pos(ball)[1] > held[1] + 0.8  # resting on the crate (0.4 + 0.5 above its centre), not fallen
    assert abs(rig.world.columns.vel[rig.world.row_of(ball)][1]) < 0.5
    rig.click(held)  # unpin: it falls
    assert rig.state()["pinned"] == []
    rig.step(60)
    assert rig.pos(crate)[1] < held[1] - 1.0
    assert not rig.world.columns.fixed[rig.world.row_of(crate)]


# -- zap ----------------------------------------------------------------------------------------------
def test_zap_deletes_the_body_and_never_the_player(rig):
    ball, player = rig.entity("ball", 1), rig.entity("player")
    rig.choose("zap")
    rig.click(rig.pos(ball))
    assert not rig.world.exists(ball)
    assert rig.world.entity_count() == 3
    rig.click(rig.pos(player))
    assert rig.world.exists(player) and rig.world.entity_count() == 3
    assert "player" in rig.state()["note"]


# -- replicate ----------------------------------------------------------------------------------------
def test_replicate_adds_one_of_the_same_prefab_beside_it(rig):
    ball = rig.entity("ball", 0)
    rig.world.component(ball, Health).value = 2.0
    rig.world.columns.color[rig.world.row_of(ball)] = (0.1, 0.9, 0.3, 1.0)
    rig.choose("replicate")
    rig.click(rig.pos(ball))
    rows = rig.game.prefab_rows("ball")
    assert len(rows) == 3
    copy = int(rig.world.columns.entity[rows].max())
    cols, row, src = rig.world.columns, rig.world.row_of(copy), rig.world.row_of(ball)
    assert cols.radius[row] == cols.radius[src] and cols.mass[row] == cols.mass[src]
    assert tuple(cols.color[row]) == tuple(cols.color[src])
    assert rig.world.component(copy, Name).value == "ball"
    assert rig.world.component(copy, Health).value == 2.0
    assert rig.world.component(copy, Health) is not rig.world.component(ball, Health)
    dx = cols.pos[row][0] - cols.pos[src][0]
    assert abs(dx) >= 2 * cols.radius[src]  # beside it, not inside it
    player = rig.entity("player")
    rig.click(rig.pos(player))
    assert len(rig.game.prefab_rows("player")) == 1


def test_replicate_puts_the_copy_on_the_left_near_the_right_border(rig):
    crate = rig.entity("crate")
    rig.world.columns.pos[rig.world.row_of(crate)] = (19.5, 5.0)
    rig.tools.replicate([crate])
    rig.world.flush()
    rows = rig.game.prefab_rows("crate")
    assert sorted(rig.world.columns.pos[rows][:, 0]) == pytest.approx([19.5 - 2.1 * 0.4, 19.5])


# -- without the tools --------------------------------------------------------------------------------
def test_tools_do_nothing_without_the_plugin():
    rig = Rig(tools=False)
    ball, crate = rig.entity("ball", 0), rig.entity("crate")
    for tool in ("zap", "pin", "replicate", "drag"):
        rig.choose(tool)
        rig.click(rig.pos(ball))
        rig.click(rig.pos(crate))
    assert rig.world.exists(ball) and rig.world.entity_count() == 4
    assert not rig.world.columns.fixed.any()
    assert tools_state(rig.world) is None and rig.game.get_system(ToolSystem) is None


def test_the_command_line_adds_the_tools_only_with_the_flag():
    from popecs.loop.cli import _build, parse_args

    for argv, wanted in (([], False), (["--tools"], True)):
        args = parse_args([*argv, "--headless", "--config", str(BOX)], "box", BOX, "")
        assert args.tools is wanted
        _, game, _ = _build(args)
        assert (game.get_system(ToolSystem) is not None) is wanted


# -- bindings -----------------------------------------------------------------------------------------
def test_tool_keys_default_to_1_to_5_and_are_bindable(tmp_path):
    from popecs.config.errors import ConfigError
    from popecs.config.loader import load_config

    cfg = load_config(BOX)
    assert [cfg.key_bindings.keys[f"tool_{t}"] for t in TOOLS] == [("1",), ("2",), ("3",), ("4",), ("5",)]
    text = BOX.read_text() + '\n[input.bindings]\ntool_zap = ["Z"]\ntool_pin = []\n'
    (tmp_path / "box.toml").write_text(text)
    cfg = load_config(tmp_path / "box.toml")
    assert cfg.key_bindings.keys["tool_zap"] == ("Z",) and cfg.key_bindings.keys["tool_pin"] == ()
    (tmp_path / "bad.toml").write_text(BOX.read_text() + '\n[input.bindings]\ntool_zap = ["ZZ"]\n')
    with pytest.raises(ConfigError) as err:
        load_config(tmp_path / "bad.toml")
    assert "input.bindings.tool_zap" in str(err.value) and "unknown key 'ZZ'" in str(err.value)


# -- state: saved, and replayed from a recording --------------------------------------------------------
def session(rig: Rig) -> None:
    """Every tool once: pick, drag a ball up, pin the crate, zap a ball, replicate the other."""
    balls = [rig.entity("ball", i) for i in range(2)]
    crate = rig.entity("crate")
    rig.click(rig.pos(balls[0]))
    rig.choose("drag")
    rig.mouse.cursor = rig.pos(balls[0])
    rig.mouse.held.add("mouse_left")
    for k in range(30):
        rig.mouse.cursor = (8.0 + 0.03 * k, 0.5 + 0.05 * k)
        rig.step()
    rig.mouse.held.discard("mouse_left")
    rig.step(5)
    rig.choose("pin")
    rig.click(rig.pos(crate))
    rig.choose("zap")
    rig.click(rig.pos(balls[1]))
    rig.choose("replicate")
    rig.click(rig.pos(balls[0]))
    rig.mouse.cursor = None
    rig.step(120)


def test_a_tools_session_replays_to_the_same_digest(tmp_path):
    from popecs.config.game import ConfiguredGame
    from popecs.input import ReplaySource
    from popecs.tools import ToolsRecorder, recorded_with_tools, tools_plugin

    rig = Rig()
    recorder = ToolsRecorder(rig.mouse, game="toolbox", dt=rig.game.dt, seed=rig.world.seed)
    rig.game.input.source = recorder
    session(rig)
    assert tools_state(rig.world)["pinned"] and rig.world.entity_count() == 4
    digest = state_digest(rig.world)
    path = recorder.save(tmp_path / "session.rec")

    replay = ReplaySource.load(path, game="toolbox")
    assert recorded_with_tools(replay)
    again = ConfiguredGame(BOX, input_source=replay)
    tools_plugin(again)
    again.run_steps(replay.steps)
    assert state_digest(again.world) == digest

    plain = ConfiguredGame(BOX, input_source=ReplaySource.load(path, game="toolbox"))
    plain.run_steps(replay.steps)  # the same input without the tools: not the same game
    assert state_digest(plain.world) != digest


def test_the_command_line_replays_a_tools_recording_with_the_tools(tmp_path, capsys):
    import json

    from popecs.loop.cli import game_main
    from popecs.tools import ToolsRecorder

    rig = Rig()
    recorder = ToolsRecorder(rig.mouse, game="toolbox", dt=rig.game.dt, seed=rig.world.seed)
    rig.game.input.source = recorder
    session(rig)
    steps = rig.world.step_count
    rig.step(-steps % 2)  # the command line replays whole frames (2 steps at 60 fps)
    path = recorder.save(tmp_path / "session.rec")
    capsys.readouterr()
    assert game_main(BOX, ["--replay", str(path), "--json", "--quiet"], prog="box") == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["state_digest"] == state_digest(rig.world)


def test_the_tools_state_is_saved_and_loaded(rig, tmp_path):
    crate = rig.entity("crate")
    rig.choose("pin")
    rig.click(rig.pos(crate))
    data = rig.game.save_bytes()
    other = Rig()
    other.game.load_bytes(data)
    assert tools_state(other.world) == tools_state(rig.world)
    held = other.pos(crate)
    other.step(60)
    assert other.pos(crate) == held


def test_the_tool_survives_a_restart(rig):
    rig.choose("zap")
    rig.game.restart()
    rig.step()
    assert rig.state()["tool"] == "zap" and rig.state()["pinned"] == []
