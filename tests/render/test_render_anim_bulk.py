"""The bulk MD2 animation step against the old per-row loop: identical states, clocks, facing and frames.

The reference below is the per-entity policy MD2AnimationSystem ran before it
went bulk (one try_component and one state lookup per MD2 row). Both run on
twin worlds fed the same random velocities, heights, hits, deaths and dts.
"""
from __future__ import annotations

import math

import esper
import numpy as np
import pytest

from benchmarks.bench_md2_anim import per_row_step as reference_process
from popecs.ecs import World
from popecs.ecs.components import Health
from popecs.physics import Border
from popecs.render.animation import (
    Animation,
    AnimationClocks,
    AnimationSet,
    frame_pairs,
)
from popecs.render.animation_system import MD2AnimationSystem
from popecs.render.components import KIND_CODES, add_sprite_columns

MD2, CIRCLE = KIND_CODES["md2"], KIND_CODES["circle"]


def animation_sets() -> list[AnimationSet]:
    """Three models: a full set, one without jump and pain, and one without stand (its idle keeps its state)."""
    full = AnimationSet([Animation("stand", 0, 39, 9.0), Animation("run", 40, 45, 10.0),
                         Animation("jump", 66, 71, 7.0), Animation("pain", 54, 57, 7.0),
                         Animation("death", 178, 183, 7.0, loop=False)])
    plain = AnimationSet([Animation("run", 0, 5, 12.0), Animation("stand", 6, 9, 5.0),
                          Animation("death", 10, 14, 6.0, loop=False)])
    odd = AnimationSet([Animation("idle", 0, 3, 4.0), Animation("run", 4, 9, 9.0), Animation("jump", 10, 12, 8.0)])
    return [full, plain, odd]


def twin_worlds(n: int, seed: int) -> list[tuple[World, MD2AnimationSystem, list[int]]]:
    """Two identical worlds of ``n`` bodies, most MD2 (three models), some with Health."""
    out = []
    for _ in range(2):
        rng = np.random.default_rng(seed)
        world = World(seed=seed, border=Border.sized(200, 20), capacity=n)
        add_sprite_columns(world)
        ents = [world.spawn(body=dict(position=(rng.uniform(1, 199), rng.uniform(1, 19)), radius=rng.uniform(0.3, 1)))
                for _ in range(n)]
        cols = world.columns
        cols.sprite_kind[:] = np.where(rng.random(n) < 0.85, MD2, CIRCLE)
        cols.sprite_layer[:] = rng.integers(0, 3, n)
        cols.heading[:] = rng.choice([0.0, math.pi, 1.0], n)
        for e in ents:
            if rng.random() < 0.3:
                health = Health(value=float(rng.integers(0, 3)), maximum=5.0)
                health.last_hit = float(rng.uniform(-1, 1))
                world.activate()
                esper.add_component(e, health)
        out.append((world, MD2AnimationSystem(world, animation_sets()), ents))
    return out


def test_bulk_step_matches_the_per_row_loop_over_many_random_steps():
    """State ids, clocks, headings and frame pairs agree exactly with the old loop, every step."""
    n, seed = 400, 7
    (wa, bulk, ents_a), (wb, ref, ents_b) = twin_worlds(n, seed)
    rng = np.random.default_rng(99)
    changes = 0
    for step in range(120):
        vel = rng.normal(scale=0.4, size=(n, 2)) * (rng.random((n, 1)) < 0.8)
        vel[rng.random(n) < 0.1, 0] = 0.2  # exactly at the run threshold: not running
        height = np.where(rng.random(n) < 0.3, rng.uniform(0, 0.2, n), 0.0)
        dt = 0.0 if step % 17 == 5 else float(rng.choice([1 / 120, 1 / 60, 0.05]))
        hits = rng.random(n) < 0.02
        kills = rng.random(n) < 0.005
        for world in (wa, wb):
            cols = world.columns
            cols.vel[:] = vel
            cols.pos[:, 1] = world.border.ymin + cols.radius + height
            world.time += dt
            world.activate()
            for i in np.flatnonzero(hits | kills).tolist():
                health = world.try_component(ents_a[i] if world is wa else ents_b[i], Health)
                if health is not None:
                    health.last_hit = world.time
                    if kills[i]:
                        health.value = 0.0
        before = wb.columns.anim_state.copy()
        bulk.process(dt)
        reference_process(ref, dt)
        changes += int((wb.columns.anim_state != before).sum())
        a, b = wa.columns, wb.columns
        np.testing.assert_array_equal(a.anim_state, b.anim_state, err_msg=f"state ids differ at step {step}")
        np.testing.assert_array_equal(a.anim_time, b.anim_time, err_msg=f"clocks differ at step {step}")
        np.testing.assert_array_equal(a.heading, b.heading, err_msg=f"headings differ at step {step}")
        for layer, anims in enumerate(bulk.animation_sets):
            mine = (a.sprite_kind == MD2) & (a.sprite_layer == layer)
            for x, y in zip(anims.frames(a.anim_state[mine], a.anim_time[mine]),
                            anims.frames(b.anim_state[mine], b.anim_time[mine]), strict=True):
                np.testing.assert_array_equal(x, y)
    assert changes > 500, f"the random inputs must exercise state changes (only {changes})"
    states = {bulk.animation_sets[int(la)].names[int(s)]
              for la, s in zip(wa.columns.sprite_layer, wa.columns.anim_state, strict=True)}
    assert {"death", "pain", "jump", "run", "stand", "idle"} <= states


def test_auto_off_only_advances_clocks_and_set_states_restarts_only_changed_rows():
    """With auto off the policy leaves states and headings alone; set_states resets only rows it changes."""
    (world, system, ents), _ = twin_worlds(50, 3)
    system.auto = False
    cols = world.columns
    cols.vel[:, 0] = 5.0
    heading = cols.heading.copy()
    rows = np.flatnonzero((cols.sprite_kind == MD2) & (cols.sprite_layer < 2))
    system.set_states(rows, "stand")
    cols.anim_time[rows] = 0.0
    system.process(0.5)
    np.testing.assert_array_equal(cols.anim_time[rows], 0.5)
    np.testing.assert_array_equal(cols.heading, heading)
    system.set_states(rows[: len(rows) // 2], "run")
    system.process(0.25)
    system.set_states(rows, "run")
    run_ids = np.array([system.animation_sets[int(la)].index("run") for la in cols.sprite_layer[rows]])
    np.testing.assert_array_equal(cols.anim_state[rows], run_ids)
    half = len(rows) // 2
    np.testing.assert_array_equal(cols.anim_time[rows[:half]], 0.25)  # kept running: clock not restarted
    np.testing.assert_array_equal(cols.anim_time[rows[half:]], 0.0)
    system.set_state(ents[int(rows[0])], "death")
    assert system.animation_sets[int(cols.sprite_layer[rows[0]])].names[int(cols.anim_state[rows[0]])] == "death"
    odd = np.flatnonzero((cols.sprite_kind == MD2) & (cols.sprite_layer == 2))
    with pytest.raises(KeyError, match="no animation 'death'"):
        system.set_states(odd, "death")


def test_animation_clocks_speed_and_facing_columns_match_per_critter_frames():
    """AnimationClocks with per-critter speeds and facings gives what one critter at a time would."""
    anims = animation_sets()[0]
    rng = np.random.default_rng(5)
    n = 300
    clocks = AnimationClocks(anims, n)
    clocks.speed[:] = rng.uniform(0.25, 2.0, n)
    clocks.set_state(rng.random(n) < 0.5, "run")
    clocks.set_state(rng.random(n) < 0.1, "death")
    elapsed = clocks.elapsed.copy()
    for _ in range(50):
        dt = float(rng.uniform(0, 0.05))
        clocks.step(dt)
        elapsed += dt * clocks.speed
    np.testing.assert_allclose(clocks.elapsed, elapsed, rtol=0, atol=1e-12)
    fa, fb, blend = clocks.frames()
    for i in range(0, n, 7):
        a = anims.animations[int(clocks.state[i])]
        one = frame_pairs(a.first, a.last, a.fps, clocks.elapsed[i], a.loop)
        assert (fa[i], fb[i], blend[i]) == (int(one[0]), int(one[1]), float(one[2]))
    vx = rng.normal(size=n)
    facing = clocks.facing.copy()
    clocks.face(vx, threshold=0.2)
    expect = np.where(vx > 0.2, 0.0, np.where(vx < -0.2, math.pi, facing))
    np.testing.assert_array_equal(clocks.facing, expect)


def test_the_step_does_no_per_row_component_lookups(monkeypatch):
    """1,000 MD2 rows, a few with Health: the step looks no component up per row (the old loop did 1,000)."""
    (world, system, _), _ = twin_worlds(1000, 11)
    calls = []
    real = world.try_component
    monkeypatch.setattr(world, "try_component", lambda *a: calls.append(a) or real(*a))
    monkeypatch.setattr(world, "row_of", lambda *a: calls.append(a) or pytest.fail("row_of called per row"))
    system.process(1 / 60)
    assert calls == []


def test_speed_column_scales_each_clock_and_survives_save_and_load():
    """With anim_speed, each MD2 clock advances by dt times its own speed; a save/load keeps speeds and clocks."""
    from popecs.ecs import persist
    from popecs.render.animation_system import add_animation_speed

    (world, system, _), (twin, _, _) = twin_worlds(200, 21)
    for w in (world, twin):
        add_animation_speed(w)
    cols = world.columns
    cols.anim_speed[:] = np.random.default_rng(1).uniform(0, 3, len(cols))
    system.auto = False
    md2 = cols.sprite_kind == MD2
    expect = cols.anim_time.copy()
    for dt in (1 / 60, 0.0, 0.05, 1 / 120):
        system.process(dt)
        expect[md2] += dt * cols.anim_speed[md2]
    np.testing.assert_array_equal(cols.anim_time, expect)
    persist.loads(twin, persist.dumps(world))
    np.testing.assert_array_equal(twin.columns.anim_speed, cols.anim_speed)
    np.testing.assert_array_equal(twin.columns.anim_time, cols.anim_time)
    assert persist.state_digest(twin) == persist.state_digest(world)


@pytest.mark.parametrize("speed", [False, True])
def test_compiled_step_matches_the_numpy_bulk_step(speed):
    """The compiled pass (process) and the whole-array numpy form (process_reference) agree to the bit."""
    from popecs.render.animation_system import add_animation_speed

    n, seed = 300, 13
    (wa, fast, ents_a), (wb, ref, ents_b) = twin_worlds(n, seed)
    rng = np.random.default_rng(5)
    if speed:
        for world in (wa, wb):
            add_animation_speed(world)
            world.columns.column("anim_speed")[:] = np.random.default_rng(1).uniform(0.5, 2.0, n)
    changes = 0
    for step in range(60):
        vel = rng.normal(scale=0.4, size=(n, 2))
        height = np.where(rng.random(n) < 0.3, rng.uniform(0, 0.2, n), 0.0)
        dt = 0.0 if step % 11 == 3 else float(rng.choice([1 / 120, 1 / 60]))
        kills = rng.random(n) < 0.01
        for world, ents in ((wa, ents_a), (wb, ents_b)):
            world.columns.vel[:] = vel
            world.columns.pos[:, 1] = world.border.ymin + world.columns.radius + height
            world.time += dt
            world.activate()
            for i in np.flatnonzero(kills).tolist():
                health = world.try_component(ents[i], Health)
                if health is not None:
                    health.last_hit, health.value = world.time, 0.0
        fast.auto = ref.auto = step < 50
        before = wa.columns.anim_state.copy()
        fast.process(dt)
        ref.process_reference(dt)
        changes += int((wa.columns.anim_state != before).sum())
        for name in ("anim_state", "anim_time", "heading"):
            np.testing.assert_array_equal(wa.columns.column(name), wb.columns.column(name), err_msg=f"{name} {step}")
    assert changes > 100
