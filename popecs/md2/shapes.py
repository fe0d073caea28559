"""Known meshes to build models from: a textured torus and its animated frames.

A torus of ``segments x sides`` vertices has exactly twice as many
triangles, so 64 x 32 fills the engine limits (2048 vertices, 4096
triangles). Its texture seams give distinct st indices to shared vertices,
as real models have. :func:`modelled_torus` is the same surface laid out
the way a modeller's mesh is: quads split along random diagonals and the
skin cut into islands, so its GL commands are short strips and fans like
those of real Quake II files.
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


def modelled_torus(segments: int = 16, sides: int = 8, *, seed: int = 15, island: int = 4,
                   skin_width: int = 256, skin_height: int = 128) -> TorusMesh:
    """A torus with the irregular topology of a modelled mesh (same vertices as :func:`torus`).

    Each quad is split along a diagonal chosen at random (``seed``), and the
    skin is cut into islands of ``island x island`` quads whose border
    vertices get one st index per island, as a UV layout's seams give. Quake's
    stripifier then finds strips and fans of a few triangles each (64 x 32:
    about 1,100 commands of 3 to 4 triangles, like real models) instead of
    one long strip around each ring.
    """
    if segments < 3 or sides < 3:
        raise ValueError(f"torus needs at least 3 segments and 3 sides, got {segments} x {sides}")
    if island < 1:
        raise ValueError(f"island must be at least 1 quad, got {island}")
    grid = torus(segments, sides, skin_width=skin_width, skin_height=skin_height)
    quads = segments * sides
    first, second = grid.triangles[:quads], grid.triangles[quads:]  # (a, c, b) and (a, d, c) per quad
    st_first, st_second = grid.triangle_texcoords[:quads], grid.triangle_texcoords[quads:]
    flip = np.random.default_rng(seed).random(quads) < 0.5

    def split(one: np.ndarray, two: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        a, c, b, d = one[:, 0], one[:, 1], one[:, 2], two[:, 1]
        flipped = flip[:, None]  # the other diagonal, b-d: (a, d, b) and (b, d, c), same winding
        return (np.where(flipped, np.stack([a, d, b], 1), one), np.where(flipped, np.stack([b, d, c], 1), two))

    tris = np.concatenate(split(first, second)).astype(np.int32)
    grid_st = np.concatenate(split(st_first, st_second)).astype(np.int64)
    i, j = np.divmod(np.arange(quads), sides)
    islands = np.tile((i // island) * (sides // island + 1) + j // island, 2)
    keys = grid_st * (islands.max() + 1) + islands[:, None]  # one st per (grid st, island)
    unique, inverse = np.unique(keys.ravel(), return_inverse=True)
    st_px = grid.texcoords_px[unique // (islands.max() + 1)]
    return TorusMesh(segments, sides, tris, st_px.astype(np.int32), inverse.reshape(-1, 3).astype(np.int32),
                     skin_width, skin_height)
