"""WorldRenderer: draws a world's columns (circles, polygons, composites, bubbles, images, MD2) and a HUD.

This is the ECS glue of the renderers: it selects rows by sprite kind with
numpy, interpolates positions between the last two simulated states, and
hands whole columns to :class:`SpriteRenderer` and :class:`MD2Renderer`,
one draw call per batch kind: circles, each polygon shape, every composite
sprite's parts together, bubbles, each sprite sheet and each MD2 model. The
draw-call count stays the same however many critters there are.

Composite, image and bubble sprites show an entry of a
:class:`~popecs.render.sprite_book.SpriteBook` (their ``sprite_layer``).
Rows that turn with their heading (``sprite_rotate``, or their kind's way)
are drawn at the heading interpolated between the last two steps, the
short way round; flipbooks show the cell of their age at the drawn moment.

Only what can show is packed (:func:`visible_instances`): a few bulk
comparisons over all rows pick the bodies whose drawn extent (radius times
sprite scale, or an MD2 model's furthest vertex) plus a margin reaches into
the view anywhere between their last two positions, and the wrapping
bodies near an edge whose ghost might; interpolation, ghosts and packing
then run on those rows only. Per-model constants (the MD2 scale and reach)
are computed once, when the renderer is made.
"""
from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from popecs.camera import Camera
from popecs.ecs.world import World
from popecs.physics.border import WRAP, WorldShape, wrap_ghosts
from popecs.render.backdrop import Backdrop
from popecs.render.components import KIND_CODES
from popecs.render.hud import Hud
from popecs.render.md2_renderer import MD2Renderer, scale_for_radius
from popecs.render.sprite_book import Flipbook, SpriteBook, drawn_headings, expand_parts, image_size, kind_turns
from popecs.render.sprites import PolygonMesh, SheetTexture, SpriteRenderer
from popecs.render.stats import RenderStats

CIRCLE, POLYGON, MD2 = KIND_CODES["circle"], KIND_CODES["polygon"], KIND_CODES["md2"]
COMPOSITE, IMAGE, BUBBLE = KIND_CODES["composite"], KIND_CODES["image"], KIND_CODES["bubble"]
PICTURES = (IMAGE, KIND_CODES["texture"])  # drawn from a sprite sheet (a texture is a sheet of one cell)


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


def interpolated_positions(world: World, alpha: float, rows: np.ndarray | None = None) -> np.ndarray:
    """Positions blended between the previous and current step; wraps and teleports are not smeared.

    ``rows`` limits the work to those column rows (in that order); None means every row.
    """
    cols = world.columns
    if rows is None:
        pos, prev = cols.pos, cols.prev_pos
    else:  # np.take: a row gather several times faster than fancy indexing
        pos, prev = np.take(cols.pos, rows, axis=0), np.take(cols.prev_pos, rows, axis=0)
    if alpha >= 1.0 or len(pos) == 0:
        return pos.copy()
    delta = pos - prev
    b = world.border
    jump = (np.abs(delta[:, 0]) > 0.5 * b.width) | (np.abs(delta[:, 1]) > 0.5 * b.height)
    out: np.ndarray = prev + delta * alpha
    if jump.any():
        out[jump] = pos[jump]
    return out


def model_reach(model: Any, offset: np.ndarray, scale: float) -> float:
    """World distance from a drawn MD2 instance's position to its furthest vertex over all frames, per unit scale.

    ``offset`` is the model-space centring the renderer adds; ``scale`` the model units per unit radius.
    Blended poses lie between two frames' vertices, and the yaw turns without stretching, so this bounds them.
    """
    positions = np.asarray(model.positions, dtype=np.float64)
    if positions.size == 0:
        return 0.0
    return float(np.sqrt((((positions + np.asarray(offset, np.float64)) ** 2).sum(axis=-1)).max()) * scale)


@dataclass
class InstanceSet:
    """What one frame draws: instance positions, the column row each shows (ghosts repeat a row), and its reach."""

    pos: np.ndarray
    src: np.ndarray
    reach: np.ndarray = field(default_factory=lambda: np.zeros(0))


def visible_instances(world: World, view: Any, alpha: float, extent: np.ndarray, margin: float) -> InstanceSet:
    """The instances (bodies and wrap ghosts) whose drawn extent reaches into ``view`` (a Rect of the z = 0 plane).

    ``extent`` is each row's drawn half-size in world units (radius times sprite scale, larger for MD2
    models); ``margin`` world units are added around the view. Instances keep the order a full pack gives
    (rows ascending, then ghosts), so what is drawn is what drawing everything would show.

    A coarse pass over all rows (x only, with the largest reach) picks candidates whose path since the
    last step comes near the view; wrapping bodies near an edge join them only when the view is close
    enough to the border for a ghost to show. Interpolation, ghosts and the exact per-row test then run
    on the candidates alone.
    """
    cols, b = world.columns, world.border
    x0, y0, x1, y1 = view.xmin, view.ymin, view.xmax, view.ymax
    if not len(cols):
        return InstanceSet(np.zeros((0, 2)), np.zeros(0, np.intp), np.zeros(0))
    widest = float(extent.max())
    big = widest + margin
    px = cols.pos[:, 0]
    if alpha >= 1.0:
        near = (px >= x0 - big) & (px <= x1 + big)
    else:  # the drawn position lies between the last two (or is the newest, after a jump)
        qx = cols.prev_pos[:, 0]
        near = (np.maximum(px, qx) >= x0 - big) & (np.minimum(px, qx) <= x1 + big)
    # a ghost lands just outside the border: it can show only when the view comes that close to it
    ghostly = x0 - big <= b.xmin or x1 + big >= b.xmax or y0 - big <= b.ymin or y1 + big >= b.ymax
    if ghostly:
        wraps = (cols.edge_x == WRAP) | (cols.edge_y == WRAP)
        ghostly = bool(wraps.any())
    if ghostly:
        pos = cols.pos
        lo, hi = (pos, pos) if alpha >= 1.0 else (np.minimum(cols.prev_pos, pos), np.maximum(cols.prev_pos, pos))
        edge = ((lo[:, 0] < b.xmin + big) | (hi[:, 0] > b.xmax - big)
                | (lo[:, 1] < b.ymin + big) | (hi[:, 1] > b.ymax - big))
        near |= wraps & edge
    rows = np.flatnonzero(near)
    ipos = interpolated_positions(world, alpha, rows)
    src = rows
    if ghostly and len(rows):
        ghosts = wrap_ghosts(b, ipos, cols.edge_x[rows], cols.edge_y[rows], float(extent[rows].max()))
        if ghosts is not None:
            ipos, local = ghosts
            src = rows[local]
    r = np.take(extent, src) + margin
    keep = (ipos[:, 0] >= x0 - r) & (ipos[:, 0] <= x1 + r) & (ipos[:, 1] >= y0 - r) & (ipos[:, 1] <= y1 + r)
    if not keep.all():
        ipos, src, r = ipos[keep], src[keep], r[keep]
    return InstanceSet(ipos, src, r)


@dataclass
class Batch:
    """One draw call, packed: the renderer (``kind``), its key (polygon sides or model index) and instance arrays.

    ``sizes`` are radii (circles, polygons) or MD2 scales; ``headings`` rotations or MD2 yaws; ``frames``
    the MD2 (frame_a, frame_b, blend); ``largest`` the radius a circle batch is planned for; ``layers``
    each composite's book entry, ``cells`` each image's sheet cell, ``widths`` each bubble's ring width
    (a fraction of its radius).
    """

    kind: str
    key: int
    pos: np.ndarray
    sizes: np.ndarray
    colors: np.ndarray | None
    headings: np.ndarray
    frames: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    largest: float | None = None
    layers: np.ndarray | None = None
    cells: np.ndarray | None = None
    widths: np.ndarray | None = None
    torso: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None  # md3: the torso clock's frames (legs: frames)


class WorldRenderer:
    """Draws one world into a surface (window or headless) each frame.

    ``book`` holds the composite, image and bubble entries the world's sprites show; ``step`` is the
    simulation step in seconds (flipbooks then play at the interpolated moment, not the last step's).
    """

    def __init__(self, surface: Any, world: World, camera: Camera, models: list[ModelEntry] | None = None, *,
                 background: tuple[float, ...] = (0.08, 0.09, 0.14), font_size: int = 22,
                 ground: tuple[float, ...] | None = None, view_turn: float = 0.6,
                 backdrop: Backdrop | None = None, cull: bool = True, cull_margin: float = 0.5,
                 book: SpriteBook | None = None, step: float = 0.0, players: list[Any] | None = None) -> None:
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
        self.cull = bool(cull)  # pack only what reaches into the view (False: every row, every frame)
        self.cull_margin = float(cull_margin)  # world units kept around the view
        # per-model constants, once: model units per unit radius, and the furthest vertex per unit radius
        scales = [scale_for_radius(m.model, 1.0) for m in self.models]
        self.model_scales = np.array(scales or [1.0])
        self.model_reach = np.array([model_reach(m.model, mesh.offset, k) for m, mesh, k in
                                     zip(self.models, self.meshes, scales, strict=True)] or [1.0])
        self.book = book if book is not None else SpriteBook()
        self.step = float(step)
        self.sheets = [self._sheet(f) for f in self.book.flipbooks]  # once: the pictures on the GPU
        self.md3: Any = None  # popecs.render.md3_world.MD3Layer: the MD3 players (``players``: PlayerEntry list)
        if players:
            from popecs.render.md3_world import MD3Layer
            self.md3 = MD3Layer(ctx, self.stats, players, self.view_turn)

    def _sheet(self, flipbook: Flipbook) -> SheetTexture:
        from PIL import Image

        grid = flipbook.grid(image_size(flipbook.path))
        with Image.open(flipbook.path) as img:
            return SheetTexture(self.surface.ctx, img, grid)

    def draw(self, alpha: float = 1.0) -> RenderStats:
        """Draw the world as it stands between its last two steps (``alpha``), then the HUD."""
        self.stats.begin_frame()
        surface = self.surface
        surface.use()
        self.camera.resize(*surface.size)
        surface.clear(self.background)
        if self.backdrop is not None:
            self.backdrop.draw(self.sprites, self.camera, floor=self.world.border.ymin)
        if self.ground is not None:
            self._draw_ground()
        for batch in self.pack(alpha):  # bounded by the batch kinds: shapes, sheets, MD2 models
            self._draw_batch(batch)
        self.hud.draw(surface.size)
        return self.stats

    def extents(self) -> np.ndarray:
        """Each row's drawn half-size in world units: radius times sprite scale, times the model's reach for MD2."""
        return self._extents(self.world.columns.radius * self.world.columns.sprite_scale)

    def _extents(self, size: np.ndarray) -> np.ndarray:
        cols = self.world.columns
        extent = size.astype(np.float64)  # a copy: MD2 rows and composites grow below
        if self.book.composites:
            comp = np.flatnonzero(cols.sprite_kind == COMPOSITE)
            if len(comp):
                reach = self.book.composite_reach()
                extent[comp] *= reach[np.clip(cols.sprite_layer[comp], 0, len(reach) - 1)]
        if self.book.flipbooks:
            extent[np.isin(cols.sprite_kind, PICTURES)] *= np.sqrt(2.0)  # a turned picture's corner
        if self.models:
            md2 = np.flatnonzero(cols.sprite_kind == MD2)
            if len(md2):
                reach = self.model_reach
                if self.camera.projection == "perspective":
                    # a vertex nearer the eye than z = 0 shows further out: grow by the view's half-size / eye height
                    reach = reach * (1.0 + max(self.camera.half_extents()) / self.camera.distance())
                layer = np.clip(cols.sprite_layer[md2], 0, len(reach) - 1)
                extent[md2] *= np.maximum(reach[layer], 1.0)
        if self.md3 is not None:
            growth = 1.0 + max(self.camera.half_extents()) / self.camera.distance() \
                if self.camera.projection == "perspective" else 1.0
            self.md3.grow(extent, cols, growth)
        return extent

    def instances(self, alpha: float = 1.0, extent: np.ndarray | None = None) -> InstanceSet:
        """This frame's instances: positions at ``alpha`` and their rows, culled to the view unless ``cull`` is off.

        ``extent`` is :meth:`extents` when the caller has it already.
        """
        world = self.world
        extent = self.extents() if extent is None else extent
        if self.cull:
            return visible_instances(world, self.camera.view_rect(), alpha, extent, self.cull_margin)
        pos = interpolated_positions(world, alpha)
        # a wrapping body that straddles the border is drawn on both sides, as Pop did
        ghosts = wrap_ghosts(world.border, pos, world.columns.edge_x, world.columns.edge_y, float(extent.max()))
        pos, src = ghosts if ghosts is not None else (pos, np.arange(len(world.columns)))
        return InstanceSet(pos, src, extent[src])

    def pack(self, alpha: float = 1.0) -> list[Batch]:
        """This frame's draw calls, packed: circles, then one batch per polygon shape, then one per MD2 model.

        All the per-frame Python work of drawing the world happens here, in bulk
        over the instances in view; :meth:`draw` only hands the batches to the GL renderers.
        """
        cols = self.world.columns
        if not len(cols):
            return []
        size = cols.radius * cols.sprite_scale
        shown = self.instances(alpha, self._extents(size))
        pos, src = shown.pos, shown.src
        kind = np.take(cols.sprite_kind, src)
        turns = kind_turns(kind, np.take(cols.sprite_rotate, src))
        rot = np.zeros(len(src))
        turning = np.flatnonzero(turns)
        if len(turning):  # the drawn heading of what turns with it, between the last two steps
            rows = src[turning]
            rot[turning] = drawn_headings(cols.heading[rows], cols.prev_heading[rows], alpha)
        batches: list[Batch] = []
        circles = np.flatnonzero(kind == CIRCLE)
        if len(circles):
            rows = np.take(src, circles)
            # plan the batch for the largest circle of the world, culled or not: the same pixels either way
            largest = float(np.where(cols.sprite_kind == CIRCLE, size, 0.0).max())
            batches.append(Batch("circle", 0, np.take(pos, circles, axis=0), np.take(size, rows),
                                 np.take(cols.color, rows, axis=0), np.take(cols.heading, rows), largest=largest))
        for sides, sel, rows in self._batches(cols.sprite_sides, src, kind == POLYGON):  # one draw per shape
            batches.append(Batch("polygon", sides, pos[sel], size[rows], cols.color[rows], rot[sel]))
        batches += self._book_batches(alpha, kind, src, pos, size, rot)
        if self.md3 is not None:  # one batch per MD3 player in view
            batches += self.md3.batches(cols, kind, src, pos, size)
        if self.meshes:
            for index, sel, rows in self._batches(cols.sprite_layer, src, kind == MD2):  # one draw per model
                anims = self.models[index].animations
                heading = cols.heading[rows]
                yaw = heading + np.where(np.cos(heading) >= 0, -self.view_turn, self.view_turn)
                batches.append(Batch("md2", index, pos[sel], size[rows] * self.model_scales[index], None, yaw,
                                     frames=anims.frames(cols.anim_state[rows], cols.anim_time[rows])))
        return batches

    def _book_batches(self, alpha: float, kind: np.ndarray, src: np.ndarray, pos: np.ndarray, size: np.ndarray,
                      rot: np.ndarray) -> list[Batch]:
        """The composite batch (every composite's parts: one draw), the bubbles, then one batch per sheet."""
        cols, book, out = self.world.columns, self.book, []
        if book.composites:
            sel = np.flatnonzero(kind == COMPOSITE)
            if len(sel):
                rows = src[sel]
                layers = np.clip(cols.sprite_layer[rows], 0, len(book.composites) - 1).astype(np.intp)
                out.append(Batch("composite", 0, pos[sel], size[rows], cols.color[rows], rot[sel], layers=layers))
        sel = np.flatnonzero(kind == BUBBLE)
        if len(sel):
            rows = src[sel]
            widths = np.array(book.bubbles or [0.15])
            layer = np.clip(cols.sprite_layer[rows], 0, len(widths) - 1)
            out.append(Batch("bubble", 0, pos[sel], size[rows], cols.color[rows], rot[sel], widths=widths[layer]))
        while len(self.sheets) < len(book.flipbooks):  # a look added since (by a rules module): its picture, once
            self.sheets.append(self._sheet(book.flipbooks[len(self.sheets)]))
        if self.sheets:
            lag = (1.0 - min(max(alpha, 0.0), 1.0)) * self.step  # the drawn moment is this long before the last step
            pictures = np.isin(kind, PICTURES)
            for index, sel, rows in self._batches(cols.sprite_layer, src, pictures):  # one draw per sheet
                if index >= len(self.sheets):
                    continue
                cells = book.flipbooks[index].frame_at(cols.age[rows] - lag, self.sheets[index].cells)
                out.append(Batch("image", index, pos[sel], size[rows], cols.color[rows], rot[sel], cells=cells))
        return out

    def _draw_batch(self, batch: Batch) -> None:
        if batch.kind == "md2":
            assert batch.frames is not None, "an md2 batch carries its frame pairs"
            fa, fb, blend = batch.frames
            self.md2.draw(self.meshes[batch.key], self.camera, batch.pos, batch.headings, batch.sizes, fa, fb, blend)
            return
        if batch.kind == "md3":
            self.md3.draw(batch, self.camera)
            return
        colors = batch.colors
        assert colors is not None, f"a {batch.kind} batch carries colours"
        if batch.kind == "circle":
            self.sprites.draw_circles(self.camera, batch.pos, batch.sizes, colors, batch.headings,
                                      largest=batch.largest)
        elif batch.kind == "composite":
            assert batch.layers is not None, "a composite batch carries its book entries"
            table = self.book.part_table()
            stream = self.sprites.part_stream
            rows = stream.rows(int(table.count[batch.layers].sum()))
            n = expand_parts(table, batch.layers, batch.pos, batch.sizes, batch.headings, colors, rows)
            largest = float(table.bound.max() * batch.sizes.max())  # points or quads: planned from the table
            self.sprites.draw_parts(self.camera, n, "composite", largest=largest)
        elif batch.kind == "bubble":
            self.sprites.draw_rings(self.camera, batch.pos, batch.sizes, colors,
                                    batch.widths if batch.widths is not None else 0.15)
        elif batch.kind == "image":
            assert batch.cells is not None, "an image batch carries its cells"
            self.sprites.draw_flipbook(self.camera, self.sheets[batch.key], batch.pos, batch.sizes, batch.cells,
                                       colors, batch.headings)
        else:
            self.sprites.draw_polygons(self.camera, batch.key, batch.pos, batch.sizes, colors, batch.headings)

    def _draw_ground(self) -> None:
        """Ground from the ground line down to the bottom of the screen, across the whole view (one draw)."""
        view = self.camera.view_rect()
        if view.ymin >= self.ground_line:
            return
        # the unit square's top edge on the ground line, big enough to reach past every edge of the view
        size = max(view.width, self.ground_line - view.ymin) + 1.0
        self.sprites.draw_mesh(self.camera, GROUND_MESH, np.array([[view.center[0], self.ground_line]]),
                               np.array([size]), np.array([self.ground], np.float32), key="ground")

    @staticmethod
    def _batches(key: np.ndarray, src: np.ndarray,
                 mine: np.ndarray) -> Iterator[tuple[int, np.ndarray, np.ndarray]]:
        """(key value, instance indices, their column rows) for each value of ``key`` among ``mine``'s instances."""
        idx = np.flatnonzero(mine)
        if not len(idx):
            return
        values = key[src[idx]]
        for value in np.unique(values).tolist():  # bounded by the distinct shapes / models in view
            sel = idx[values == value]
            yield int(value), sel, src[sel]

    def screenshot(self, path: str | Path) -> Path:
        """Save what was last drawn as a PNG."""
        saved: Path = self.surface.save_png(path)
        return saved

    def release(self) -> None:
        """Free GPU resources."""
        for mesh in self.meshes:  # release only, not per frame
            mesh.release()
        for sheet in self.sheets:
            sheet.release()
        if self.md3 is not None:
            self.md3.release()
        self.sprites.release()
