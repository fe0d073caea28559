"""ToolSystem: Pop's cursor tools (pick, drag, pin, zap, replicate), run inside the fixed step from its input.

The tools read this step's :class:`~popecs.input.state.InputState` (the
tool keys, the left mouse button, the cursor's world position) and keep
their state as plain data in ``world.resources["tools"]``, so a session
with tools is part of save files and of the state digest, and its input
recording replays to the same digest. A game without the plugin has no
tools state and no tools system: it pays nothing.

State: ``tool`` (the active tool), ``selected`` (the picked entity, -1:
none), ``drag`` (the body being carried: its entity, grab offset and its
own ``fixed`` flag, or None), ``pinned`` (``[entity, own fixed flag]``
pairs) and ``note`` (what the last click did, for the panel).
"""
from __future__ import annotations

from typing import Any

import numpy as np

from popecs.ecs import priorities
from popecs.ecs.components import Player
from popecs.ecs.system import System
from popecs.ecs.validate import EDGE_NAMES
from popecs.input.state import InputState
from popecs.tools.actions import CLICK, MOUSE_IN, MOUSE_X, MOUSE_Y, TOOL_ACTIONS, TOOLS
from popecs.tools.picking import pick_row

#: the key of the tools' state in ``world.resources``
RESOURCE = "tools"

#: the edge code of the "wrap" strategy (the edge_x / edge_y columns)
WRAP = EDGE_NAMES.index("wrap")

#: how far beside the original (in its radii, centre to centre) a replica is put
REPLICA_SPACING = 2.1


def fresh_state(tool: str = "pick") -> dict[str, Any]:
    """The tools' state with nothing selected, dragged or pinned."""
    return {"tool": tool, "selected": -1, "drag": None, "pinned": [], "note": ""}


def tools_state(world: Any) -> dict[str, Any] | None:
    """The tools' state in ``world`` (None when the game has no tools)."""
    state = world.resources.get(RESOURCE)
    return state if isinstance(state, dict) else None


class ToolSystem(System):
    """Turns the tool keys and left clicks of each step into picks, drags, pins, zaps and replicas.

    Runs right after the input is sampled (before listeners, forces and
    motion): a dragged or pinned body is made ``fixed`` for the step, so
    integration leaves it where the tool put it and collisions treat it
    as immovable (a carried body shoves others aside); a drag sets the
    body's velocity to the cursor's, so letting go throws it (Pop's
    ``v = dpos / dt``). Picking is one vectorised nearest-hit over the
    position and radius columns (:func:`popecs.tools.picking.pick_row`).
    ``slop`` widens every body's clickable disc by that many world units.
    """

    priority = priorities.INPUT - 10

    def __init__(self, world: Any, *, slop: float = 0.0) -> None:
        super().__init__(world)
        if not (np.isfinite(slop) and slop >= 0):
            raise ValueError(f"ToolSystem slop must be a finite number >= 0, got {slop!r}")
        self.slop = float(slop)
        self._tool = "pick"  # kept across a restart (which clears the world's resources)
        self._tool = self.state["tool"]  # the state of a loaded save, or a fresh one from now on

    @property
    def state(self) -> dict[str, Any]:
        """The tools' state in the world (made fresh, with the last tool, when absent)."""
        state = tools_state(self.world)
        if state is None:
            state = self.world.resources[RESOURCE] = fresh_state(self._tool)
        return state

    # -- the step -----------------------------------------------------------------
    def process(self, dt: float) -> None:
        """Choose the tool, then act on this step's click, carry the dragged body and hold the pinned ones."""
        world = self.world
        state = self.state
        inp = InputState.of(world)
        self._forget_dead(state)
        for tool in TOOLS:  # bounded by the five tools
            if inp.pressed(TOOL_ACTIONS[tool]) and state["tool"] != tool:
                self._end_drag(state)
                state["tool"] = tool
                state["note"] = ""
        self._tool = state["tool"]
        cursor = self.cursor(inp)
        if inp.pressed(CLICK) and cursor is not None:
            self._click(state, cursor)
        if state["drag"] is not None:
            if inp.is_down(CLICK):
                self._carry(state, cursor, dt)
            else:
                self._end_drag(state)
        self._hold_pinned(state)

    @staticmethod
    def cursor(inp: InputState) -> tuple[float, float] | None:
        """The cursor's world position this step, or None while it is outside the window."""
        if inp.axis(MOUSE_IN) <= 0.0:
            return None
        return inp.axis(MOUSE_X), inp.axis(MOUSE_Y)

    def pick(self, point: tuple[float, float]) -> int:
        """The entity under ``point`` (nearest centre among the bodies there), or -1."""
        cols = self.world.columns
        b = self.world.border
        wrap = (cols.edge_x == WRAP, cols.edge_y == WRAP)  # wrapping bodies are drawn across the edge too
        row = pick_row(cols.pos, cols.radius, point, slop=self.slop, wrap=wrap, size=(b.width, b.height))
        return -1 if row < 0 else int(cols.entity[row])

    # -- clicks ---------------------------------------------------------------------
    def _click(self, state: dict[str, Any], cursor: tuple[float, float]) -> None:
        entity = self.pick(cursor)
        tool = state["tool"]
        if entity < 0:
            if tool == "pick":
                state["selected"] = -1
                state["note"] = ""
            return
        world = self.world
        is_player = world.try_component(entity, Player) is not None
        if tool == "zap":
            if is_player:
                state["note"] = f"#{entity} is the player: zap never deletes it"
                return
            world.delete_later(entity)
            self._unpin(state, entity)
            if state["selected"] == entity:
                state["selected"] = -1
            state["note"] = f"zapped #{entity}"
            return
        state["selected"] = entity
        if tool == "pick":
            state["note"] = f"picked #{entity}"
        elif tool == "drag":
            self._start_drag(state, entity, cursor)
        elif tool == "pin":
            if self._unpin(state, entity):
                state["note"] = f"unpinned #{entity}"
            else:
                row = world.row_of(entity)
                state["pinned"].append([entity, bool(world.columns.fixed[row])])
                world.columns.vel[row] = 0.0
                state["note"] = f"pinned #{entity}"
        elif tool == "replicate":
            if is_player:
                state["note"] = f"#{entity} is the player: replicate never copies it"
                return
            self.replicate([entity])
            state["note"] = f"replicated #{entity}"

    # -- drag -----------------------------------------------------------------------
    def _start_drag(self, state: dict[str, Any], entity: int, cursor: tuple[float, float]) -> None:
        cols = self.world.columns
        row = self.world.row_of(entity)
        offset = cols.pos[row] - np.asarray(cursor)
        state["drag"] = {"entity": entity, "offset": [float(offset[0]), float(offset[1])],
                         "fixed": bool(cols.fixed[row])}
        cols.fixed[row] = True
        state["note"] = f"dragging #{entity}"

    def _carry(self, state: dict[str, Any], cursor: tuple[float, float] | None, dt: float) -> None:
        """Put the dragged body at the cursor (inside the border), its velocity the cursor's."""
        drag = state["drag"]
        cols = self.world.columns
        row = self.world.row_of(drag["entity"])
        cols.fixed[row] = True
        if cursor is None:  # the cursor left the window: the body waits where it is
            cols.vel[row] = 0.0
            return
        b, r = self.world.border, float(cols.radius[row])
        x = float(cursor[0]) + drag["offset"][0]
        y = float(cursor[1]) + drag["offset"][1]
        x = min(max(x, b.xmin + r), b.xmax - r) if b.width > 2 * r else b.center[0]
        y = min(max(y, b.ymin + r), b.ymax - r) if b.height > 2 * r else b.center[1]
        old = cols.pos[row].copy()
        cols.pos[row] = (x, y)
        cols.vel[row] = (cols.pos[row] - old) / dt if dt > 0 else 0.0

    def _end_drag(self, state: dict[str, Any]) -> None:
        """Let go: the body gets its own ``fixed`` flag back (a pinned one stays pinned and still)."""
        drag = state["drag"]
        if drag is None:
            return
        state["drag"] = None
        entity = drag["entity"]
        if not self.world.exists(entity):
            return
        row = self.world.row_of(entity)
        self.world.columns.fixed[row] = bool(drag["fixed"])
        if self._is_pinned(state, entity):
            self.world.columns.vel[row] = 0.0
        state["note"] = f"dropped #{entity}"

    # -- pin ------------------------------------------------------------------------
    @staticmethod
    def _is_pinned(state: dict[str, Any], entity: int) -> bool:
        return any(e == entity for e, _ in state["pinned"])  # bounded by the bodies pinned by hand

    def _unpin(self, state: dict[str, Any], entity: int) -> bool:
        """Unpin ``entity`` (its own ``fixed`` flag back); whether it was pinned."""
        for i, (e, own_fixed) in enumerate(state["pinned"]):  # bounded by the bodies pinned by hand
            if e == entity:
                del state["pinned"][i]
                if self.world.exists(entity):
                    self.world.columns.fixed[self.world.row_of(entity)] = bool(own_fixed)
                return True
        return False

    def _hold_pinned(self, state: dict[str, Any]) -> None:
        """Every pinned body fixed and still (whatever rules or listeners did to it), in one gather."""
        if not state["pinned"]:
            return
        cols = self.world.columns
        rows = self.world.rows_of([e for e, _ in state["pinned"]], missing=-1)
        rows = rows[rows >= 0]
        cols.fixed[rows] = True
        cols.vel[rows] = 0.0

    def _forget_dead(self, state: dict[str, Any]) -> None:
        """Drop the selection, drag and pins of entities that are gone (zapped, died, a restart)."""
        exists = self.world.exists
        if state["selected"] >= 0 and not exists(state["selected"]):
            state["selected"] = -1
        if state["drag"] is not None and not exists(state["drag"]["entity"]):
            state["drag"] = None
        if state["pinned"]:
            state["pinned"] = [pair for pair in state["pinned"] if exists(pair[0])]

    # -- replicate --------------------------------------------------------------------
    def replicate(self, entities: Any) -> None:
        """Queue a copy of each of ``entities`` beside it (made at this step's flush), through the bulk spawn path.

        A copy has the original's components (deep copies: its prefab,
        tags, health, listener state ...) and column values (size, mass,
        colour, layers, forces, velocity ...), its age 0, its position
        ``REPLICA_SPACING`` radii to the right (to the left where the border
        is too near), and its own ``fixed`` flag (not the pin's).
        """
        import copy

        import esper

        from popecs.ecs.body import BodySpec
        from popecs.ecs.handles import HANDLE_TYPES

        world = self.world
        ids = np.asarray(entities, dtype=np.int64).reshape(-1)
        if not len(ids):
            return
        rows = world.rows_of(ids)
        cols = world.columns
        values = {name: np.array(cols.column(name)[rows]) for name in cols.names}
        state = tools_state(world) or fresh_state()
        own_fixed = {e: f for e, f in state["pinned"]}
        if state["drag"] is not None:
            own_fixed[state["drag"]["entity"]] = state["drag"]["fixed"]
        values["fixed"] = np.array([own_fixed.get(int(e), bool(f)) for e, f in zip(ids, values["fixed"], strict=True)])
        pos = values["pos"]
        step = REPLICA_SPACING * values["radius"]
        b = world.border
        right = pos[:, 0] + step
        x = np.where(right + values["radius"] <= b.xmax, right, pos[:, 0] - step)
        values["pos"] = values["prev_pos"] = np.column_stack([x, pos[:, 1]])
        values["age"] = np.zeros(len(ids))
        world.activate()
        handles = tuple(HANDLE_TYPES)
        comps: list[list[Any]] = []
        for e in ids.tolist():  # bounded by the bodies clicked (one per click)
            found: tuple[Any, ...] = esper.components_for_entity(int(e))
            comps.append([copy.deepcopy(c) for c in found if not isinstance(c, handles)])
        world.spawn_many_later(len(ids), comps, body=BodySpec(), columns=values)


def tools_plugin(game: Any, *, slop: float = 0.0) -> ToolSystem:
    """Add the cursor tools to ``game`` (any :class:`~popecs.loop.game.Game` with an input system); returns them."""
    system: ToolSystem = game.add_system(ToolSystem(game.world, slop=slop))
    return system
