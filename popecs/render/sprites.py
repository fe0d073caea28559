"""Sprites in batches: one instanced draw call per batch kind, fed numpy columns.

Kinds: shaded circles (a unit quad; the ball is shaded in the fragment
shader), regular n-gons and custom polygons (their own small mesh, drawn
instanced), textured quads (a texture array, one layer per instance),
sprite parts (circles, rings, polygons and lines cut out of a quad by a
signed distance in the fragment shader: every part of every composite
sprite of a frame, or every bubble, in one draw; rows of 12 floats, see
:data:`PART_ATTRS`) and flipbook cells of a sprite sheet (:class:`SheetTexture`,
the cell per instance).

Circles small enough for the driver's point-size limit (255 px on llvmpipe)
are drawn as point sprites, one vertex per circle; larger ones as instanced
quads. On llvmpipe points halve the frame time of 10k small balls. Both are
a single draw call; pass ``point_circles=False`` to always use quads (for a
driver that clips points by their centre).

Every instance is one row of 9 float32 values,
``x, y, size, rotation, r, g, b, a, layer``, packed from the caller's arrays
with a handful of vectorised numpy copies: there is no per-entity Python in
the instanced path. :meth:`SpriteRenderer.draw_circles_per_entity` is the
deliberately naive one-draw-call-per-entity path, kept as the benchmark
baseline.

Sizes are radii (half the side of a textured quad). Colours are float RGBA in
[0, 1] (uint8 arrays are scaled), either one colour for all or one per
instance.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import moderngl
import numpy as np
import numpy.typing as npt

from popecs.camera import Camera, gl_bytes
from popecs.render.buffers import InstanceBuffer, vertex_array
from popecs.render.shaders import load_program, uniform
from popecs.render.stats import RenderStats

ROW_FLOATS = 9
INSTANCE_ATTRS = [("2f", "i_pos"), ("1f", "i_size"), ("1f", "i_rot"), ("4f", "i_color"), ("1f", "i_layer")]
#: one row per sprite part (composites, bubbles): centre, half extents, angle, colour, shape, width, sides
PART_FLOATS = 12
PART_ATTRS = [("2f", "i_pos"), ("2f", "i_half"), ("1f", "i_rot"), ("4f", "i_color"), ("1f", "i_shape"),
              ("1f", "i_width"), ("1f", "i_sides")]
QUAD_CORNERS = np.array([[-1, -1], [1, -1], [-1, 1], [1, 1]], dtype=np.float32)


def pack_instances(out: np.ndarray, positions: np.ndarray, sizes: npt.ArrayLike, colors: npt.ArrayLike,
                   rotations: npt.ArrayLike | None = None, layers: npt.ArrayLike | None = None) -> None:
    """Fill an (N, 9) float32 array with instance rows from column arrays (broadcasting scalars)."""
    out[:, 0:2] = positions
    out[:, 2] = sizes
    out[:, 3] = 0.0 if rotations is None else rotations
    colors = np.asarray(colors)
    out[:, 4:8] = colors / 255.0 if colors.dtype == np.uint8 else colors
    out[:, 8] = 0.0 if layers is None else layers


@dataclass
class PolygonMesh:
    """A polygon's small triangle mesh in unit space (radius about 1), drawn instanced.

    ``vertices`` is (k, 2); ``triangles`` (t, 3) indices into it. Build one
    with :meth:`regular` or :meth:`from_outline`.
    """

    vertices: np.ndarray
    triangles: np.ndarray

    @classmethod
    def regular(cls, sides: int) -> PolygonMesh:
        """A regular ``sides``-gon of circumradius 1, one vertex pointing along +x."""
        if sides < 3:
            raise ValueError(f"a regular polygon needs at least 3 sides, got {sides}")
        a = np.arange(sides) * (2 * math.pi / sides)
        outline = np.stack([np.cos(a), np.sin(a)], axis=1)
        return cls.from_outline(outline)

    @classmethod
    def from_outline(cls, outline: np.ndarray) -> PolygonMesh:
        """A fan from the centroid over a star-shaped outline of (k, 2) points, in order."""
        outline = np.asarray(outline, dtype=np.float32)
        if outline.ndim != 2 or outline.shape[1] != 2 or len(outline) < 3:
            raise ValueError(f"a polygon outline must be (k>=3, 2) points, got shape {outline.shape}")
        k = len(outline)
        verts = np.vstack([outline.mean(axis=0, keepdims=True), outline]).astype(np.float32)
        i = np.arange(k)
        tris = np.stack([np.zeros(k, dtype=np.int64), 1 + i, 1 + (i + 1) % k], axis=1)
        return cls(verts, tris.astype(np.uint32))

    def vertex_rows(self) -> np.ndarray:
        """(k, 3) float32 rows of x, y, shade (1 at the centre, 0.75 at the rim)."""
        r = np.linalg.norm(self.vertices, axis=1)
        shade = 1.0 - 0.25 * r / max(float(r.max()), 1e-9)
        return np.column_stack([self.vertices, shade]).astype(np.float32)


class TextureArray:
    """Images of one size stacked in a GL texture array; an instance picks its layer."""

    def __init__(self, ctx: moderngl.Context, images: list[Any], size: tuple[int, int] = (64, 64)) -> None:
        from PIL import Image

        if not images:
            raise ValueError("a texture array needs at least one image")
        layers = []
        for img in images:
            if isinstance(img, np.ndarray):
                img = Image.fromarray(np.ascontiguousarray(img, dtype=np.uint8))
            layers.append(np.asarray(img.convert("RGBA").resize(size, Image.Resampling.LANCZOS), dtype=np.uint8))
        data = np.stack(layers)
        self.layers = len(layers)
        self.texture = ctx.texture_array((size[0], size[1], self.layers), 4, data.tobytes())
        self.texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.texture.repeat_x = self.texture.repeat_y = False

    def release(self) -> None:
        """Free the texture."""
        self.texture.release()


class SheetTexture:
    """A sprite sheet on the GPU: one texture and its grid of equal cells (columns, rows, cell size)."""

    def __init__(self, ctx: moderngl.Context, image: Any, grid: tuple[int, int, int, int]) -> None:
        from PIL import Image

        if isinstance(image, np.ndarray):
            image = Image.fromarray(np.ascontiguousarray(image, dtype=np.uint8))
        rgba = np.asarray(image.convert("RGBA"), dtype=np.uint8)
        self.size = (rgba.shape[1], rgba.shape[0])
        self.columns, self.rows, self.cell_width, self.cell_height = grid
        if self.columns * self.cell_width != self.size[0] or self.rows * self.cell_height != self.size[1]:
            raise ValueError(f"grid {grid} does not cover the {self.size[0]}x{self.size[1]} sheet")
        self.texture = ctx.texture(self.size, 4, rgba.tobytes())
        self.texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.texture.repeat_x = self.texture.repeat_y = False

    @property
    def cells(self) -> int:
        """How many cells the sheet holds."""
        return self.columns * self.rows

    def release(self) -> None:
        """Free the texture."""
        self.texture.release()


class SpriteRenderer:
    """Draws sprite batches into the currently bound framebuffer.

    Each ``draw_*`` call is one instanced draw call, recorded in ``stats``.
    Pass a shared RenderStats to total a frame across renderers.
    """

    def __init__(self, ctx: moderngl.Context, stats: RenderStats | None = None, *,
                 point_circles: bool = True) -> None:
        self.ctx = ctx
        self.stats = stats if stats is not None else RenderStats()
        self._quad = ctx.buffer(QUAD_CORNERS.tobytes())
        self._streams: dict[str, InstanceBuffer] = {}
        self._circle = load_program(ctx, "sprite_circle")
        self._poly = load_program(ctx, "sprite_poly")
        self._textured = load_program(ctx, "sprite_textured")
        self._circle_vao = self._instanced_vao("circle", self._circle, self._quad, [("2f", "in_corner")])
        self._point = load_program(ctx, "sprite_circle_point")
        self._point_vao = vertex_array(ctx, self._point, [(self._stream("circle").buffer, INSTANCE_ATTRS, False)])
        size_range = ctx.info.get("GL_POINT_SIZE_RANGE") or (1.0, 64.0)
        self.max_point_size = float(size_range[1]) if point_circles else 0.0
        self._textured_vao = self._instanced_vao("textured", self._textured, self._quad, [("2f", "in_corner")])
        self._meshes: dict[object, tuple[moderngl.VertexArray, InstanceBuffer, int]] = {}
        self._parts = load_program(ctx, "sprite_parts")
        self.part_stream = InstanceBuffer(ctx, PART_FLOATS)
        self._parts_vao = vertex_array(ctx, self._parts, [(self._quad, [("2f", "in_corner")], False),
                                                          (self.part_stream.buffer, PART_ATTRS, True)])
        self._parts_point = load_program(ctx, "sprite_parts_point")
        self._parts_point_vao = vertex_array(ctx, self._parts_point, [(self.part_stream.buffer, PART_ATTRS, False)])
        self._atlas = load_program(ctx, "sprite_atlas")
        self._atlas_vao = self._instanced_vao("atlas", self._atlas, self._quad, [("2f", "in_corner")])
        self._single: tuple[moderngl.Program, moderngl.VertexArray] | None = None

    # -- setup -----------------------------------------------------------------
    def _stream(self, key: str) -> InstanceBuffer:
        if key not in self._streams:
            self._streams[key] = InstanceBuffer(self.ctx, ROW_FLOATS)
        return self._streams[key]

    def _instanced_vao(self, key: str, program: moderngl.Program, vbo: moderngl.Buffer, vattrs: list[tuple[str, str]],
                       ibo: moderngl.Buffer | None = None) -> moderngl.VertexArray:
        stream = self._stream(key)
        return vertex_array(self.ctx, program, [(vbo, vattrs, False), (stream.buffer, INSTANCE_ATTRS, True)], ibo)

    def _mesh_entry(self, mesh: PolygonMesh | None, key: object) -> tuple[moderngl.VertexArray, InstanceBuffer, int]:
        if key not in self._meshes:
            assert mesh is not None, "the caller refuses a missing mesh that is not cached"
            vbo = self.ctx.buffer(mesh.vertex_rows().tobytes())
            ibo = self.ctx.buffer(np.ascontiguousarray(mesh.triangles, dtype=np.uint32).tobytes())
            skey = f"mesh:{key}"
            vao = self._instanced_vao(skey, self._poly, vbo, [("2f", "in_pos"), ("1f", "in_shade")], ibo)
            self._meshes[key] = (vao, self._stream(skey), int(mesh.triangles.size))
        return self._meshes[key]

    def _begin(self, program: moderngl.Program, camera: Camera) -> None:
        ctx = self.ctx
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        uniform(program, "u_mvp").write(gl_bytes(camera.view_projection()))
        if "u_pixel" in program:
            uniform(program, "u_pixel").value = camera.pixel_size()

    def _draw_points(self, program: moderngl.Program, vao: moderngl.VertexArray, camera: Camera, size_px: float,
                     n: int) -> None:
        """``n`` point sprites of at most ``size_px`` pixels through a guard band; one draw call."""
        self._begin(program, camera)
        self.ctx.enable(moderngl.PROGRAM_POINT_SIZE)
        # Points are clipped by their centre: a sprite whose centre is just off screen would vanish while
        # part of it should show. Draw through a viewport grown by half a point on every side (a guard
        # band), with the projection shrunk to match; the framebuffer keeps only what is on screen.
        x, y, w, h = self.ctx.viewport
        m = int(np.ceil(size_px / 2)) + 1
        grow = np.diag([w / (w + 2.0 * m), h / (h + 2.0 * m), 1.0, 1.0])
        uniform(program, "u_mvp").write(gl_bytes(grow @ camera.view_projection()))
        self.ctx.viewport = (x - m, y - m, w + 2 * m, h + 2 * m)
        try:
            vao.render(moderngl.POINTS, vertices=n)
        finally:
            self.ctx.viewport = (x, y, w, h)

    def _fill(self, key: str, positions: npt.ArrayLike, sizes: npt.ArrayLike, colors: npt.ArrayLike,
              rotations: npt.ArrayLike | None = None, layers: npt.ArrayLike | None = None) -> int:
        positions = np.asarray(positions)
        if positions.ndim != 2 or positions.shape[1] != 2:
            raise ValueError(f"positions must be (N, 2), got shape {positions.shape}")
        n = len(positions)
        stream = self._stream(key)
        pack_instances(stream.rows(n), positions, sizes, colors, rotations, layers)
        stream.upload(n)
        return n

    # -- instanced batches -------------------------------------------------------
    def draw_circles(self, camera: Camera, positions: np.ndarray, radii: npt.ArrayLike, colors: npt.ArrayLike,
                     rotations: npt.ArrayLike | None = None, largest: float | None = None) -> int:
        """Shaded balls at ``positions`` (N, 2) with ``radii`` (N,) or scalar; one draw call.

        Returns the number of instances drawn. Rotations are accepted for a
        uniform signature; a lit ball looks the same at every rotation.
        ``largest`` (default: the largest of ``radii``) is the radius the
        batch is planned for (points or quads, and the points' guard band):
        a renderer that culls passes the largest radius of the whole set, so
        a culled batch draws exactly the pixels the whole one would.
        """
        n = self._fill("circle", positions, radii, colors, rotations)
        if not n:
            return 0
        pixel = camera.pixel_size()
        biggest = float(np.max(radii)) if largest is None else max(float(largest), float(np.max(radii)))
        size_px = 2.0 * (biggest + 1.5 * pixel) / pixel
        if size_px <= self.max_point_size:
            self._draw_points(self._point, self._point_vao, camera, size_px, n)
        else:
            self._begin(self._circle, camera)
            self._circle_vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=n)
        self.stats.record("circles", n)
        return n

    def draw_polygons(self, camera: Camera, sides: int, positions: np.ndarray, radii: npt.ArrayLike,
                      colors: npt.ArrayLike, rotations: npt.ArrayLike | None = None) -> int:
        """Regular ``sides``-gons (circumradius ``radii``), one draw call for the batch."""
        key = ("ngon", int(sides))
        mesh = None if key in self._meshes else PolygonMesh.regular(int(sides))
        return self.draw_mesh(camera, mesh, positions, radii, colors, rotations, key=key)

    def draw_mesh(self, camera: Camera, mesh: PolygonMesh | None, positions: np.ndarray, sizes: npt.ArrayLike,
                  colors: npt.ArrayLike, rotations: npt.ArrayLike | None = None, key: object | None = None) -> int:
        """Custom polygons: ``mesh`` instanced at each position, scaled by ``sizes``; one draw call.

        ``key`` caches the mesh's GPU buffers (default: the mesh object's id).
        """
        key = key if key is not None else id(mesh)
        if key not in self._meshes and mesh is None:
            raise ValueError(f"no mesh given and none cached under key {key!r}")
        vao, stream, index_count = self._mesh_entry(mesh, key)
        positions = np.asarray(positions)
        n = len(positions)
        pack_instances(stream.rows(n), positions, sizes, colors, rotations)
        stream.upload(n)
        if n:
            self._begin(self._poly, camera)
            vao.render(moderngl.TRIANGLES, vertices=index_count, instances=n)
            self.stats.record("polygons", n)
        return n

    def draw_textured(self, camera: Camera, textures: TextureArray, positions: np.ndarray, sizes: npt.ArrayLike,
                      layers: npt.ArrayLike, colors: npt.ArrayLike = (1.0, 1.0, 1.0, 1.0),
                      rotations: npt.ArrayLike | None = None) -> int:
        """Textured quads from ``textures`` (layer per instance), tinted by ``colors``; one draw call."""
        n = self._fill("textured", positions, sizes, colors, rotations, layers)
        if n:
            self._begin(self._textured, camera)
            textures.texture.use(location=0)
            uniform(self._textured, "u_textures").value = 0
            self._textured_vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=n)
            self.stats.record("textured", n)
        return n

    def draw_parts(self, camera: Camera, n: int, kind: str = "parts", largest: float | None = None) -> int:
        """The first ``n`` rows staged in :attr:`part_stream` (``part_stream.rows(n)``, filled by the caller
        with :data:`PART_ATTRS` rows, e.g. by :func:`popecs.render.sprite_book.expand_parts`); one draw call,
        counted as ``kind`` ("composite", "bubbles").

        Like circles, parts whose bounding circle (``largest``: the batch's largest, in world units;
        default: measured from the rows) fits the point-size limit are point sprites (one vertex each),
        larger ones quads.
        """
        self.part_stream.upload(n)
        if not n:
            return 0
        pixel = camera.pixel_size()
        if largest is None:
            rows = self.part_stream.staging[:n]
            bound = np.where(rows[:, 9] > 2.5, np.hypot(rows[:, 2], rows[:, 3]), rows[:, 2])
            largest = float(bound.max())
        size_px = 2.0 * (largest + 1.5 * pixel) / pixel
        if size_px <= self.max_point_size:
            self._draw_points(self._parts_point, self._parts_point_vao, camera, size_px, n)
        else:
            self._begin(self._parts, camera)
            self._parts_vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=n)
        self.stats.record(kind, n)
        return n

    def draw_rings(self, camera: Camera, positions: np.ndarray, radii: npt.ArrayLike, colors: npt.ArrayLike,
                   width: npt.ArrayLike = 0.15) -> int:
        """Hollow circles (bubbles): outer radius ``radii``, ring ``width`` times the radius; one draw call."""
        positions = np.asarray(positions, dtype=np.float64)
        n = len(positions)
        rows = self.part_stream.rows(n)
        radii = np.broadcast_to(np.asarray(radii, dtype=np.float64), (n,))
        rows[:, 0:2] = positions
        rows[:, 2] = radii
        rows[:, 3] = radii
        rows[:, 4] = 0.0
        colors = np.asarray(colors)
        rows[:, 5:9] = colors / 255.0 if colors.dtype == np.uint8 else colors
        rows[:, 9] = 1.0  # the ring shape
        rows[:, 10] = radii * np.asarray(width, dtype=np.float64)
        rows[:, 11] = 0.0
        return self.draw_parts(camera, n, "bubbles", largest=float(radii.max()) if n else 0.0)

    def draw_flipbook(self, camera: Camera, sheet: SheetTexture, positions: np.ndarray, sizes: npt.ArrayLike,
                      cells: npt.ArrayLike, colors: npt.ArrayLike = (1.0, 1.0, 1.0, 1.0),
                      rotations: npt.ArrayLike | None = None) -> int:
        """One cell of ``sheet`` per instance (``cells``), the quad's longer half side ``sizes``; one draw call."""
        n = self._fill("atlas", positions, sizes, colors, rotations, cells)
        if n:
            prog = self._atlas
            self._begin(prog, camera)
            sheet.texture.use(location=0)
            uniform(prog, "u_sheet").value = 0
            uniform(prog, "u_grid").value = (float(sheet.columns), float(sheet.rows))
            longer = float(max(sheet.cell_width, sheet.cell_height))
            uniform(prog, "u_shape").value = (sheet.cell_width / longer, sheet.cell_height / longer)
            uniform(prog, "u_inset").value = (0.5 / sheet.cell_width, 0.5 / sheet.cell_height)
            self._atlas_vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=n)
            self.stats.record("image", n)
        return n

    # -- the per-entity baseline ---------------------------------------------
    def draw_circles_per_entity(self, camera: Camera, positions: np.ndarray, radii: npt.ArrayLike,
                                colors: npt.ArrayLike) -> int:
        """One uniform update and one draw call per circle: the slow path benchmarks compare against."""
        from popecs.render.shaders import compile_program, shader_source

        if self._single is None:
            prog = compile_program(self.ctx, "sprite_circle_single", shader_source("sprite_circle_single.vert.glsl"),
                                   shader_source("sprite_circle.frag.glsl"))
            self._single = (prog, vertex_array(self.ctx, prog, [(self._quad, [("2f", "in_corner")], False)]))
        prog, vao = self._single
        positions = np.asarray(positions, dtype=np.float64)
        n = len(positions)
        radii = np.broadcast_to(np.asarray(radii, dtype=np.float64), (n,))
        colors = np.asarray(colors, dtype=np.float64)
        colors = np.broadcast_to(colors / 255.0 if colors.dtype == np.uint8 else colors, (n, 4))
        self._begin(prog, camera)
        u_pos, u_size, u_color = uniform(prog, "u_pos"), uniform(prog, "u_size"), uniform(prog, "u_color")
        for i in range(n):  # the per-entity baseline of the benchmarks: no game draws through it
            u_pos.value = (positions[i, 0], positions[i, 1])
            u_size.value = radii[i]
            u_color.value = tuple(colors[i])
            vao.render(moderngl.TRIANGLE_STRIP, vertices=4)
            self.stats.record("circles-single", 1)
        return n

    def release(self) -> None:
        """Free every GL object this renderer made."""
        for stream in self._streams.values():
            stream.release()
        self.part_stream.release()
        self._quad.release()
