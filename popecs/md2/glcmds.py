"""Building GL commands (triangle strips and fans) from a model's triangles.

A GL command vertex carries its own texcoords, so strips are grown over
*corners*, distinct (vertex index, st index) pairs. The method is Quake's
own tool's: from each unused triangle try a strip and a fan in each of the
three rotations, greedily extended over unused neighbours, and keep the
longest. Emitted commands draw exactly the input triangles with the same
winding.
"""
from __future__ import annotations

from collections import defaultdict

import numpy as np

from popecs.md2.model import GLCommand


def build_glcmds(triangles: np.ndarray, triangle_texcoords: np.ndarray,
                 texcoords: np.ndarray) -> list[GLCommand]:
    """Strips and fans covering every triangle once, in the same winding."""
    tris = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    sts = np.asarray(triangle_texcoords, dtype=np.int64).reshape(-1, 3)
    if len(tris) == 0:
        return []
    keys = tris * (int(sts.max()) + 1) + sts
    unique, inverse = np.unique(keys.ravel(), return_inverse=True)
    corners = inverse.reshape(-1, 3).tolist()
    corner_vertex = tris.ravel()[_first_index(inverse, len(unique))].tolist()
    corner_st = sts.ravel()[_first_index(inverse, len(unique))]
    corner_uv = np.asarray(texcoords, dtype=np.float32)[corner_st] if len(corner_st) else np.zeros((0, 2))

    edges: dict[tuple[int, int], list[tuple[int, int]]] = defaultdict(list)
    for t, (a, b, c) in enumerate(corners):
        edges[(a, b)].append((t, c))
        edges[(b, c)].append((t, a))
        edges[(c, a)].append((t, b))

    used = [False] * len(corners)
    commands: list[GLCommand] = []
    for t, (a, b, c) in enumerate(corners):
        if used[t]:
            continue
        best_kind, best_tris, best_verts = "strip", [t], [a, b, c]
        for rotation in ((a, b, c), (b, c, a), (c, a, b)):
            for kind in ("strip", "fan"):
                got_tris, got_verts = _grow(kind, t, rotation, edges, used)
                if len(got_tris) > len(best_tris):
                    best_kind, best_tris, best_verts = kind, got_tris, got_verts
        for k in best_tris:
            used[k] = True
        ids = np.array(best_verts, dtype=np.int64)
        commands.append(GLCommand(best_kind, corner_uv[ids].astype(np.float32).reshape(-1, 2),
                                  np.array([corner_vertex[i] for i in best_verts], dtype=np.int32)))
    return commands


def _first_index(inverse: np.ndarray, n: int) -> np.ndarray:
    """For each unique id 0..n-1, one position in ``inverse`` where it occurs."""
    first = np.empty(n, dtype=np.int64)
    first[inverse[::-1]] = np.arange(len(inverse) - 1, -1, -1)
    return first


def _grow(kind: str, start: int, rotation: tuple[int, int, int],
          edges: dict[tuple[int, int], list[tuple[int, int]]], used: list[bool]) -> tuple[list[int], list[int]]:
    """Extend a strip or fan starting with triangle ``start`` laid out as ``rotation``."""
    verts = list(rotation)
    taken = [start]
    in_run = {start}
    while True:
        i = len(taken)  # index of the next triangle in the run
        if kind == "fan":
            edge = (verts[0], verts[-1])
        elif i % 2 == 0:
            edge = (verts[i], verts[i + 1])
        else:
            edge = (verts[i + 1], verts[i])
        for t, third in edges.get(edge, ()):
            if not used[t] and t not in in_run:
                taken.append(t)
                in_run.add(t)
                verts.append(third)
                break
        else:
            return taken, verts
