"""Shared pieces of the cursor tools' tests (imported as ``tools_helpers``): the test box world and a scripted mouse.

The mouse follows the contract of popecs.input's mouse source: buttons are
the actions ``mouse_left`` ..., the cursor's world position the axes
``mouse_x`` / ``mouse_y``, and ``mouse_in`` is 1 while it is over the window.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

from popecs.config.game import ConfiguredGame
from popecs.input import InputSample

BOX = Path(__file__).with_name("box.toml")


class Mouse:
    """A scripted input source: the keys and buttons held and where the cursor is, changed by the test."""

    def __init__(self) -> None:
        self.held: set[str] = set()
        self.cursor: tuple[float, float] | None = None

    def sample(self, world: Any) -> InputSample:
        axes = {}
        if self.cursor is not None:
            axes = {"mouse_x": self.cursor[0], "mouse_y": self.cursor[1], "mouse_in": 1.0}
        return InputSample.of(self.held, axes)


class Rig:
    """A box game with a scripted mouse, and helpers that click, hold and choose tools step by step."""

    def __init__(self, tools: bool = True) -> None:
        from popecs.tools import tools_plugin

        self.mouse = Mouse()
        self.game = ConfiguredGame(BOX, input_source=self.mouse)
        self.tools = tools_plugin(self.game) if tools else None

    @property
    def world(self) -> Any:
        return self.game.world

    def entity(self, prefab: str, index: int = 0) -> int:
        rows = self.game.prefab_rows(prefab)
        return int(self.world.columns.entity[rows[index]])

    def pos(self, entity: int) -> tuple[float, float]:
        x, y = self.world.columns.pos[self.world.row_of(entity)]
        return float(x), float(y)

    def step(self, count: int = 1) -> None:
        self.game.run_steps(count)

    def choose(self, tool: str) -> None:
        """Tap the tool's key for one step."""
        self.mouse.held.add(f"tool_{tool}")
        self.step()
        self.mouse.held.discard(f"tool_{tool}")

    def click(self, at: tuple[float, float]) -> None:
        """Move to ``at``, press the left button for one step, let go on the next."""
        self.mouse.cursor = at
        self.mouse.held.add("mouse_left")
        self.step()
        self.mouse.held.discard("mouse_left")
        self.step()

    def state(self) -> dict[str, Any]:
        from popecs.tools import tools_state

        state = tools_state(self.world)
        assert state is not None
        return state
