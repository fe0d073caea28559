"""The lecture's strips and fans, measured: one animated MD2 model submitted five ways, 1 and 1,000 instances.

Every way draws the same corners (popecs.render.topology), GPU-interpolated
between two frames by the same vertex shader (MD2Renderer.draw):

- ``triangles``: independent triangles, glDrawArrays(GL_TRIANGLES), 3 vertices per triangle;
- ``indexed``: glDrawElements(GL_TRIANGLES) into the deduplicated corners (what the renderer uses);
- ``strips-fans``: the file's GL commands, all strips in one GL_TRIANGLE_STRIP draw and all fans in
  one GL_TRIANGLE_FAN draw, runs joined with primitive restart (2 draws);
- ``strips-fans-multidraw``: the same runs, one glMultiDrawElementsIndirect per kind (one command per run);
- ``strips-only``: the fans recut into strips (a fan of <= 3 triangles is a strip of the same vertices),
  the whole model one GL_TRIANGLE_STRIP draw with primitive restart.

A frame is: advance every instance's animation clock, clear, draw, ctx.finish() (so the GPU work
is counted); rows are medians after warm-up, the five ways interleaved round-robin so a loaded
machine slows them alike; ``cpu_ms`` is the median CPU time of the process per frame (llvmpipe's
threads included), steadier than wall time when the machine is shared. ``vertices_per_frame`` is
what the draws submit (vertices or indices, restart markers included) times the instances. The
model is ../shared's irrlicht_sydney.md2 (679 triangles, 184 GL commands) when present, else the
synthetic torus with its built GL commands; 1280x720, headless EGL: on this project's machines
that is Mesa llvmpipe (a CPU rasteriser).
"""
from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, row_from_samples

NAME = "md2_draw"
DESCRIPTION = "one animated MD2 model drawn as independent triangles, indexed triangles, the file's strips + fans"
WIDTH, HEIGHT = 1280, 720
SYDNEY = Path(__file__).resolve().parents[1].parent / "shared" / "md2" / "models" / "irrlicht_sydney.md2"


def _model():
    from popecs import md2

    if SYDNEY.exists():
        return md2.load(SYDNEY), SYDNEY.name
    from popecs.md2 import shapes
    from popecs.md2.builder import build_model

    t = shapes.torus(24, 12)
    model = build_model({"stand": t.frames(40), "run": t.frames(6)}, t.triangles, t.texcoords_px,
                        t.triangle_texcoords, skin_width=t.skin_width, skin_height=t.skin_height)
    return model, "synthetic torus"


def run(ctx: BenchContext) -> list[Row]:
    """A row per (way, instances): ms per frame, vertices submitted, draw calls."""
    from popecs.camera import Camera
    from popecs.render import create_headless
    from popecs.render.animation import AnimationClocks, AnimationSet
    from popecs.render.md2_renderer import MD2Renderer, scale_for_radius
    from popecs.render.topology import TOPOLOGIES

    target = create_headless(WIDTH, HEIGHT)
    try:
        model, model_name = _model()
        renderer = MD2Renderer(target.ctx)
        skin = np.full((8, 8, 4), 180, np.uint8)
        meshes = {way: renderer.upload(model, skin=skin, topology=way) for way in TOPOLOGIES}
        cam = Camera((0, 0, 64, 36), (WIDTH, HEIGHT), show_fraction=1.0)
        anims = AnimationSet.for_model(model)
        scale = scale_for_radius(model, 0.6)
        renderer_info = target.ctx.info.get("GL_RENDERER", "?")
        rows: list[Row] = []
        for n in ctx.sizes([1, 1000], tiny=[1]):
            rng = np.random.default_rng(n)
            pos = rng.uniform([1, 1], [63, 35], size=(n, 2)) if n > 1 else np.array([[32.0, 18.0]])
            heading = rng.choice([0.0, np.pi], size=n)
            clocks = AnimationClocks(anims, n)
            clocks.set_state(rng.random(n) < 0.5, "run")
            clocks.elapsed[:] = rng.uniform(0, 5, n)
            samples: dict[str, list[float]] = {way: [] for way in TOPOLOGIES}
            cpu: dict[str, list[float]] = {way: [] for way in TOPOLOGIES}
            calls: dict[str, int] = {}

            def frame(way: str) -> None:
                clocks.step(1 / 60)
                fa, fb, blend = clocks.frames()
                target.clear((0.05, 0.05, 0.08, 1.0))
                renderer.stats.begin_frame()
                renderer.draw(meshes[way], cam, pos, heading, scale, fa, fb, blend)
                target.ctx.finish()
                calls[way] = renderer.stats.draw_calls

            ctx.progress(f"{NAME} n={n}: {', '.join(TOPOLOGIES)} interleaved")
            for rep in range(ctx.warmup() + ctx.runs()):
                for way in TOPOLOGIES:
                    t0, c0 = time.perf_counter(), time.process_time()
                    frame(way)
                    if rep >= ctx.warmup():
                        samples[way].append((time.perf_counter() - t0) * 1000.0)
                        cpu[way].append((time.process_time() - c0) * 1000.0)
            for way in TOPOLOGIES:
                mesh = meshes[way]
                rows.append(row_from_samples(
                    NAME, way, n, samples[way], baseline=None if way == "triangles" else "triangles",
                    vertices_per_frame=mesh.vertices_submitted * n, draw_calls=calls[way],
                    cpu_ms=round(statistics.median(cpu[way]), 3),
                    model=model_name, triangles=len(model.triangles), corners=mesh.num_vertices,
                    resolution=f"{WIDTH}x{HEIGHT}", gl_renderer=renderer_info))
        for mesh in meshes.values():
            mesh.release()
        return compare(rows)
    finally:
        target.release()


if __name__ == "__main__":
    import sys

    from benchmarks.bench_sprites import _print

    _print(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print(m, file=sys.stderr))))
