"""Animated MD3 players with weapons: one instanced draw per surface vs one draw_player call per player.

A frame is: advance every player's legs and torso clocks (numpy), place every
part of every player from its interpolated tags (bulk, on the CPU), draw, and
ctx.finish(). ``gpu-instanced`` draws all N players with one instanced draw
per surface (draws_per_surface stays 1 whatever N); the baseline
``per-player`` calls the same renderer once per player (N draws per surface).
``place`` rows time the CPU share alone: the bulk tag lerp and part chaining
of :meth:`~popecs.render.md3_rig.PlayerRig.place` for N players (the rest of a
frame is the GL driver's; here that is Mesa's llvmpipe, a software rasteriser).
The player is ../shared/md3's major with the BFG when present, else the box
player of popecs.render.md3_shapes, at 1280x720.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, timed_row

NAME = "md3_draw"
DESCRIPTION = "advance clocks + place parts + draw + finish of N animated MD3 players with weapons"
WIDTH, HEIGHT = 1280, 720
SHARED = Path(__file__).resolve().parents[1].parent / "shared" / "md3" / "q3shafe+trepidation" / "game-media"
MAJOR = SHARED / "pak0-gpl2data" / "models" / "players" / "major"
BFG = SHARED / "pak1-ccdata" / "models" / "weapons2" / "bfg" / "bfg.md3"


def _player():
    """(rig, skins, name): the real player with its weapon when ../shared/md3 is here, else the box player."""
    if MAJOR.is_dir() and BFG.is_file():
        from popecs.render.md3_plugin import load_rig

        entry = load_rig(MAJOR, "default", BFG)
        return entry.rig, entry.skin_images(), "major + bfg"
    from popecs.render.md3_shapes import box_player

    return box_player(), None, "box player"


def run(ctx: BenchContext) -> list[Row]:
    """Both paths at 1 and 100 players (tiny: 1 and 10)."""
    from popecs.camera import Camera
    from popecs.render import create_headless
    from popecs.render.md3_renderer import MD3Renderer

    target = create_headless(WIDTH, HEIGHT)
    try:
        rig, skins, name = _player()
        renderer = MD3Renderer(target.ctx)
        mesh = renderer.upload_player(rig, skins)
        surfaces = mesh.draw_calls()
        cam = Camera((0, 0, 64, 36), (WIDTH, HEIGHT), show_fraction=1.0)
        anims = rig.animations
        run_id, idle_id = anims.pick("LEGS_RUN", "LEGS_WALK"), anims.pick("LEGS_IDLE")
        attack_id, stand_id = anims.pick("TORSO_ATTACK"), anims.pick("TORSO_STAND")
        rows: list[Row] = []
        for n in ctx.sizes([1, 100], tiny=[1, 10]):
            rng = np.random.default_rng(n)
            pos = rng.uniform([2, 2], [62, 34], size=(n, 2))
            yaw = rng.choice([-0.6, np.pi + 0.6], size=n)
            legs_state = np.where(rng.random(n) < 0.5, run_id, idle_id)
            torso_state = np.where(rng.random(n) < 0.3, attack_id, stand_id)
            clocks = rng.uniform(0, 5, size=(2, n))
            scale = rig.unit_scale * 1.5

            def frame(per_player: bool) -> None:
                clocks[:] += 1 / 60
                legs = anims.frames(legs_state, clocks[0])
                torso = anims.frames(torso_state, clocks[1])
                target.clear((0.05, 0.05, 0.08, 1.0))
                renderer.stats.begin_frame()
                if per_player:
                    for i in range(n):  # the baseline: one call (surfaces draws) per player
                        one = slice(i, i + 1)
                        renderer.draw_player(mesh, cam, pos[one], yaw[one], scale, tuple(a[one] for a in legs),
                                             tuple(a[one] for a in torso))
                else:
                    renderer.draw_player(mesh, cam, pos, yaw, scale, legs, torso)
                target.ctx.finish()

            legs0, torso0 = anims.frames(legs_state, clocks[0]), anims.frames(torso_state, clocks[1])
            rows.append(timed_row(NAME, "place", n, lambda: rig.place(pos, yaw, scale, legs0, torso0), ctx,
                                  player=name))
            frame(False)
            draws = renderer.stats.draw_calls
            common = dict(player=name, surfaces=surfaces, resolution=f"{WIDTH}x{HEIGHT}")
            rows.append(timed_row(NAME, "gpu-instanced", n, lambda: frame(False), ctx, baseline="per-player",
                                  draw_calls=draws, draws_per_surface=draws / surfaces, **common))
            rows.append(timed_row(NAME, "per-player", n, lambda: frame(True), ctx, runs=min(ctx.runs(), 7),
                                  draw_calls=n * surfaces, draws_per_surface=float(n), **common))
        return compare(rows)
    finally:
        target.release()


if __name__ == "__main__":
    import sys

    from benchmarks.bench_sprites import _print

    _print(run(BenchContext(quick="--quick" in sys.argv, progress=lambda m: print(m, file=sys.stderr))))
