"""Animated MD2 critters: the animation step in bulk vs per row, and GPU interpolation vs CPU lerp per critter.

Step rows (``step-bulk`` vs ``step-per-row``, 1,000 and 10,000 critters):
one fixed step of MD2AnimationSystem (clocks, facing, motion policy) on a
world of walking, jumping critters, 1% of them with Health; the baseline is
the per-row loop the system ran before issue #12.

Draw rows: a frame is advance every critter's animation clock (numpy), draw
all of them, ctx.finish(). The model is the synthetic torus of
popecs.md2.shapes (or ../shared's irrlicht_sydney.md2 when present), at
1280x720.
"""
from __future__ import annotations

import math
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, timed_row

NAME = "md2_anim"
DESCRIPTION = "advance clocks + draw + finish of N animated MD2 critters: GPU vs CPU interpolation"
WIDTH, HEIGHT = 1280, 720
SYDNEY = Path(__file__).resolve().parents[1].parent / "shared" / "md2" / "models" / "irrlicht_sydney.md2"


def _model():
    from popecs import md2

    if SYDNEY.exists():
        return md2.load(SYDNEY), SYDNEY.name
    from popecs.md2 import shapes
    from popecs.md2.builder import build_model

    t = shapes.torus(24, 12)
    model = build_model({"stand": t.frames(40), "run": t.frames(6), "death": t.frames(8)}, t.triangles,
                        t.texcoords_px, t.triangle_texcoords, skin_width=t.skin_width, skin_height=t.skin_height)
    return model, "synthetic torus"


def step_world(n: int, seed: int = 0):
    """A world of ``n`` MD2 critters (two models) walking both ways, a third off the ground, 1% with Health."""
    import esper

    from popecs.ecs import World
    from popecs.ecs.components import Health
    from popecs.physics import Border
    from popecs.render.animation import AnimationSet
    from popecs.render.animation_system import MD2AnimationSystem
    from popecs.render.components import KIND_CODES, add_sprite_columns

    model, _ = _model()
    rng = np.random.default_rng(seed)
    world = World(seed=seed, border=Border.sized(max(100.0, n / 10), 20), capacity=n)
    add_sprite_columns(world)
    for _ in range(n):
        world.spawn(body=dict(position=(rng.uniform(1, world.border.width - 1), 1.0), radius=0.6))
    cols = world.columns
    cols.sprite_kind[:] = KIND_CODES["md2"]
    cols.sprite_layer[:] = rng.integers(0, 2, n)
    cols.vel[:, 0] = rng.normal(scale=0.5, size=n)
    cols.pos[:, 1] = world.border.ymin + 0.6 + np.where(rng.random(n) < 0.3, 1.0, 0.0)
    world.activate()
    for e in cols.entity[rng.random(n) < 0.01].tolist():
        esper.add_component(int(e), Health())
    sets = [AnimationSet.for_model(model)] * 2
    return world, MD2AnimationSystem(world, sets)


def per_row_step(system: Any, dt: float) -> None:
    """The pre-bulk MD2AnimationSystem.process: a Python loop over every MD2 row.

    The benchmark's baseline, and the reference tests/render/test_render_anim_bulk.py holds the bulk system to.
    """
    from popecs.ecs.components import Health
    from popecs.render.components import KIND_CODES

    MD2 = KIND_CODES["md2"]
    world, cols = system.world, system.world.columns
    rows = np.flatnonzero(cols.sprite_kind == MD2)
    if len(rows) == 0:
        return
    cols.anim_time[rows] += dt
    if not system.auto:
        return
    for row in rows.tolist():
        entity = int(cols.entity[row])
        anims = system.animation_sets[int(cols.sprite_layer[row])]
        if dt > 0:
            vx = cols.vel[row, 0]
            if vx > system.run_speed:
                cols.heading[row] = 0.0
            elif vx < -system.run_speed:
                cols.heading[row] = math.pi
        health = world.try_component(entity, Health)
        if health is not None and health.dead and "death" in anims:
            state = "death"
        elif health is not None and world.time - health.last_hit < system.pain_time and "pain" in anims:
            state = "pain"
        elif cols.pos[row, 1] - (world.border.ymin + cols.radius[row]) > system.ground_gap and "jump" in anims:
            state = "jump"
        elif abs(cols.vel[row, 0]) > system.run_speed and "run" in anims:
            state = "run"
        else:
            state = "stand"
        if state in anims:
            sid = anims.index(state)
            if cols.anim_state[row] != sid:
                cols.anim_state[row] = sid
                cols.anim_time[row] = 0.0


def step_rows(ctx: BenchContext) -> list[Row]:
    """One MD2AnimationSystem step, bulk vs the old per-row loop, at 1,000 and 10,000 critters."""
    rows: list[Row] = []
    dt = 1 / 120
    for n in ctx.sizes([1_000, 10_000], tiny=[100]):
        world, system = step_world(n)
        rows.append(timed_row(NAME, "step-bulk", n, partial(system.process, dt), ctx, baseline="step-per-row"))
        rows.append(timed_row(NAME, "step-per-row", n, partial(per_row_step, system, dt), ctx,
                              runs=max(2, ctx.runs() // (4 if n >= 10_000 else 1))))
        world.close()
    return rows


def run(ctx: BenchContext) -> list[Row]:
    """The step rows, then both draw paths at 10, 100, 1000 critters."""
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
        rows: list[Row] = step_rows(ctx)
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
