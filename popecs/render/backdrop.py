"""Backdrop: flat hills and clouds behind the critters, pure decoration drawn in two instanced calls.

Scenery is view-only: it is made from its own seed, never touches the
world's columns or RNG, and so never changes the simulation or its digest.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from popecs.camera import Camera
from popecs.ecs.border import Border
from popecs.render.sprites import SpriteRenderer

SIDES = 40  # enough for a disc to look round


class Backdrop:
    """Hills along the bottom of the border and clouds in its upper third."""

    def __init__(self, border: Border, *, hills: int = 0, clouds: int = 0, seed: int = 0,
                 hill_color: Sequence[float] = (0.42, 0.68, 0.35),
                 cloud_color: Sequence[float] = (1.0, 1.0, 1.0, 0.85)) -> None:
        rng = np.random.default_rng(seed)
        self.border = b = border
        h = b.height
        hill_r = rng.uniform(0.18, 0.4, hills) * h
        self.hills = (np.stack([rng.uniform(b.xmin, b.xmax, hills), b.ymin - hill_r * rng.uniform(0.35, 0.7, hills)],
                               axis=1), hill_r, self._colors(hill_color, hills, rng, 0.08))
        puffs, pos, radius = 5, [], []
        for _ in range(clouds):  # a cloud is a few overlapping discs
            cx, cy = rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin + 0.62 * h, b.ymax - 0.08 * h)
            size = rng.uniform(0.05, 0.09) * h
            for k in range(puffs):
                pos.append((cx + (k - puffs / 2) * size * 0.8, cy + rng.uniform(-0.3, 0.3) * size))
                radius.append(size * rng.uniform(0.7, 1.2))
        n = len(radius)
        self.clouds = (np.array(pos, np.float64).reshape(n, 2), np.array(radius, np.float64),
                       self._colors(cloud_color, n, rng, 0.0))

    @staticmethod
    def _colors(color: Sequence[float], n: int, rng: np.random.Generator, jitter: float) -> np.ndarray:
        c = np.array(tuple(color) + ((1.0,) if len(color) == 3 else ()), np.float32)
        out = np.tile(c, (n, 1))
        if jitter and n:
            out[:, :3] = np.clip(out[:, :3] * rng.uniform(1 - jitter, 1 + jitter, (n, 1)), 0, 1)
        return out

    def draw(self, sprites: SpriteRenderer, camera: Camera, floor: float | None = None) -> None:
        """Draw the clouds, then the hills (at most two draw calls), none of it below ``floor``.

        ``floor`` is the world y of the ground line (default: the border's
        bottom); what lies under it is cut off with a scissor, so scenery never
        shows beneath the ground whatever the zoom or window size.
        """
        floor = self.border.ymin if floor is None else float(floor)
        ctx = sprites.ctx
        x, y, w, h = ctx.viewport
        rows_below = round(h - float(camera.world_to_screen((0.0, floor))[1]))  # pixel rows under the floor
        if rows_below >= h:
            return  # the whole view is under the ground
        previous = ctx.scissor
        ctx.scissor = (x, y + max(0, rows_below), w, h - max(0, rows_below))
        try:
            for pos, radius, colors in (self.clouds, self.hills):  # two layers, each one draw
                if len(radius):
                    sprites.draw_polygons(camera, SIDES, pos, radius, colors)
        finally:
            ctx.scissor = previous
