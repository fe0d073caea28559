"""Frame time of moving circles at 1280x720: one instanced draw against one draw per entity.

A frame is: move N circles (numpy, bounce off the walls), draw them, and
ctx.finish() so the GPU (llvmpipe here) work is inside the timing.
"""
from __future__ import annotations

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, timed_row

NAME = "sprites"
DESCRIPTION = "update + draw + finish of N moving circles at 1280x720: instanced vs per-entity draw calls"
WIDTH, HEIGHT = 1280, 720
PER_ENTITY_MAX = 10_000  # beyond this the per-entity path takes seconds a frame


def run(ctx: BenchContext) -> list[Row]:
    """Measure both draw paths at each size; per-entity rows are skipped above PER_ENTITY_MAX."""
    from popecs.camera import Camera
    from popecs.render import create_headless
    from popecs.render.sprites import SpriteRenderer

    target = create_headless(WIDTH, HEIGHT)
    try:
        sprites = SpriteRenderer(target.ctx)
        cam = Camera((0, 0, 64, 36), (WIDTH, HEIGHT), show_fraction=1.0)
        rows: list[Row] = []
        for n in ctx.sizes([1_000, 10_000, 100_000], quick=[1_000, 10_000], tiny=[1_000]):
            rng = np.random.default_rng(n)
            pos = rng.uniform([0, 0], [64, 36], size=(n, 2))
            vel = rng.uniform(-5, 5, size=(n, 2))
            radii = rng.uniform(0.1, 0.3, size=n).astype(np.float32)
            colors = rng.uniform(0.2, 1.0, size=(n, 4)).astype(np.float32)
            colors[:, 3] = 1.0
            lo, hi = np.array([0.0, 0.0]), np.array([64.0, 36.0])

            def update() -> None:
                pos[:] += vel * (1 / 60)
                out = (pos < lo) | (pos > hi)
                vel[out] = -vel[out]
                np.clip(pos, lo, hi, out=pos)

            def frame(draw) -> None:
                update()
                target.clear((0.05, 0.05, 0.08, 1.0))
                sprites.stats.begin_frame()
                draw(cam, pos, radii, colors)
                target.ctx.finish()

            frame(sprites.draw_circles)
            calls = sprites.stats.draw_calls
            rows.append(timed_row(NAME, "instanced", n, lambda: frame(sprites.draw_circles), ctx,
                                  baseline="per-entity", draw_calls=calls, resolution=f"{WIDTH}x{HEIGHT}"))
            if n <= PER_ENTITY_MAX:
                rows.append(timed_row(NAME, "per-entity", n, lambda: frame(sprites.draw_circles_per_entity), ctx,
                                      runs=min(ctx.runs(), 7), draw_calls=n, resolution=f"{WIDTH}x{HEIGHT}"))
            else:
                rows[-1].extra["per_entity"] = f"skipped above {PER_ENTITY_MAX} (seconds a frame)"
        return compare(rows)
    finally:
        target.release()


def _print(rows: list[Row]) -> None:
    print(f"{'variant':<12}{'n':>8}{'median ms':>11}{'min':>9}{'max':>9}{'ratio':>8}  extra")
    for r in rows:
        ratio = f"{r.ratio:.1f}x" if r.ratio else ""
        print(f"{r.variant:<12}{r.n:>8}{r.median_ms:>11.2f}{r.min_ms:>9.2f}{r.max_ms:>9.2f}{ratio:>8}  {r.extra}")


if __name__ == "__main__":
    import sys

    _print(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print(m, file=sys.stderr))))
