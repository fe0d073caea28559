"""End to end under Xvfb: the cursor tools (``--tools``) driven by the real glfw mouse and keyboard, then replayed.

The tools' box world (``box.toml``) runs through the games' own command
line (``game_main`` with ``--tools --record-input``) in a real window. A
script, paced by the game's steps (never by sleeps), presses real keys and
buttons with xdotool and at each stage waits until the game has *done* it:
key 1 and a click on a ball select it (the tools' state in the world), key
2 and a press - move - release on that ball carry it to another point
(its body is there), key 4 and a click on the other ball zap it (the
entity is gone). The recorded inputs, replayed headless, turn the tools on
by themselves and reproduce the window run's state digest and tools state.
"""
from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from tests.key_script import xdotool
from tests.xvfb_helpers import assert_replays, play_in_window, script_between

pytestmark = [pytest.mark.xvfb, pytest.mark.fresh_process]

BOX = Path(__file__).with_name("box.toml")
TITLE = "popecs-tools-e2e"
DROP = (5.0, 6.0)        # where the drag carries the first ball (world units, inside the 20 x 10 box)
MAX_STEPS = 4_000        # a stalled script gives up after this many steps (a count of work, not time)



class ToolScript:
    """An input source between the recorder and the live controls: drives the tools stage by stage.

    Each stage is (what to send once, the condition on the game that ends
    it); the condition is checked every step against the world the tools
    act on, so the script waits for effects, not for time.
    """

    def __init__(self, source, game, on_done):
        from popecs.input import GlfwMouse

        self.source, self.game, self.on_done = source, game, on_done
        self.mouse = next(s for s in source.sources if isinstance(s, GlfwMouse))
        self.window = subprocess.run(["xdotool", "search", "--sync", "--name", TITLE], capture_output=True,
                                     text=True, timeout=120).stdout.split()[0]
        rows = game.prefab_rows("ball")
        self.balls = [int(game.world.columns.entity[r]) for r in rows]
        self.steps, self.done, self.stalled = 0, False, None
        self.seen: dict = {}
        self.actions: frozenset = frozenset()
        self._stages = iter(self._script())
        self._waiting = None
        self.stage = "start"

    # -- helpers the script uses ---------------------------------------------------
    def tools(self) -> dict:
        from popecs.tools import tools_state

        return tools_state(self.game.world) or {}

    def pos(self, entity: int) -> tuple[float, float]:
        x, y = self.game.world.body(entity).position
        return float(x), float(y)

    def point_at(self, world_xy) -> None:
        """Move the pointer over a world point (the window's camera converts it to a pixel)."""
        cam = self.mouse.camera
        assert cam is not None, "the window loop did not attach its camera to the mouse"
        px, py = cam.world_to_screen(tuple(world_xy))
        xdotool("mousemove", "--window", self.window, str(round(px)), str(round(py)))

    def cursor_near(self, world_xy, tol: float = 0.2):
        from popecs.input import InputState

        def near() -> bool:
            m = InputState.of(self.game.world).mouse
            return m is not None and abs(m[0] - world_xy[0]) <= tol and abs(m[1] - world_xy[1]) <= tol
        return near

    def _script(self):
        tap = self._tap
        # 1: pick, then a click on the first ball selects it
        yield from tap("1", "tool_pick", lambda: self.tools().get("tool") == "pick")
        ball = self.balls[0]
        at = self.pos(ball)
        self.point_at(at)
        yield "pointer over ball 1", self.cursor_near(at)
        yield from tap("button", "mouse_left", lambda: self.tools().get("selected") == ball)
        self.seen["selected"] = self.tools()["selected"]
        # 2: drag, then press on the ball, move, release: it is carried to DROP
        yield from tap("2", "tool_drag", lambda: self.tools().get("tool") == "drag")
        at = self.pos(ball)
        self.point_at(at)
        yield "pointer over ball 1 again", self.cursor_near(at)
        xdotool("mousedown", "1")
        yield "drag started", lambda: (self.tools().get("drag") or {}).get("entity") == ball
        self.point_at(DROP)
        # the ball's centre is the cursor plus the grab offset (under half a pixel here): close to DROP
        yield "ball carried", lambda: abs(self.pos(ball)[0] - DROP[0]) < 0.3 and abs(self.pos(ball)[1] - DROP[1]) < 0.3
        self.seen["carried"] = self.pos(ball)
        xdotool("mouseup", "1")
        yield "dropped", lambda: self.tools().get("drag") is None and "mouse_left" not in self.actions
        # 4: zap, then a click on the second ball deletes it
        yield from tap("4", "tool_zap", lambda: self.tools().get("tool") == "zap")
        other = self.balls[1]
        at = self.pos(other)
        self.point_at(at)
        yield "pointer over ball 2", self.cursor_near(at)
        yield from tap("button", "mouse_left", lambda: not self.game.world.exists(other))
        self.seen["zapped"] = other
        self.seen["ball_exists"] = self.game.world.exists(ball)

    def _tap(self, key: str, action: str, then):
        """Hold ``key`` (or the left button) until the game sees ``action``, release it, wait for ``then``."""
        xdotool("mousedown", "1") if key == "button" else xdotool("keydown", key)
        yield f"{action} seen", lambda: action in self.actions
        xdotool("mouseup", "1") if key == "button" else xdotool("keyup", key)
        yield f"{action} released", lambda: action not in self.actions
        yield f"after {action}", then

    # -- the input source ------------------------------------------------------------
    def sample(self, world):
        s = self.source.sample(world)
        self.steps += 1
        self.actions = frozenset(s.actions)
        if self.done:
            return s
        try:
            while self._waiting is None or self._waiting():
                self.stage, self._waiting = next(self._stages)
        except StopIteration:
            self._finish()
            return s
        if self.steps >= MAX_STEPS:
            self.stalled = (f"the tools script stalled at {self.stage!r} after {self.steps} steps "
                            f"(seen {self.seen}, tools {self.tools()}, last sample {s})")
            self._finish()
        return s

    def _finish(self):
        self.done = True
        self.on_done()


def test_the_tools_pick_drag_and_zap_with_the_real_mouse_and_replay(xvfb_display, tmp_path, monkeypatch, capsys):
    from popecs.config.game import ConfiguredGame
    from popecs.loop.cli import game_main
    from popecs.tools import recorded_with_tools, tools_plugin, tools_state

    config = tmp_path / "world.toml"
    config.write_text(BOX.read_text().replace('name = "toolbox"', f'name = "toolbox"\ntitle = "{TITLE}"', 1))
    recording, save = tmp_path / "inputs.json", tmp_path / "end.json"
    summary, script = play_in_window(
        monkeypatch, capsys,
        lambda: game_main(config, ["--size", "400x300", "--json", "--tools", "--record-input", str(recording),
                                   "--save", str(save)], prog="toolbox"),
        script_between(ToolScript), title=TITLE)
    assert script.done, script.stage
    seen = script.seen
    ball, other = script.balls
    assert seen["selected"] == ball                                   # 1 + click: picked
    assert seen["carried"] == pytest.approx(DROP, abs=0.3)            # 2 + drag: moved to where the cursor went
    assert seen["zapped"] == other and seen["ball_exists"]            # 4 + click: the other ball is gone
    loaded = ConfiguredGame(config)                                  # the --save file holds the tools' state
    tools_plugin(loaded)
    loaded.load(save)
    state = tools_state(loaded.world)
    assert state is not None, "the save file carries no tools state"
    assert (state["tool"], state["selected"], state["drag"]) == ("zap", ball, None)
    x, y = loaded.world.body(ball).position                          # let go, it falls straight down from there
    assert x == pytest.approx(DROP[0], abs=0.3) and y <= seen["carried"][1]

    def with_tools(replayed):
        assert recorded_with_tools(replayed.input.source), "the recording does not say it was made with the tools"
        tools_plugin(replayed)

    replayed = assert_replays(config, recording, "toolbox", summary, prepare=with_tools)
    assert not replayed.world.exists(other) and replayed.world.exists(ball)
    assert tools_state(replayed.world) == state
