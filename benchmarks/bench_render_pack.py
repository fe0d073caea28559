"""Render packing: the Python work of a world frame (cull, interpolate, ghosts, batches) with ~20% of bodies in view.

A ballworld-like scene: N bodies over a long 20-high world (90% circles,
9% polygons, 1% MD2 critters), moved since the last step and drawn at
alpha 0.5, through a 1280x720 camera that sees about a fifth of the world.
``culled`` is WorldRenderer.pack as it is now; ``full-pack`` is the frame
packing as it was before issue #12 (every row interpolated, ghosted and
packed, the MD2 scale recomputed from every vertex of every frame). No GL
draw is timed: only the Python (numpy) that prepares the draw calls.
"""
from __future__ import annotations

from functools import partial

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, timed_row

NAME = "render_pack"
DESCRIPTION = "pack a frame's draw calls (cull, interpolate, ghosts, batches) at N bodies, ~20% in view"
WIDTH, HEIGHT = 1280, 720
HEIGHT_WORLD = 20.0


def scene(n: int, seed: int = 0):
    """A world of ``n`` sprites over a long border, and a renderer whose camera sees about a fifth of it."""
    from benchmarks.bench_md2_anim import _model
    from popecs.camera import Camera
    from popecs.ecs import World
    from popecs.physics import Border
    from popecs.render.animation import AnimationSet
    from popecs.render.components import KIND_CODES, add_sprite_columns
    from popecs.render.world_renderer import ModelEntry

    rng = np.random.default_rng(seed)
    view_width = HEIGHT_WORLD * WIDTH / HEIGHT
    width = 5 * view_width
    world = World(seed=seed, border=Border(0, 0, width, HEIGHT_WORLD), capacity=n)
    add_sprite_columns(world)
    for _ in range(n):
        world.spawn(body=dict(position=(rng.uniform(0, width), rng.uniform(0, HEIGHT_WORLD)),
                              radius=rng.uniform(0.1, 0.3)))
    cols = world.columns
    kind = rng.choice([KIND_CODES["circle"], KIND_CODES["polygon"], KIND_CODES["md2"]], size=n, p=[0.9, 0.09, 0.01])
    cols.sprite_kind[:] = kind
    cols.sprite_sides[:] = rng.integers(3, 7, n)
    cols.color[:] = rng.uniform(0.2, 1.0, (n, 4))
    cols.prev_pos[:] = cols.pos - rng.normal(scale=0.05, size=(n, 2))
    model, _ = _model()
    entries = [ModelEntry(model, "", "", AnimationSet.for_model(model))]
    camera = Camera((0, 0, width, HEIGHT_WORLD), (WIDTH, HEIGHT), show_fraction=0.2, track_axes="x")
    camera.look_at(width / 2, HEIGHT_WORLD / 2)
    return world, camera, entries


def full_pack(renderer, alpha: float) -> list:
    """The frame packing before issue #12: every row, every frame, and each model's scale from all its vertices."""
    from popecs.physics.border import wrap_ghosts
    from popecs.render.md2_renderer import scale_for_radius
    from popecs.render.world_renderer import (
        CIRCLE,
        MD2,
        POLYGON,
        interpolated_positions,
    )

    world = renderer.world
    cols = world.columns
    pos = interpolated_positions(world, alpha)
    radius = cols.radius * cols.sprite_scale
    ghosts = wrap_ghosts(world.border, pos, cols.edge_x, cols.edge_y, float(radius.max()))
    pos, src = ghosts if ghosts is not None else (pos, np.arange(len(cols)))
    kind = cols.sprite_kind[src]
    out = []
    idx = np.flatnonzero(kind == CIRCLE)
    rows = src[idx]
    out.append((pos[idx], cols.radius[rows] * cols.sprite_scale[rows], cols.color[rows], cols.heading[rows]))
    for key, mine in ((cols.sprite_sides, kind == POLYGON), (cols.sprite_layer, kind == MD2)):
        idx = np.flatnonzero(mine)
        values = key[src[idx]]
        for value in np.unique(values).tolist():
            sel = idx[values == value]
            rows = src[sel]
            size = cols.radius[rows] * cols.sprite_scale[rows]
            if key is cols.sprite_layer:
                entry = renderer.models[int(value)]
                scale = size * scale_for_radius(entry.model, 1.0)
                heading = cols.heading[rows]
                yaw = heading + np.where(np.cos(heading) >= 0, -renderer.view_turn, renderer.view_turn)
                out.append((pos[sel], yaw, scale, entry.animations.frames(cols.anim_state[rows], cols.anim_time[rows])))
            else:
                out.append((pos[sel], size, cols.color[rows], cols.heading[rows]))
    return out


def run(ctx: BenchContext) -> list[Row]:
    """Culled packing vs the old full packing at 10k and 100k bodies."""
    from popecs.render import create_headless
    from popecs.render.world_renderer import WorldRenderer

    target = create_headless(64, 36)
    try:
        rows: list[Row] = []
        for n in ctx.sizes([10_000, 100_000], tiny=[2_000]):
            world, camera, entries = scene(n)
            renderer = WorldRenderer(target, world, camera, entries)
            camera.resize(WIDTH, HEIGHT)
            shown = renderer.instances(0.5)
            in_view = f"{len(np.unique(shown.src)) / n:.0%}"
            rows.append(timed_row(NAME, "culled", n, partial(renderer.pack, 0.5), ctx, baseline="full-pack",
                                  packed=len(shown.src), in_view=in_view))
            rows.append(timed_row(NAME, "full-pack", n, partial(full_pack, renderer, 0.5), ctx,
                                  runs=max(3, ctx.runs() // 2), packed=n))
            renderer.release()
            world.close()
        return compare(rows)
    finally:
        target.release()


if __name__ == "__main__":
    import sys

    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print("..", m, file=sys.stderr))))
