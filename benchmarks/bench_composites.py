"""A frame of N composite sprites at 1280x720: every part of every prefab in one draw, against a mesh per prefab.

The scene: N turning ships of three composite prefabs (a 5-part ship, a
3-part saucer, a 3-part drone) over a 64x36 world, drawn at alpha 0.5 (so
headings are interpolated) through WorldRenderer, then ctx.finish() so the
GPU (llvmpipe here) work is inside the timing.

- ``parts-table`` is what popecs does: the parts of every prefab are laid end
  to end (SpriteBook.part_table), each body's parts expanded with numpy into
  one instance row each, and the whole frame's composites drawn in ONE
  instanced draw of a quad that the fragment shader cuts each shape out of
  (signed distances, antialiased);
- ``mesh-per-prefab`` is the alternative the issue names: each prefab's parts
  merged into one triangle mesh (circles and rings as 32-gons), drawn with
  one instanced call per prefab (3 draws here), an instance per body. No
  antialiasing, more vertices per body, fewer instances.
"""
from __future__ import annotations

import math

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, timed_row

NAME = "composites"
DESCRIPTION = "draw + finish of a frame of N turning composite sprites (3 prefabs) at 1280x720"
WIDTH, HEIGHT = 1280, 720
SEGMENTS = 32  # circle and ring resolution of the merged meshes

MESH_VERT = """
#version 330
uniform mat4 u_mvp;
in vec2 in_pos;
in vec4 in_color;
in float in_tint;             // 1: the body's colour
in vec2 i_pos;
in float i_size;
in float i_rot;
in vec4 i_color;
out vec4 v_color;
void main() {
    float c = cos(i_rot), s = sin(i_rot);
    vec2 p = in_pos * i_size;
    v_color = mix(in_color, i_color, in_tint);
    gl_Position = u_mvp * vec4(i_pos + vec2(c * p.x - s * p.y, s * p.x + c * p.y), 0.0, 1.0);
}
"""
MESH_FRAG = """
#version 330
in vec4 v_color;
out vec4 f_color;
void main() { f_color = v_color; }
"""


def prefabs():
    """The three composite looks."""
    from popecs.render.sprite_book import Composite, Part

    ship = Composite((Part("line", start=(0.2, 0.55), end=(1.25, 0.55), width=0.16, color=(0.8, 0.8, 0.85, 1)),
                      Part("polygon", offset=(-0.1, 0), sides=3),
                      Part("polygon", offset=(0.75, 0), scale=0.35, sides=3, color=(1, 0.3, 0.2, 1)),
                      Part("circle", offset=(0.05, 0), scale=0.28, color=(0.9, 0.95, 1, 1)),
                      Part("ring", offset=(-0.85, 0), scale=0.22, width=0.1, color=(1, 0.7, 0.1, 1))))
    saucer = Composite((Part("circle", scale=0.6), Part("ring", scale=1.0, width=0.2, color=(0.9, 0.9, 0.2, 1)),
                        Part("line", start=(0.0, 0.0), end=(1.3, 0.0), width=0.12, color=(1, 1, 1, 1))))
    drone = Composite((Part("polygon", sides=6, scale=0.8), Part("polygon", sides=4, offset=(0.8, 0), scale=0.3,
                                                                 color=(1, 0.2, 0.6, 1)),
                       Part("circle", scale=0.3, color=(0.1, 0.1, 0.1, 1))))
    return [ship, saucer, drone]


def part_triangles(part) -> tuple[np.ndarray, np.ndarray]:
    """(triangle corner positions (3k, 2), tint flag) of one part as triangles, in radius units."""
    x, y, hx, hy, angle = part.placement()
    a = np.linspace(0, 2 * math.pi, SEGMENTS + 1)
    if part.shape in ("circle", "polygon"):
        k = SEGMENTS if part.shape == "circle" else part.sides
        a = np.arange(k + 1) * 2 * math.pi / k
        rim = np.stack([np.cos(a), np.sin(a)], 1) * hx
        tris = np.stack([np.zeros((k, 2)), rim[:-1], rim[1:]], 1)
    elif part.shape == "ring":
        outer = np.stack([np.cos(a), np.sin(a)], 1) * hx
        inner = outer * (hx - part.width) / hx
        tris = np.concatenate([np.stack([outer[:-1], inner[:-1], outer[1:]], 1),
                               np.stack([inner[:-1], inner[1:], outer[1:]], 1)])
    else:
        c = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
        tris = np.stack([c[[0, 1, 2]], c[[0, 2, 3]]])
    pts = tris.reshape(-1, 2)
    cs, sn = math.cos(angle), math.sin(angle)
    pts = pts @ np.array([[cs, sn], [-sn, cs]]) + (x, y)
    return pts, np.full(len(pts), 1.0 if part.color is None else 0.0)


class MeshComposites:
    """The mesh-per-prefab alternative: one merged mesh per composite, one instanced draw each."""

    def __init__(self, ctx, composites) -> None:
        from popecs.render.buffers import InstanceBuffer, vertex_array
        from popecs.render.sprites import INSTANCE_ATTRS, ROW_FLOATS

        self.ctx = ctx
        self.program = ctx.program(vertex_shader=MESH_VERT, fragment_shader=MESH_FRAG)
        self.entries = []
        for comp in composites:
            rows = []
            for part in comp.parts:
                pts, tint = part_triangles(part)
                color = np.tile(part.color or (1.0, 1.0, 1.0, 1.0), (len(pts), 1))
                rows.append(np.column_stack([pts, color, tint]))
            verts = np.concatenate(rows).astype(np.float32)
            vbo = ctx.buffer(verts.tobytes())
            stream = InstanceBuffer(ctx, ROW_FLOATS)
            vao = vertex_array(ctx, self.program, [(vbo, [("2f", "in_pos"), ("4f", "in_color"), ("1f", "in_tint")],
                                                    False), (stream.buffer, INSTANCE_ATTRS, True)])
            self.entries.append((vao, stream, len(verts), vbo))

    def draw(self, renderer, batch) -> None:
        """Draw a packed composite batch as one instanced call per prefab (layer)."""
        import moderngl

        from popecs.camera import gl_bytes
        from popecs.render.sprites import pack_instances

        ctx = self.ctx
        ctx.enable(moderngl.BLEND)
        self.program["u_mvp"].write(gl_bytes(renderer.camera.view_projection()))
        for layer in np.unique(batch.layers).tolist():  # bounded by the composite prefabs
            sel = np.flatnonzero(batch.layers == layer)
            vao, stream, count, _ = self.entries[layer]
            pack_instances(stream.rows(len(sel)), batch.pos[sel], batch.sizes[sel], batch.colors[sel],
                           batch.headings[sel])
            stream.upload(len(sel))
            vao.render(moderngl.TRIANGLES, vertices=count, instances=len(sel))
            renderer.stats.record("composite-mesh", len(sel))


def scene(n: int):
    """A world of ``n`` composite bodies of the three prefabs, mid-turn, and its renderer on a 1280x720 target."""
    from popecs.camera import Camera
    from popecs.ecs import World
    from popecs.physics import Border
    from popecs.render import create_headless
    from popecs.render.components import KIND_CODES, add_sprite_columns
    from popecs.render.sprite_book import SpriteBook
    from popecs.render.world_renderer import WorldRenderer

    rng = np.random.default_rng(n)
    world = World(border=Border(0, 0, 64, 36), capacity=n)
    add_sprite_columns(world)
    world.spawn_many(n, positions=rng.uniform((0, 0), (64, 36), (n, 2)), body=dict(radius=0.25),
                     columns={"sprite_kind": np.full(n, KIND_CODES["composite"])})
    book = SpriteBook()
    for comp in prefabs():
        book.add(comp)
    cols = world.columns
    cols.sprite_layer[:] = rng.integers(0, 3, n)
    cols.color[:] = rng.uniform(0.3, 1.0, (n, 4))
    cols.color[:, 3] = 1.0
    cols.heading[:] = rng.uniform(-math.pi, math.pi, n)
    target = create_headless(WIDTH, HEIGHT)
    camera = Camera((0, 0, 64, 36), (WIDTH, HEIGHT), show_fraction=1.0)
    renderer = WorldRenderer(target, world, camera, background=(0.05, 0.05, 0.08), book=book)
    return world, target, renderer


def run(ctx: BenchContext) -> list[Row]:
    """Both ways of drawing at each size; the rows carry their draw calls and part instances."""
    rows: list[Row] = []
    for n in ctx.sizes([1_000, 10_000, 100_000], quick=[1_000, 10_000], tiny=[1_000]):
        world, target, renderer = scene(n)
        mesh = MeshComposites(target.ctx, renderer.book.composites)
        cols = world.columns
        spin = np.random.default_rng(1).uniform(-2, 2, n)
        try:
            def turn() -> None:
                cols.prev_heading[:] = cols.heading
                cols.heading[:] += spin / 60

            def parts_frame() -> None:
                turn()
                renderer.draw(alpha=0.5)
                target.ctx.finish()

            def mesh_frame() -> None:
                turn()
                renderer.stats.begin_frame()
                target.use()
                target.clear(renderer.background)
                for batch in renderer.pack(0.5):
                    mesh.draw(renderer, batch)
                target.ctx.finish()

            parts_frame()
            stats = renderer.stats
            calls, kinds, parts = stats.draw_calls, dict(stats.by_kind), stats.instances
            assert kinds == {"composite": 1}, f"a frame of composites is one draw, got {kinds}"
            rows.append(timed_row(NAME, "parts-table", n, parts_frame, ctx, baseline="mesh-per-prefab",
                                  draw_calls=calls, part_instances=parts, resolution=f"{WIDTH}x{HEIGHT}"))
            mesh_frame()
            rows.append(timed_row(NAME, "mesh-per-prefab", n, mesh_frame, ctx, draw_calls=renderer.stats.draw_calls,
                                  resolution=f"{WIDTH}x{HEIGHT}"))
        finally:
            renderer.release()
            target.release()
    return compare(rows)


def _print(rows: list[Row]) -> None:
    print(f"{'variant':<16}{'n':>8}{'median ms':>11}{'min':>9}{'max':>9}{'ratio':>8}  extra")
    for r in rows:
        ratio = f"{r.ratio:.2f}x" if r.ratio else ""
        print(f"{r.variant:<16}{r.n:>8}{r.median_ms:>11.2f}{r.min_ms:>9.2f}{r.max_ms:>9.2f}{ratio:>8}  {r.extra}")


if __name__ == "__main__":
    import sys

    _print(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print(m, file=sys.stderr))))
