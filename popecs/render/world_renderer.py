"""WorldRenderer: draws a world's columns (circles, polygons, MD2 critters) and a HUD through one camera.

This is the ECS glue of the renderers: it selects rows by sprite kind with
numpy, interpolates positions between the last two simulated states, and
hands whole columns to :class:`SpriteRenderer` and :class:`MD2Renderer`,
one draw call per batch kind and per MD2 model. The draw-call count stays
the same however many critters there are.
"""
from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from popecs.camera import Camera
from popecs.ecs.world import World
from popecs.physics.border import WorldShape, wrap_ghosts
from popecs.render.backdrop import Backdrop
from popecs.render.components import KIND_CODES
from popecs.render.hud import Hud
from popecs.render.md2_renderer import MD2Renderer, scale_for_radius
from popecs.render.sprites import PolygonMesh, SpriteRenderer
from popecs.render.stats import RenderStats

CIRCLE, POLYGON, MD2 = KIND_CODES["circle"], KIND_CODES["polygon"], KIND_CODES["md2"]


@dataclass
class ModelEntry:
    """One MD2 model the world's sprites use (index = the ``sprite_layer`` column), with its skin."""

    model: Any
    path: str
    skin: str = ""
    animations: Any = None  # popecs.render.animation.AnimationSet


def camera_for(world: World, viewport: tuple[int, int], *, zoom: float = 1.0, projection: str = "ortho",
               margin: float = 0.85, anchor: str = "auto") -> Camera:
    """A Pop viewer for ``world``: scrollers track along one axis only and rest the other at ``anchor``."""
    b = world.border
    axes = {WorldShape.RECT: "xy", WorldShape.XSCROLLER: "x", WorldShape.YSCROLLER: "y"}[world.shape]
    return Camera((b.xmin, b.ymin, b.xmax, b.ymax), viewport, zoom=zoom, track_axes=axes, track_fraction=margin,
                  projection="perspective" if projection == "perspective" else "orthographic", anchor=anchor)


class FlatMesh(PolygonMesh):
    """A polygon mesh drawn in one flat colour (no bevel shading toward the rim)."""

    def vertex_rows(self) -> np.ndarray:
        """(k, 3) float32 rows of x, y and a shade of 1 everywhere."""
        return np.column_stack([self.vertices, np.ones(len(self.vertices))]).astype(np.float32)


#: The ground in unit space: a square whose top edge is y = 0, placed at the ground line and scaled to cover
#: everything on screen below it (two triangles).
GROUND_MESH = FlatMesh(np.array([(-1, -1), (1, -1), (1, 0), (-1, 0)], np.float32),
                       np.array([(0, 1, 2), (0, 2, 3)], np.uint32))


def interpolated_positions(world: World, alpha: float) -> np.ndarray:
    """Positions blended between the previous and current step; wraps and teleports are not smeared."""
    cols = world.columns
    pos, prev = cols.pos, cols.prev_pos
    if alpha >= 1.0 or len(pos) == 0:
        return pos.copy()
    delta = pos - prev
    b = world.border
    jump = (np.abs(delta[:, 0]) > 0.5 * b.width) | (np.abs(delta[:, 1]) > 0.5 * b.height)
    out: np.ndarray = prev + delta * alpha
    if jump.any():
        out[jump] = pos[jump]
    return out


class WorldRenderer:
    """Draws one world into a surface (window or headless) each frame."""

    def __init__(self, surface: Any, world: World, camera: Camera, models: list[ModelEntry] | None = None, *,
                 background: tuple[float, ...] = (0.08, 0.09, 0.14), font_size: int = 22,
                 ground: tuple[float, ...] | None = None, view_turn: float = 0.6,
                 backdrop: Backdrop | None = None) -> None:
        self.surface = surface
        self.world = world
        self.camera = camera
        self.stats = RenderStats()
        ctx = surface.ctx
        self.sprites = SpriteRenderer(ctx, self.stats)
        self.md2 = MD2Renderer(ctx, self.stats)
        self.hud = Hud(ctx, self.stats, font_size=font_size)
        bg = tuple(float(c) for c in background)
        self.background = (*bg, 1.0) if len(bg) == 3 else bg
        self.backdrop = backdrop
        self.view_turn = float(view_turn)  # MD2 critters turn this far toward the viewer (radians)
        self.ground = None if ground is None else tuple(ground) + ((1.0,) if len(ground) == 3 else ())
        self.ground_line = world.border.ymin + 0.012 * world.border.height  # the top of the ground strip
        self.models = list(models or [])
        self.meshes = [self.md2.upload(m.model, m.skin or None, m.path) for m in self.models]

    def draw(self, alpha: float = 1.0) -> RenderStats:
        """Draw the world as it stands between its last two steps (``alpha``), then the HUD."""
        self.stats.begin_frame()
        surface, world = self.surface, self.world
        surface.use()
        self.camera.resize(*surface.size)
        surface.clear(self.background)
        if self.backdrop is not None:
            self.backdrop.draw(self.sprites, self.camera, floor=self.world.border.ymin)
        if self.ground is not None:
            self._draw_ground()
        cols = world.columns
        if len(cols):
            pos = interpolated_positions(world, alpha)
            radius = cols.radius * cols.sprite_scale
            # a wrapping body that straddles the border is drawn on both sides, as Pop did
            ghosts = wrap_ghosts(world.border, pos, cols.edge_x, cols.edge_y, float(radius.max()))
            pos, src = ghosts if ghosts is not None else (pos, np.arange(len(cols)))
            kind = cols.sprite_kind[src]
            self._draw_circles(pos, src, kind == CIRCLE)
            self._draw_polygons(pos, src, kind == POLYGON)
            self._draw_md2(pos, src, kind == MD2)
        self.hud.draw(surface.size)
        return self.stats

    def _draw_ground(self) -> None:
        """Ground from the ground line down to the bottom of the screen, across the whole view (one draw)."""
        view = self.camera.view_rect()
        if view.ymin >= self.ground_line:
            return
        # the unit square's top edge on the ground line, big enough to reach past every edge of the view
        size = max(view.width, self.ground_line - view.ymin) + 1.0
        self.sprites.draw_mesh(self.camera, GROUND_MESH, np.array([[view.center[0], self.ground_line]]),
                               np.array([size]), np.array([self.ground], np.float32), key="ground")

    # Each batch gets instance positions ``pos`` and, for every instance, the column row it shows (``src``).
    def _draw_circles(self, pos: np.ndarray, src: np.ndarray, mine: np.ndarray) -> None:
        idx = np.flatnonzero(mine)
        if len(idx):
            cols, rows = self.world.columns, src[idx]
            self.sprites.draw_circles(self.camera, pos[idx], cols.radius[rows] * cols.sprite_scale[rows],
                                      cols.color[rows], cols.heading[rows])

    @staticmethod
    def _batches(key: np.ndarray, src: np.ndarray,
                 mine: np.ndarray) -> Iterator[tuple[int, np.ndarray, np.ndarray]]:
        """(key value, instance indices, their column rows) for each value of ``key`` among ``mine``'s instances."""
        idx = np.flatnonzero(mine)
        if not len(idx):
            return
        values = key[src[idx]]
        for value in np.unique(values).tolist():
            sel = idx[values == value]
            yield int(value), sel, src[sel]

    def _draw_polygons(self, pos: np.ndarray, src: np.ndarray, mine: np.ndarray) -> None:
        cols = self.world.columns
        for sides, sel, rows in self._batches(cols.sprite_sides, src, mine):  # one draw per polygon shape
            self.sprites.draw_polygons(self.camera, sides, pos[sel], cols.radius[rows] * cols.sprite_scale[rows],
                                       cols.color[rows], cols.heading[rows])

    def _draw_md2(self, pos: np.ndarray, src: np.ndarray, mine: np.ndarray) -> None:
        if not self.meshes:
            return
        cols = self.world.columns
        for index, sel, rows in self._batches(cols.sprite_layer, src, mine):  # one draw per model
            entry, mesh = self.models[index], self.meshes[index]
            scale = cols.radius[rows] * cols.sprite_scale[rows] * scale_for_radius(entry.model, 1.0)
            fa, fb, blend = entry.animations.frames(cols.anim_state[rows], cols.anim_time[rows])
            heading = cols.heading[rows]
            yaw = heading + np.where(np.cos(heading) >= 0, -self.view_turn, self.view_turn)
            self.md2.draw(mesh, self.camera, pos[sel], yaw, scale, fa, fb, blend)

    def screenshot(self, path: str | Path) -> Path:
        """Save what was last drawn as a PNG."""
        saved: Path = self.surface.save_png(path)
        return saved

    def release(self) -> None:
        """Free GPU resources."""
        for mesh in self.meshes:
            mesh.release()
        self.sprites.release()
