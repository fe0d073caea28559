"""What the tools show over the game: the active tool, the selected body's panel, and rings round it and the pins.

:func:`panel_text` is the panel as text (entity id, prefab, position,
velocity, radius, mass, flags, then each component's fields), read from
the columns and the entity's esper components without changing either
(drawing never changes the simulation, so a recording still replays).
:class:`ToolsView` puts the text on the HUD and draws the rings: one
world-space ring per marked body (the selection, the pins; bounded by the
bodies picked by hand), after the world and its HUD.
"""
from __future__ import annotations

import dataclasses
import weakref
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from popecs.render.hud import BACKGROUND_PAD
from popecs.tools.actions import TOOL_ACTIONS, TOOL_HINT, TOOL_KEYS, TOOLS
from popecs.tools.system import ToolSystem, tools_state

if TYPE_CHECKING:
    import moderngl

    from popecs.render.world_renderer import WorldRenderer

#: HUD item keys of the tools' two texts
TOOL_LINE, PANEL = "tools_tool", "tools_panel"
#: colours of the rings (RGBA 0-1): the selected body, a pinned one
SELECTED_COLOR = (1.0, 0.85, 0.1, 1.0)
PINNED_COLOR = (0.2, 0.9, 1.0, 1.0)
#: the tools' text size on the HUD, pixels, and the dark box behind their texts (RGBA 0-255)
TEXT_SIZE = 15
BACKING = (10, 14, 24, 170)
#: the top of the tools' texts, pixels from the top (under the HUD's status and FPS lines)
TOP = 44
#: the longest line of the panel, in characters (a component with much data is cut short)
MAX_LINE = 72


def _number(value: Any) -> str:
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.4g}"
    return repr(value)


def _fields(comp: Any) -> str:
    """``Type a=1 b=2`` for a dataclass component (``Type`` for a tag), cut to :data:`MAX_LINE`."""
    name = type(comp).__name__
    if not dataclasses.is_dataclass(comp):
        return name
    parts = []
    for f in dataclasses.fields(comp):  # bounded by one component's fields
        value = getattr(comp, f.name)
        if isinstance(value, (tuple, list)) and all(isinstance(x, (int, float)) for x in value):
            shown = "(" + ", ".join(_number(x) for x in value) + ")"
        elif isinstance(value, (str, dict, set, frozenset, list, tuple)):
            shown = repr(value)
        else:
            shown = _number(value)
        parts.append(f"{f.name}={shown}")
    line = " ".join([name, *parts])
    return line if len(line) <= MAX_LINE else line[: MAX_LINE - 3] + "..."


def components_of(world: Any, entity: int) -> list[Any]:
    """``entity``'s esper components, row handles left out (reading them leaves a packed body packed)."""
    import esper

    from popecs.ecs.handles import HANDLE_TYPES

    world.activate()
    if not esper.entity_exists(entity):
        return []
    found: tuple[Any, ...] = esper.components_for_entity(entity)
    return [c for c in found if not isinstance(c, HANDLE_TYPES)]


def tool_line(tool: str, keys: Mapping[str, Sequence[str]] | None = None) -> str:
    """``Tools: 1 pick [2 drag] 3 pin ...`` (each tool with its key, the active one in brackets), then its hint."""
    keys = keys if keys is not None else TOOL_KEYS
    names = []
    for name in TOOLS:  # bounded by the five tools
        bound = keys.get(TOOL_ACTIONS[name], ())
        label = f"{bound[0]} {name}" if bound else name
        names.append(f"[{label}]" if name == tool else label)
    return "Tools: " + "  ".join(names) + f"\n{tool}: {TOOL_HINT.get(tool, '')}"


def panel_text(world: Any, entity: int, *, prefab_names: Sequence[str] | None = None,
               pinned: bool = False) -> str:
    """The selected body's panel: id, prefab, position, velocity, radius, mass, flags, then its components."""
    if entity < 0 or not world.exists(entity):
        return ""
    comps = components_of(world, entity)
    lines = []
    cols = world.columns
    try:
        row = world.row_of(entity)
    except Exception:  # noqa: BLE001 - an entity without a body: its components only
        row = -1
    head = f"#{entity}"
    if row >= 0 and prefab_names is not None and "prefab" in cols.names:
        index = int(cols.column("prefab")[row])
        if 0 <= index < len(prefab_names):
            head += f"  {prefab_names[index]}"
    if pinned:
        head += "  (pinned)"
    lines.append(head)
    if row >= 0:
        (x, y), (vx, vy) = cols.pos[row], cols.vel[row]
        lines.append(f"position {x:.3f}, {y:.3f}   velocity {vx:.3f}, {vy:.3f}")
        lines.append(f"radius {_number(cols.radius[row])}   mass {_number(cols.mass[row])}   "
                     f"bounciness {_number(cols.bounciness[row])}   max speed {_number(cols.max_speed[row])}")
        lines.append(f"fixed {_number(bool(cols.fixed[row]))}   heading {_number(cols.heading[row])}   "
                     f"age {_number(cols.age[row])}   lifetime {_number(cols.lifetime[row])}")
    lines.extend(_fields(c) for c in comps)  # bounded by one entity's components
    return "\n".join(lines)


_RING_SEGMENTS = 48
_RING_VERTEX = """
#version 330
uniform mat4 u_mvp;
uniform vec2 u_center;
uniform vec2 u_radii;    // inner, outer (world units)
in vec3 in_ring;         // (cos, sin, 0 inner / 1 outer)
void main() {
    float r = mix(u_radii.x, u_radii.y, in_ring.z);
    gl_Position = u_mvp * vec4(u_center + r * in_ring.xy, 0.0, 1.0);
}
"""
_RING_FRAGMENT = """
#version 330
uniform vec4 u_color;
out vec4 f_color;
void main() { f_color = u_color; }
"""


class RingDrawer:
    """World-space rings (a circle outline a few pixels wide) round given bodies: one small draw per ring."""

    def __init__(self, ctx: moderngl.Context) -> None:
        from popecs.render.shaders import compile_program

        self.ctx = ctx
        self.program = compile_program(ctx, "tools_ring", _RING_VERTEX, _RING_FRAGMENT)
        a = np.linspace(0.0, 2.0 * np.pi, _RING_SEGMENTS + 1)
        strip = np.empty((2 * len(a), 3), dtype=np.float32)
        strip[0::2, 0], strip[0::2, 1], strip[0::2, 2] = np.cos(a), np.sin(a), 0.0
        strip[1::2, 0], strip[1::2, 1], strip[1::2, 2] = np.cos(a), np.sin(a), 1.0
        self.buffer = ctx.buffer(strip.tobytes())
        self.vao = ctx.vertex_array(self.program, [(self.buffer, "3f", "in_ring")])

    def draw(self, camera: Any, centers: np.ndarray, radii: np.ndarray, color: Sequence[float],
             gap_px: float = 2.0, width_px: float = 3.0) -> int:
        """Rings round ``centers`` (N, 2) of bodies of ``radii``, ``gap_px`` outside them; returns the draws."""
        import moderngl

        from popecs.camera.viewer import gl_bytes
        from popecs.render.shaders import uniform

        px = camera.pixel_size()
        ctx = self.ctx
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND)
        uniform(self.program, "u_mvp").write(gl_bytes(camera.view_projection()))
        uniform(self.program, "u_color").value = tuple(float(c) for c in color)
        for (x, y), r in zip(np.asarray(centers, dtype=np.float64).tolist(), np.asarray(radii).tolist(), strict=True):
            uniform(self.program, "u_center").value = (x, y)
            uniform(self.program, "u_radii").value = (r + gap_px * px, r + (gap_px + width_px) * px)
            self.vao.render(moderngl.TRIANGLE_STRIP)
        return len(radii)

    def release(self) -> None:
        """Free the GPU objects."""
        self.vao.release()
        self.buffer.release()
        self.program.release()


class ToolsView:
    """The tools' HUD texts and rings for one game on one renderer (see :func:`tools_view`)."""

    def __init__(self, game: Any, renderer: WorldRenderer) -> None:
        self.game = game
        self.renderer = renderer
        self.rings: RingDrawer | None = None
        prefabs = getattr(game, "prefabs", None)
        self.prefab_names: list[str] | None = list(prefabs.names) if prefabs is not None else None
        bindings = getattr(getattr(game, "config", None), "key_bindings", None)
        self.keys: Mapping[str, Sequence[str]] = bindings.keys if bindings is not None else TOOL_KEYS

    def update_hud(self) -> None:
        """The tools and the active one (top right, under the FPS), and the selected body's panel below them."""
        state = tools_state(self.game.world)
        hud = self.renderer.hud
        if state is None:
            hud.remove(TOOL_LINE)
            hud.remove(PANEL)
            return
        w, _ = self.renderer.surface.size
        line = tool_line(state["tool"], self.keys)
        if state.get("note"):
            line += f"   ({state['note']})"
        hud.set_text(TOOL_LINE, line, (w - 14, TOP), size=TEXT_SIZE, anchor="rt", color=(255, 236, 160, 255),
                     background=BACKING)
        pinned = {e for e, _ in state["pinned"]}
        selected = int(state["selected"])
        text = panel_text(self.game.world, selected, prefab_names=self.prefab_names, pinned=selected in pinned)
        below = TOP + hud.text_size(line, TEXT_SIZE)[1] + 2 * BACKGROUND_PAD + 6  # under the tool lines
        hud.set_text(PANEL, text, (w - 14, below), size=TEXT_SIZE, anchor="rt", color=(235, 245, 255, 255),
                     background=BACKING if text else None)

    def marked(self) -> tuple[np.ndarray, np.ndarray]:
        """(rows of the selected body, rows of the pinned bodies) alive now."""
        state = tools_state(self.game.world)
        if state is None:
            return np.empty(0, np.intp), np.empty(0, np.intp)
        world = self.game.world
        selected = world.rows_of([int(state["selected"])], missing=-1)
        pinned = world.rows_of([e for e, _ in state["pinned"]], missing=-1)
        return selected[selected >= 0], pinned[pinned >= 0]

    def draw(self, alpha: float = 1.0) -> int:
        """Rings round the pinned bodies and the selection, where they are drawn at ``alpha``; returns the draws."""
        from popecs.render.world_renderer import interpolated_positions

        selected, pinned = self.marked()
        if not len(selected) and not len(pinned):
            return 0
        renderer = self.renderer
        if self.rings is None:
            self.rings = RingDrawer(renderer.surface.ctx)
        renderer.surface.use()
        world = self.game.world
        size = world.columns.radius * world.columns.sprite_scale if "sprite_scale" in world.columns.names \
            else world.columns.radius
        draws = 0
        for rows, color, gap in ((pinned, PINNED_COLOR, 1.0), (selected, SELECTED_COLOR, 5.0)):
            if len(rows):
                made = self.rings.draw(renderer.camera, interpolated_positions(world, alpha, rows),
                                       np.maximum(size[rows], world.columns.radius[rows]), color, gap_px=gap)
                for _ in range(made):  # bounded by the bodies marked by hand
                    renderer.stats.record("tools", 1)
                draws += made
        return draws


_VIEWS: weakref.WeakKeyDictionary[Any, ToolsView] = weakref.WeakKeyDictionary()


def tools_view(game: Any, renderer: WorldRenderer) -> ToolsView | None:
    """The :class:`ToolsView` of ``game`` on ``renderer`` (made once), or None when the game has no tools."""
    if game.get_system(ToolSystem) is None:
        return None
    view = _VIEWS.get(renderer)
    if view is None or view.game is not game:
        view = _VIEWS[renderer] = ToolsView(game, renderer)
    return view
