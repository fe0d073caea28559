"""Known meshes to build models from: a textured torus and its animated frames.

A torus of ``segments x sides`` vertices has exactly twice as many
triangles, so 64 x 32 fills the engine limits (2048 vertices, 4096
triangles). Its texture seams give distinct st indices to shared vertices,
as real models have.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(eq=False)
class TorusMesh:
    """Topology and skin mapping of a torus; frame positions come from :meth:`positions`."""

    segments: int  # around the main ring
    sides: int  # around the tube
    triangles: np.ndarray  # int32 (2 * segments * sides, 3), Quake winding
    texcoords_px: np.ndarray  # int (segments + 1) * (sides + 1), 2) skin pixels
    triangle_texcoords: np.ndarray  # int32 like triangles, st indices
    skin_width: int
    skin_height: int

    def positions(self, major: float = 1.0, minor: float = 0.35, twist: float = 0.0) -> np.ndarray:
        """Vertex positions (segments * sides, 3) for ring radius ``major``, tube radius ``minor``.

        ``twist`` (radians) turns the tube around itself, giving frames that
        differ in both positions and normals.
        """
        u = np.repeat(np.arange(self.segments) * (2 * np.pi / self.segments), self.sides)
        v = np.tile(np.arange(self.sides) * (2 * np.pi / self.sides), self.segments) + twist
        ring = major + minor * np.cos(v)
        return np.stack([ring * np.cos(u), ring * np.sin(u), minor * np.sin(v)], axis=1).astype(np.float32)

    def frames(self, count: int, *, major: float = 1.0, minor: float = 0.35) -> list[np.ndarray]:
        """``count`` frames of a tube that breathes and twists once around."""
        return [self.positions(major, minor * (1 + 0.2 * np.sin(2 * np.pi * k / count)), 2 * np.pi * k / count)
                for k in range(count)]


def torus(segments: int = 16, sides: int = 8, *, skin_width: int = 256, skin_height: int = 128) -> TorusMesh:
    """A torus mesh with ``segments * sides`` vertices and wrapped texture coordinates."""
    if segments < 3 or sides < 3:
        raise ValueError(f"torus needs at least 3 segments and 3 sides, got {segments} x {sides}")
    grid_i, grid_j = np.meshgrid(np.arange(segments), np.arange(sides), indexing="ij")
    i, j = grid_i.ravel(), grid_j.ravel()

    def vid(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        ids: np.ndarray = (a % segments) * sides + (b % sides)
        return ids

    def sid(a: np.ndarray, b: np.ndarray) -> np.ndarray:  # the st grid keeps the seam column and row
        ids: np.ndarray = a * (sides + 1) + b
        return ids

    a, b, c, d = vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)
    sa, sb, sc, sd = sid(i, j), sid(i + 1, j), sid(i + 1, j + 1), sid(i, j + 1)
    tris = np.concatenate([np.stack([a, c, b], 1), np.stack([a, d, c], 1)]).astype(np.int32)
    sts = np.concatenate([np.stack([sa, sc, sb], 1), np.stack([sa, sd, sc], 1)]).astype(np.int32)
    gi, gj = np.meshgrid(np.arange(segments + 1), np.arange(sides + 1), indexing="ij")
    st_px = np.stack([np.rint(gi.ravel() * (skin_width - 1) / segments),
                      np.rint(gj.ravel() * (skin_height - 1) / sides)], axis=1).astype(np.int32)
    return TorusMesh(segments, sides, tris, st_px, sts, skin_width, skin_height)
