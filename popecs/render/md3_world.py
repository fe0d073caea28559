"""The MD3 layer of :class:`~popecs.render.world_renderer.WorldRenderer`: every MD3 row of the world, drawn in bulk.

Rows whose ``sprite_kind`` is md3 are grouped by player (``sprite_layer``);
for each player one :class:`~popecs.render.world_renderer.Batch` carries the
instance positions, yaws (heading turned toward the viewer, as the MD2
critters), scales, tints (the sprite's ``color`` column: white draws the skin
as it is) and both clocks' frame pairs, and drawing it issues one
draw call per surface of the player's parts, however many rows show it.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import moderngl
import numpy as np

from popecs.render.components import KIND_CODES
from popecs.render.md3_animation import TORSO_STATE, TORSO_TIME
from popecs.render.md3_renderer import MD3Renderer, PlayerMesh
from popecs.render.stats import RenderStats

if TYPE_CHECKING:
    from popecs.camera import Camera
    from popecs.ecs.columns import Columns
    from popecs.render.md3_plugin import PlayerEntry
    from popecs.render.world_renderer import Batch

MD3 = KIND_CODES["md3"]


class MD3Layer:
    """The players' GPU meshes and the per-frame packing of the MD3 rows (uploaded once, at start)."""

    def __init__(self, ctx: moderngl.Context, stats: RenderStats, players: list[PlayerEntry],
                 view_turn: float = 0.6) -> None:
        self.renderer = MD3Renderer(ctx, stats)
        self.players = list(players)
        self.meshes: list[PlayerMesh] = [self.renderer.upload_player(p.rig, p.skin_images()) for p in self.players]
        self.view_turn = float(view_turn)
        self.unit_scales = np.array([p.rig.unit_scale for p in self.players] or [1.0])
        self.reach = np.array([p.rig.reach for p in self.players] or [1.0])

    def grow(self, extent: np.ndarray, cols: Columns, perspective_growth: float = 1.0) -> None:
        """Widen the MD3 rows' drawn extents (radius times sprite scale) to their players' reach, in place."""
        rows = np.flatnonzero(cols.sprite_kind == MD3)
        if len(rows):
            layer = np.clip(cols.sprite_layer[rows], 0, len(self.reach) - 1)
            extent[rows] *= np.maximum(self.reach[layer] * perspective_growth, 1.0)

    def batches(self, cols: Columns, kind: np.ndarray, src: np.ndarray, pos: np.ndarray,
                size: np.ndarray) -> list[Batch]:
        """One batch per player among the instances in view (``kind``, ``src``, ``pos`` as WorldRenderer.pack has)."""
        from popecs.render.world_renderer import Batch, WorldRenderer

        out: list[Batch] = []
        if not self.meshes or TORSO_STATE not in cols.names:
            return out
        torso_state, torso_time = cols.column(TORSO_STATE), cols.column(TORSO_TIME)
        for index, sel, rows in WorldRenderer._batches(cols.sprite_layer, src, kind == MD3):  # one per player
            if index >= len(self.meshes):
                continue
            anims = self.players[index].rig.animations
            heading = cols.heading[rows]
            yaw = heading + np.where(np.cos(heading) >= 0, -self.view_turn, self.view_turn)
            legs = anims.frames(np.clip(cols.anim_state[rows], 0, len(anims.names) - 1), cols.anim_time[rows])
            torso = anims.frames(np.clip(torso_state[rows], 0, len(anims.names) - 1), torso_time[rows])
            out.append(Batch("md3", index, pos[sel], size[rows] * self.unit_scales[index], cols.color[rows], yaw,
                             frames=legs, torso=torso))
        return out

    def draw(self, batch: Batch, view: Camera | np.ndarray) -> None:
        """Draw one player batch: one instanced draw per surface."""
        assert batch.frames is not None and batch.torso is not None, "an md3 batch carries both clocks"
        self.renderer.draw_player(self.meshes[batch.key], view, batch.pos, batch.headings, batch.sizes,
                                  batch.frames, batch.torso, batch.colors)

    def release(self) -> None:
        """Free the meshes and skins."""
        for mesh in self.meshes:
            mesh.release()
        self.renderer.release()
