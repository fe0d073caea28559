"""Instanced, animated MD2 models: one draw call per model, however many critters.

:meth:`MD2Renderer.upload` sends a model to the GPU once: every frame's
positions and normals into one float texture, texcoords and triangle indices
into buffers, the skin into a texture (a checker when the skin is missing).
:meth:`MD2Renderer.draw` then takes per-instance numpy columns (position,
heading, scale, frame_a, frame_b, blend), packs them into one instance
buffer, and issues a single instanced draw; the vertex shader interpolates.

The triangles go as indexed triangles into the deduplicated corners
(``DEFAULT_TOPOLOGY``): measured against independent triangles and the
file's strips and fans (``topology=``, popecs.render.topology;
benchmarks/bench_md2_draw.py, docs/md2.md) it is the fastest on llvmpipe,
and the only way in one draw call that beats independent triangles.

:meth:`MD2Renderer.draw_cpu` is the classic path kept as a benchmark
baseline: interpolate each instance's pose with numpy, upload it, one draw
call per instance.

Placement: the model is centred on its bounding box (over all frames) and
stands upright in the x-y world plane, facing +x at heading 0 and -x at pi.
:func:`scale_for_radius` gives Pop's cSpriteQuake scale for a critter radius.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import TYPE_CHECKING

import moderngl
import numpy as np
import numpy.typing as npt

from popecs.camera import Camera, gl_bytes
from popecs.render.buffers import InstanceBuffer, vertex_array
from popecs.render.shaders import load_program, uniform
from popecs.render.skins import resolve_skin
from popecs.render.stats import RenderStats
from popecs.render.topology import TOPOLOGIES, expand_triangles, indirect_commands, join_with_restart, \
    md2_strips_and_fans

if TYPE_CHECKING:
    from popecs.md2.model import MD2Model

ROW_FLOATS = 8
INSTANCE_ATTRS = [("3f", "i_pos"), ("1f", "i_yaw"), ("1f", "i_scale"), ("2f", "i_frames"), ("1f", "i_blend")]
FRAME_TEXTURE_WIDTH = 4096
#: how :meth:`MD2Renderer.upload` submits a model's triangles (see popecs.render.topology and docs/md2.md:
#: indexed triangles measured fastest of the four in benchmarks/bench_md2_draw.py)
DEFAULT_TOPOLOGY = "indexed"
LIGHT = np.array([-0.4, 0.6, 0.7], dtype=np.float32) / np.linalg.norm([-0.4, 0.6, 0.7])


def scale_for_radius(model: MD2Model, radius: float) -> float:
    """Pop's cSpriteQuake scale: ``radius / (0.85 * model.mean_radius())``."""
    mean = float(model.mean_radius())
    return float(radius) / (0.85 * mean) if mean > 0 else 1.0


def _matrix(view: Camera | np.ndarray) -> bytes:
    return gl_bytes(view.view_projection() if isinstance(view, Camera) else view)


@dataclass(eq=False)
class MD2Draw:
    """One draw call of a mesh: its VAO, primitive mode and index (or vertex) count.

    ``indirect`` (multi-draw only) holds one DrawElementsIndirectCommand per
    run; ``commands`` is its staging copy, whose instance counts follow N.
    """

    vao: moderngl.VertexArray
    mode: int
    count: int
    indirect: moderngl.Buffer | None = None
    commands: np.ndarray | None = None

    def render(self, instances: int) -> None:
        """Issue this draw for ``instances`` instances."""
        if self.indirect is None or self.commands is None:
            self.vao.render(self.mode, vertices=self.count, instances=instances)
            return
        if int(self.commands[0, 1]) != instances:
            self.commands[:, 1] = instances
            self.indirect.write(self.commands)
        self.vao.render_indirect(self.indirect, self.mode, count=len(self.commands))

    def release(self) -> None:
        """Free the VAO and the indirect buffer."""
        self.vao.release()
        if self.indirect is not None:
            self.indirect.release()


@dataclass(eq=False)
class MD2Mesh:
    """One model's GPU resources, shared by every instance drawn with it.

    ``topology`` says how its triangles are submitted (popecs.render.topology):
    ``draws`` is one entry per draw call an instanced draw of the mesh issues
    (one for triangles or indexed, one per primitive kind for strips and
    fans), ``vertices_submitted`` the vertices (or indices) each instance sends.
    """

    model: MD2Model
    num_vertices: int
    num_frames: int
    index_count: int
    offset: np.ndarray          # model-space offset that centres the first frame's bounding box
    frames: moderngl.Texture
    skin: moderngl.Texture
    skin_is_checker: bool
    draws: list[MD2Draw]
    stream: InstanceBuffer
    topology: str = DEFAULT_TOPOLOGY
    frame_vertices: int = 0     # vertices per frame in ``frames`` (3 per triangle for "triangles")
    vertices_submitted: int = 0
    cpu_vbo: moderngl.Buffer | None = None
    cpu_vao: moderngl.VertexArray | None = None

    def release(self) -> None:
        """Free the textures and buffers."""
        for draw in self.draws:
            draw.release()
        for obj in (self.frames, self.skin, self.cpu_vao, self.cpu_vbo):
            if obj is not None:
                obj.release()
        self.stream.release()


class MD2Renderer:
    """Uploads MD2 models and draws their instances into the bound framebuffer."""

    def __init__(self, ctx: moderngl.Context, stats: RenderStats | None = None,
                 topology: str = DEFAULT_TOPOLOGY) -> None:
        self.ctx = ctx
        self.stats = stats if stats is not None else RenderStats()
        self.topology = _check_topology(topology)
        self.program = load_program(ctx, "md2")
        self._cpu_program: moderngl.Program | None = None

    # -- upload ----------------------------------------------------------------
    def upload(self, model: MD2Model, skin: str | os.PathLike[str] | np.ndarray | None = None,
               model_path: str | os.PathLike[str] | None = None, *, center: bool = True,
               topology: str | None = None) -> MD2Mesh:
        """Send ``model`` (a popecs.md2.MD2Model) to the GPU once; returns its MD2Mesh.

        ``skin`` is an image array, a skin path, or None to look beside
        ``model_path``; a missing or unreadable skin gives a checker texture
        and one warning naming the file. ``topology`` (default: the
        renderer's) is one of popecs.render.topology.TOPOLOGIES.
        """
        ctx = self.ctx
        topology = self.topology if topology is None else _check_topology(topology)
        mesh = model.unwelded()
        frames, n = int(mesh.positions.shape[0]), int(mesh.positions.shape[1])
        positions, normals, texcoords = mesh.positions, mesh.normals, mesh.texcoords
        if topology == "triangles":  # every triangle its own 3 vertices: no sharing at all
            corner = expand_triangles(mesh.indices)
            positions, normals, texcoords = positions[:, corner], normals[:, corner], texcoords[corner]
        per_frame = int(positions.shape[1])
        texels = np.empty((frames, per_frame, 2, 4), dtype=np.float32)
        texels[:, :, 0, :3] = positions
        texels[:, :, 1, :3] = normals
        texels[..., 3] = 0.0
        flat = texels.reshape(-1, 4)
        width = min(FRAME_TEXTURE_WIDTH, max(1, len(flat)))
        rows = -(-len(flat) // width)
        padded = np.zeros((rows * width, 4), dtype=np.float32)
        padded[: len(flat)] = flat
        frame_tex = ctx.texture((width, rows), 4, padded.tobytes(), dtype="f4")
        frame_tex.filter = (moderngl.NEAREST, moderngl.NEAREST)

        rgba, is_checker = resolve_skin(skin, model, model_path)
        skin_tex = ctx.texture((rgba.shape[1], rgba.shape[0]), 4, np.ascontiguousarray(rgba).tobytes())
        skin_tex.filter = (moderngl.NEAREST, moderngl.NEAREST) if is_checker else (moderngl.LINEAR, moderngl.LINEAR)

        # centre on the first frame's box (a standing pose), not all frames': a death fall or a wide
        # attack would otherwise pull every pose off the critter's position
        first = np.asarray(model.positions[0], np.float32)
        lo, hi = first.min(axis=0), first.max(axis=0)
        offset = -(lo + hi) / 2 if center else np.zeros(3, np.float32)
        uv = ctx.buffer(np.ascontiguousarray(texcoords, dtype=np.float32).tobytes())
        stream = InstanceBuffer(ctx, ROW_FLOATS, capacity=64)
        draws = self._draws(model, topology, uv, stream)
        submitted = sum(d.count for d in draws) if topology != "strips-fans-multidraw" else \
            sum(int(d.commands[:, 0].sum()) for d in draws if d.commands is not None)
        return MD2Mesh(model=model, num_vertices=n, num_frames=frames, index_count=int(mesh.indices.size),
                       offset=offset.astype(np.float32), frames=frame_tex, skin=skin_tex, skin_is_checker=is_checker,
                       draws=draws, stream=stream, topology=topology, frame_vertices=per_frame,
                       vertices_submitted=submitted)

    def _draws(self, model: MD2Model, topology: str, uv: moderngl.Buffer, stream: InstanceBuffer) -> list[MD2Draw]:
        """The draw calls of one instanced draw of ``model`` submitted as ``topology``."""
        ctx = self.ctx
        content = [(uv, [("2f", "in_uv")], False), (stream.buffer, INSTANCE_ATTRS, True)]
        indices = model.unwelded().indices
        if topology == "triangles":
            return [MD2Draw(vertex_array(ctx, self.program, content), moderngl.TRIANGLES, int(indices.size))]
        if topology == "indexed":
            ibo = ctx.buffer(np.ascontiguousarray(indices, dtype=np.uint32).tobytes())
            return [MD2Draw(vertex_array(ctx, self.program, content, index_buffer=ibo), moderngl.TRIANGLES,
                            int(indices.size))]
        runs = md2_strips_and_fans(model)
        if topology == "strips-only":
            runs = runs.strips_only()
        draws = []
        for kind, mode in (("strip", moderngl.TRIANGLE_STRIP), ("fan", moderngl.TRIANGLE_FAN)):
            group = runs.runs(kind)
            if not group:
                continue
            joined = join_with_restart(group)
            vao = vertex_array(ctx, self.program, content, index_buffer=ctx.buffer(joined.tobytes()))
            if topology != "strips-fans-multidraw":
                draws.append(MD2Draw(vao, mode, len(joined)))
            else:
                commands = indirect_commands(group, 1)
                draws.append(MD2Draw(vao, mode, len(joined), ctx.buffer(commands.tobytes()), commands))
        return draws

    # -- the instanced path ----------------------------------------------------
    def _begin(self, program: moderngl.Program, mesh: MD2Mesh, view: Camera | np.ndarray) -> None:
        ctx = self.ctx
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        ctx.disable(moderngl.BLEND)
        # Quake II winds triangles clockwise seen from outside: cull the back faces (half the fill work)
        ctx.enable(moderngl.CULL_FACE)
        ctx.front_face = "cw"
        ctx.cull_face = "back"
        uniform(program, "u_mvp").write(_matrix(view))
        uniform(program, "u_offset").value = tuple(float(v) for v in mesh.offset)
        uniform(program, "u_light").value = tuple(float(v) for v in LIGHT)
        mesh.skin.use(location=0)
        uniform(program, "u_skin").value = 0

    def draw(self, mesh: MD2Mesh, view: Camera | np.ndarray, positions: np.ndarray, headings: npt.ArrayLike,
             scales: npt.ArrayLike, frame_a: npt.ArrayLike, frame_b: npt.ArrayLike, blend: npt.ArrayLike) -> int:
        """Draw N instances of ``mesh`` in one draw call; returns N.

        ``positions`` is (N, 2) world x, y (z = 0) or (N, 3); ``headings``
        (yaw, radians), ``scales``, ``frame_a``, ``frame_b``, ``blend`` are
        (N,) arrays or scalars. ``view`` is a Camera or a 4x4 view-projection.
        """
        positions = np.asarray(positions)
        n = len(positions)
        if n == 0:
            return 0
        rows = mesh.stream.rows(n)
        dims = positions.shape[1]
        rows[:, :dims] = positions
        if dims == 2:
            rows[:, 2] = 0.0
        rows[:, 3] = headings
        rows[:, 4] = scales
        last = mesh.num_frames - 1
        rows[:, 5] = np.clip(frame_a, 0, last)
        rows[:, 6] = np.clip(frame_b, 0, last)
        rows[:, 7] = blend
        mesh.stream.upload(n)
        prog = self.program
        self._begin(prog, mesh, view)
        mesh.frames.use(location=1)
        uniform(prog, "u_frames").value = 1
        uniform(prog, "u_nverts").value = mesh.frame_vertices
        uniform(prog, "u_width").value = mesh.frames.width
        for call in mesh.draws:
            call.render(n)
            self.stats.record("md2", n)
        return n

    # -- the CPU baseline ------------------------------------------------------
    def draw_cpu(self, mesh: MD2Mesh, view: Camera | np.ndarray, positions: np.ndarray, headings: npt.ArrayLike,
                 scales: npt.ArrayLike, frame_a: npt.ArrayLike, frame_b: npt.ArrayLike,
                 blend: npt.ArrayLike) -> int:
        """Same arguments as :meth:`draw`; interpolates on the CPU, one upload + draw call per instance."""
        if self._cpu_program is None:
            self._cpu_program = load_program(self.ctx, "md2_cpu")
        prog = self._cpu_program
        um = mesh.model.unwelded()
        if mesh.cpu_vao is None:
            mesh.cpu_vbo = self.ctx.buffer(reserve=mesh.num_vertices * 8 * 4, dynamic=True)
            uv = self.ctx.buffer(np.ascontiguousarray(um.texcoords, np.float32).tobytes())
            ibo = self.ctx.buffer(np.ascontiguousarray(um.indices, np.uint32).tobytes())
            mesh.cpu_vao = vertex_array(self.ctx, prog, [(mesh.cpu_vbo, [("3f", "in_pos"), ("3f", "in_normal")], False),
                                                         (uv, [("2f", "in_uv")], False)], index_buffer=ibo)
        positions = np.asarray(positions, dtype=np.float64)
        n = len(positions)
        pos3 = np.zeros((n, 3)) if positions.shape[1] == 2 else positions
        if positions.shape[1] == 2:
            pos3[:, :2] = positions
        headings, scales, blend = (np.broadcast_to(np.asarray(v, np.float64), (n,)) for v in (headings, scales, blend))
        last = mesh.num_frames - 1
        fa = np.clip(np.broadcast_to(np.asarray(frame_a), (n,)).astype(int), 0, last)
        fb = np.clip(np.broadcast_to(np.asarray(frame_b), (n,)).astype(int), 0, last)
        self._begin(prog, mesh, view)
        vertex = np.empty((mesh.num_vertices, 6), dtype=np.float32)
        for i in range(n):  # the per-critter baseline of the benchmarks: no game draws through it
            t = np.float32(blend[i])
            pa, pb = um.positions[fa[i]], um.positions[fb[i]]
            na, nb = um.normals[fa[i]], um.normals[fb[i]]
            vertex[:, :3] = pa + (pb - pa) * t
            vertex[:, 3:] = na + (nb - na) * t
            vbo = mesh.cpu_vbo
            assert vbo is not None, "made with cpu_vao above"
            vbo.orphan()
            vbo.write(vertex)
            uniform(prog, "u_pos").value = tuple(pos3[i])
            uniform(prog, "u_yaw").value = float(headings[i])
            uniform(prog, "u_scale").value = float(scales[i])
            mesh.cpu_vao.render(moderngl.TRIANGLES)
            self.stats.record("md2-cpu", 1)
        return n


def _check_topology(topology: str) -> str:
    if topology not in TOPOLOGIES:
        raise ValueError(f"MD2Renderer: topology must be one of {', '.join(TOPOLOGIES)}; got {topology!r}")
    return topology


def heading_for_velocity(vx: np.ndarray, default: float = 0.0) -> np.ndarray:
    """Heading (0 facing +x, pi facing -x) from the sign of x velocity; 0 velocity keeps ``default``."""
    vx = np.asarray(vx, dtype=np.float64)
    return np.where(vx < 0, math.pi, np.where(vx > 0, 0.0, default))
