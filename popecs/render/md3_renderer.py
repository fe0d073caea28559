"""Instanced, animated MD3 players: one draw call per surface per model, however many critters.

:meth:`MD3Renderer.upload` sends one MD3 model to the GPU once: every frame's
positions and normals of all its surfaces into one float texture, each
surface's texcoords and triangles into buffers, each surface's skin image into
a texture (shared between surfaces and models that name the same file; a
checker when it is missing). :meth:`MD3Renderer.upload_player` does that for
the parts of a :class:`~popecs.render.md3_rig.PlayerRig`.

:meth:`MD3Renderer.draw_player` places N players in bulk on the CPU (the rig
lerps the tags and chains lower -> upper -> head / weapon), writes one
instance buffer per part (origin, a 3x3 placement, two frames, a blend and a
tint per instance) and issues one instanced draw per surface: the vertex shader
interpolates the two frames. A frame's draw count is the number of surfaces
of the parts in use, whatever N is; :class:`~popecs.render.stats.RenderStats`
counts them under the kind ``"md3"``.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

import moderngl
import numpy as np
import numpy.typing as npt

from popecs.camera import Camera, gl_bytes
from popecs.render.buffers import InstanceBuffer, vertex_array
from popecs.render.md3_rig import PartPlacement, PlayerRig
from popecs.render.shaders import load_program, uniform
from popecs.render.skins import resolve_skin
from popecs.render.stats import RenderStats

ROW_FLOATS = 20
INSTANCE_ATTRS = [("3f", "i_origin"), ("3f", "i_ax"), ("3f", "i_ay"), ("3f", "i_az"), ("2f", "i_frames"),
                  ("1f", "i_blend"), ("1f", "i_pad"), ("4f", "i_tint")]
FRAME_TEXTURE_WIDTH = 4096
LIGHT = np.array([-0.4, 0.6, 0.7], dtype=np.float32) / np.linalg.norm([-0.4, 0.6, 0.7])

#: a surface's skin: an image path, an (h, w, 4) uint8 array, or None (a checker)
SkinImage = str | os.PathLike[str] | np.ndarray | None


def _matrix(view: Camera | np.ndarray) -> bytes:
    return gl_bytes(view.view_projection() if isinstance(view, Camera) else view)


@dataclass(eq=False)
class SurfaceMesh:
    """One surface's GPU resources: its first vertex in the frame texture, its triangles, VAO and skin."""

    name: str
    base: int
    index_count: int
    vao: moderngl.VertexArray
    skin: moderngl.Texture
    skin_is_checker: bool


@dataclass(eq=False)
class MD3Mesh:
    """One MD3 model on the GPU: the frame texture, its drawable surfaces and one instance stream."""

    model: Any
    num_vertices: int
    num_frames: int
    frames: moderngl.Texture
    surfaces: list[SurfaceMesh]
    stream: InstanceBuffer
    buffers: list[moderngl.Buffer] = field(default_factory=list)

    def release(self) -> None:
        """Free the frame texture, buffers and VAOs (skins are owned by the renderer's cache)."""
        for s in self.surfaces:
            s.vao.release()
        for b in self.buffers:
            b.release()
        self.frames.release()
        self.stream.release()


@dataclass(eq=False)
class PlayerMesh:
    """A player's parts on the GPU, keyed by part name (lower, upper, head, weapon)."""

    rig: PlayerRig
    parts: dict[str, MD3Mesh]

    def draw_calls(self) -> int:
        """How many draw calls one :meth:`MD3Renderer.draw_player` issues (surfaces with triangles)."""
        return sum(len(m.surfaces) for m in self.parts.values())

    def release(self) -> None:
        """Free every part."""
        for mesh in self.parts.values():
            mesh.release()


class MD3Renderer:
    """Uploads MD3 models and players and draws their instances into the bound framebuffer."""

    def __init__(self, ctx: moderngl.Context, stats: RenderStats | None = None) -> None:
        self.ctx = ctx
        self.stats = stats if stats is not None else RenderStats()
        self.program = load_program(ctx, "md3")
        self._skins: dict[str, tuple[moderngl.Texture, bool]] = {}

    # -- upload ----------------------------------------------------------------
    def _skin_texture(self, image: SkinImage) -> tuple[moderngl.Texture, bool]:
        key = str(image) if not isinstance(image, np.ndarray) else f"array:{id(image)}"
        if key not in self._skins:
            rgba, is_checker = resolve_skin(image)
            tex = self.ctx.texture((rgba.shape[1], rgba.shape[0]), 4, np.ascontiguousarray(rgba).tobytes())
            # linear, no mipmaps (as the MD2 skins): a software rasteriser spends a third longer on mipmapped fetches
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST) if is_checker else (moderngl.LINEAR, moderngl.LINEAR)
            self._skins[key] = (tex, is_checker)
        return self._skins[key]

    def upload(self, model: Any, skins: dict[str, SkinImage] | None = None) -> MD3Mesh:
        """Send ``model`` (a popecs.md3.MD3Model) to the GPU once; ``skins`` maps surface names to images.

        Surfaces without vertices or triangles are kept out (nothing to draw); a surface the
        skins do not name is drawn with a checker.
        """
        ctx = self.ctx
        skins = skins or {}
        live = [s for s in model.surfaces if np.asarray(s.positions).shape[1:2] != (0,) and len(s.triangles)]
        counts = [int(np.asarray(s.positions).shape[1]) for s in live]
        total = sum(counts)
        frames = max([int(np.asarray(s.positions).shape[0]) for s in live] or [1])
        texels = np.zeros((frames, max(total, 1), 2, 4), dtype=np.float32)
        base = 0
        for s, count in zip(live, counts, strict=True):  # bounded by the model's surfaces
            texels[:, base:base + count, 0, :3] = np.asarray(s.positions, np.float32)
            texels[:, base:base + count, 1, :3] = np.asarray(s.normals, np.float32)
            base += count
        flat = texels.reshape(-1, 4)
        width = min(FRAME_TEXTURE_WIDTH, max(1, len(flat)))
        rows = -(-len(flat) // width)
        padded = np.zeros((rows * width, 4), dtype=np.float32)
        padded[: len(flat)] = flat
        frame_tex = ctx.texture((width, rows), 4, padded.tobytes(), dtype="f4")
        frame_tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        stream = InstanceBuffer(ctx, ROW_FLOATS, capacity=64)
        surfaces, buffers, base = [], [], 0
        for s, count in zip(live, counts, strict=True):
            uv = ctx.buffer(np.ascontiguousarray(s.texcoords, dtype=np.float32).tobytes())
            ibo = ctx.buffer(np.ascontiguousarray(s.triangles, dtype=np.uint32).tobytes())
            vao = vertex_array(ctx, self.program, [(uv, [("2f", "in_uv")], False),
                                                   (stream.buffer, INSTANCE_ATTRS, True)], index_buffer=ibo)
            tex, checker = self._skin_texture(skins.get(s.name))
            surfaces.append(SurfaceMesh(s.name, base, int(np.asarray(s.triangles).size), vao, tex, checker))
            buffers += [uv, ibo]
            base += count
        return MD3Mesh(model=model, num_vertices=max(total, 1), num_frames=frames, frames=frame_tex,
                       surfaces=surfaces, stream=stream, buffers=buffers)

    def upload_player(self, rig: PlayerRig, skins: dict[str, dict[str, SkinImage]] | None = None) -> PlayerMesh:
        """Upload every part of ``rig``; ``skins[part][surface]`` is each surface's image."""
        skins = skins or {}
        return PlayerMesh(rig, {name: self.upload(model, skins.get(name)) for name, model in rig.parts().items()})

    # -- drawing ---------------------------------------------------------------
    def _begin(self, view: Camera | np.ndarray) -> moderngl.Program:
        ctx, prog = self.ctx, self.program
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        ctx.disable(moderngl.BLEND)
        # Quake III winds triangles clockwise seen from outside (as Quake II): cull the back faces
        ctx.enable(moderngl.CULL_FACE)
        ctx.front_face = "cw"
        ctx.cull_face = "back"
        uniform(prog, "u_mvp").write(_matrix(view))
        uniform(prog, "u_light").value = tuple(float(v) for v in LIGHT)
        uniform(prog, "u_skin").value = 0
        uniform(prog, "u_frames").value = 1
        return prog

    def draw(self, mesh: MD3Mesh, view: Camera | np.ndarray, placement: PartPlacement,
             tints: npt.ArrayLike | None = None) -> int:
        """Draw N instances of ``mesh`` placed by ``placement``: one draw call per surface; returns N.

        ``tints`` ((N, 3) or (N, 4) RGB[A] in 0..1, or one colour for all; default white) multiplies
        each instance's skin colour (alpha is ignored: players are opaque).
        """
        n = len(placement.origins)
        if n == 0 or not mesh.surfaces:
            return 0
        rows = mesh.stream.rows(n)
        rows[:, 0:3] = placement.origins
        rows[:, 3:12] = np.transpose(placement.matrices, (0, 2, 1)).reshape(n, 9)  # the three columns
        last = mesh.num_frames - 1
        rows[:, 12] = np.clip(placement.frame_a, 0, last)
        rows[:, 13] = np.clip(placement.frame_b, 0, last)
        rows[:, 14] = placement.blend
        rows[:, 15] = 0.0
        if tints is None:
            rows[:, 16:20] = 1.0
        else:
            tint = np.asarray(tints, dtype=np.float32)
            tint = tint.reshape(-1, tint.shape[-1]) if tint.ndim else np.full((1, 3), tint)
            rows[:, 16:19] = np.broadcast_to(tint[:, :3], (n, 3))
            rows[:, 19] = 1.0
        mesh.stream.upload(n)
        prog = self._begin(view)
        mesh.frames.use(location=1)
        uniform(prog, "u_nverts").value = mesh.num_vertices
        uniform(prog, "u_width").value = mesh.frames.width
        base = uniform(prog, "u_base")
        for s in mesh.surfaces:  # bounded by the model's surfaces, not by the instances
            s.skin.use(location=0)
            base.value = s.base
            s.vao.render(moderngl.TRIANGLES, vertices=s.index_count, instances=n)
            self.stats.record("md3", n)
        return n

    def draw_player(self, mesh: PlayerMesh, view: Camera | np.ndarray, positions: np.ndarray,
                    yaws: npt.ArrayLike, scales: npt.ArrayLike, legs: tuple[np.ndarray, np.ndarray, np.ndarray],
                    torso: tuple[np.ndarray, np.ndarray, np.ndarray], tints: npt.ArrayLike | None = None) -> int:
        """Draw N players (``scales`` in model units per world unit); legs/torso: (frame_a, frame_b, blend).

        ``tints`` (N RGB[A] colours, or one) multiplies every part's skin, the weapon's too (default white).
        """
        if len(positions) == 0:
            return 0
        placed = mesh.rig.place(positions, yaws, scales, legs, torso)
        for name, part in mesh.parts.items():  # bounded by the four parts
            self.draw(part, view, placed[name], tints)
        return len(positions)

    def release(self) -> None:
        """Free the shared skin textures."""
        for tex, _ in self._skins.values():
            tex.release()
        self._skins.clear()

