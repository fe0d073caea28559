"""Animated MD2 critters: GPU interpolation in one instanced draw against CPU lerp + upload per critter.

A frame is: advance every critter's animation clock (numpy), draw all of
them, ctx.finish(). The model is the synthetic torus of popecs.md2.shapes
(or ../shared's irrlicht_sydney.md2 when present), at 1280x720.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, timed_row

NAME = "md2_anim"
DESCRIPTION = "advance clocks + draw + finish of N animated MD2 critters: GPU vs CPU interpolation"
WIDTH, HEIGHT = 1280, 720
SYDNEY = Path(__file__).resolve().parents[1].parent / "shared" / "md2" / "models" / "irrlicht_sydney.md2"


def _model():
    import popecs.md2 as md2

    if SYDNEY.exists():
        return md2.load(SYDNEY), SYDNEY.name
    from popecs.md2 import shapes
    from popecs.md2.builder import build_model

    t = shapes.torus(24, 12)
    model = build_model({"stand": t.frames(40), "run": t.frames(6), "death": t.frames(8)}, t.triangles,
                        t.texcoords_px, t.triangle_texcoords, skin_width=t.skin_width, skin_height=t.skin_height)
    return model, "synthetic torus"


def run(ctx: BenchContext) -> list[Row]:
    """Measure both paths at 10, 100, 1000 critters."""
    from popecs.camera import Camera
    from popecs.render import create_headless
    from popecs.render.animation import AnimationClocks, AnimationSet
    from popecs.render.md2_renderer import MD2Renderer, scale_for_radius

    target = create_headless(WIDTH, HEIGHT)
    try:
        model, model_name = _model()
        renderer = MD2Renderer(target.ctx)
        mesh = renderer.upload(model, skin=np.full((8, 8, 4), 180, np.uint8))
        cam = Camera((0, 0, 64, 36), (WIDTH, HEIGHT), show_fraction=1.0)
        anims = AnimationSet.for_model(model)
        scale = scale_for_radius(model, 0.6)
        rows: list[Row] = []
        for n in ctx.sizes([10, 100, 1000], tiny=[10]):
            rng = np.random.default_rng(n)
            pos = rng.uniform([1, 1], [63, 35], size=(n, 2))
            heading = rng.choice([0.0, np.pi], size=n)
            clocks = AnimationClocks(anims, n)
            clocks.set_state(rng.random(n) < 0.5, "run")
            clocks.elapsed[:] = rng.uniform(0, 5, n)

            def frame(draw) -> None:
                clocks.step(1 / 60)
                fa, fb, blend = clocks.frames()
                target.clear((0.05, 0.05, 0.08, 1.0))
                renderer.stats.begin_frame()
                draw(mesh, cam, pos, heading, scale, fa, fb, blend)
                target.ctx.finish()

            frame(renderer.draw)
            common = dict(model=model_name, vertices=mesh.num_vertices, resolution=f"{WIDTH}x{HEIGHT}")
            rows.append(timed_row(NAME, "gpu-instanced", n, lambda: frame(renderer.draw), ctx,
                                  baseline="cpu-per-instance", draw_calls=renderer.stats.draw_calls, **common))
            rows.append(timed_row(NAME, "cpu-per-instance", n, lambda: frame(renderer.draw_cpu), ctx,
                                  runs=min(ctx.runs(), 7), draw_calls=n, **common))
        return compare(rows)
    finally:
        target.release()


if __name__ == "__main__":
    import sys

    from benchmarks.bench_sprites import _print

    _print(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print(m, file=sys.stderr))))
