"""Index data for drawing one mesh three ways: independent triangles, indexed triangles, strips and fans.

The renderers keep one vertex per *corner* (a distinct position + texcoord
pair, the "unwelded" vertices of an MD2) and can submit them to the GPU as

- ``"triangles"``: independent triangles, ``glDrawArrays(GL_TRIANGLES)``
  over a vertex buffer of 3 corners per triangle (:func:`expand_triangles`
  gives the corner of each of those vertices);
- ``"indexed"``: ``glDrawElements(GL_TRIANGLES)``, 3 indices per triangle
  into the deduplicated corners;
- ``"strips-fans"``: the MD2 file's GL commands, every strip joined into
  one ``GL_TRIANGLE_STRIP`` index buffer and every fan into one
  ``GL_TRIANGLE_FAN`` buffer, separated by the primitive-restart index
  (:func:`join_with_restart`; moderngl turns on
  ``GL_PRIMITIVE_RESTART_FIXED_INDEX``, so the restart index is 0xFFFFFFFF):
  two draws;
- ``"strips-fans-multidraw"``: the same runs, one multi-draw per kind
  (:func:`indirect_commands`, ``glMultiDrawElementsIndirect``);
- ``"strips-only"``: the fans recut into strips (:func:`fan_as_strips`: a
  fan of up to 3 triangles is exactly a strip of the same vertices), so
  the whole mesh is one ``GL_TRIANGLE_STRIP`` draw with restart.

:func:`md2_strips_and_fans` maps an MD2's GL commands onto the corners of
``model.unwelded()`` by matching each command triangle with the file
triangle it draws, so all three ways draw the very same vertices (the
file's st texcoords; the commands' own float texcoords sit half a texel
off them) and give the same pixels. Nothing here is MD2-specific but that
one function: any triangle mesh's runs of corners can be joined the same way.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from popecs.md2.model import GLCommand, MD2Model

#: GL's fixed primitive-restart index for 32-bit indices
RESTART_INDEX = 0xFFFFFFFF
#: the ways a mesh can be submitted, see the module docstring
TOPOLOGIES = ("triangles", "indexed", "strips-fans", "strips-fans-multidraw", "strips-only")


@dataclass(frozen=True)
class StripsAndFans:
    """A mesh as runs of corner ids: triangle strips and triangle fans, in GL's winding."""

    strips: list[np.ndarray]
    fans: list[np.ndarray]

    def runs(self, kind: str) -> list[np.ndarray]:
        """The runs of ``kind`` ("strip" or "fan")."""
        if kind not in ("strip", "fan"):
            raise ValueError(f"StripsAndFans.runs: kind must be 'strip' or 'fan', got {kind!r}")
        return self.strips if kind == "strip" else self.fans

    def strips_only(self) -> StripsAndFans:
        """The same triangles with every fan recut into strips (:func:`fan_as_strips`): one primitive kind."""
        recut = [piece for fan in self.fans for piece in fan_as_strips(fan)]
        return StripsAndFans(self.strips + recut, [])

    def triangles(self) -> np.ndarray:
        """(T, 3) corner ids of every triangle the runs draw, in GL's winding (for checks)."""
        parts = [run_triangles("strip", r) for r in self.strips] + [run_triangles("fan", r) for r in self.fans]
        return np.concatenate(parts) if parts else np.zeros((0, 3), np.int64)

    def vertices_submitted(self, restart: bool = True) -> int:
        """Indices sent per instance: every run's corners, plus one restart index between runs of a kind."""
        total = 0
        for runs in (self.strips, self.fans):
            total += sum(len(r) for r in runs) + (max(len(runs) - 1, 0) if restart else 0)
        return total


def run_triangles(kind: str, run: np.ndarray) -> np.ndarray:
    """(len(run) - 2, 3) corner ids of the triangles a strip or fan draws, in GL's winding."""
    run = np.asarray(run, dtype=np.int64)
    k = max(len(run) - 2, 0)
    i = np.arange(k)
    if kind == "fan":
        return np.stack([np.full(k, run[0] if len(run) else 0), run[i + 1], run[i + 2]], axis=1)
    if kind != "strip":
        raise ValueError(f"run_triangles: kind must be 'strip' or 'fan', got {kind!r}")
    odd = i % 2 == 1
    return np.stack([np.where(odd, run[i + 1], run[i]), np.where(odd, run[i], run[i + 1]), run[i + 2]], axis=1)


def fan_as_strips(fan: np.ndarray) -> list[np.ndarray]:
    """A fan (hub, r0, r1, ...) as strips drawing the same triangles in the same winding.

    Every 3 triangles (hub, r_j, r_j+1) .. (hub, r_j+2, r_j+3) are the strip
    (r_j, r_j+1, hub, r_j+2, r_j+3), as many vertices as the fan spends on
    them; a last 1 or 2 triangles are (r_j, r_j+1, hub[, r_j+2]).
    """
    fan = np.asarray(fan, dtype=np.int64)
    hub, rim = fan[:1], fan[1:]
    pieces = []
    for j in range(0, len(rim) - 1, 3):
        part = rim[j:j + 4]
        pieces.append(np.concatenate([part[:2], hub, part[2:]]))
    return pieces


def join_with_restart(runs: Sequence[np.ndarray]) -> np.ndarray:
    """The runs end to end as one uint32 index buffer, :data:`RESTART_INDEX` between consecutive runs."""
    if not runs:
        return np.zeros(0, np.uint32)
    pieces: list[np.ndarray] = []
    marker = np.array([RESTART_INDEX], np.uint32)
    for r in runs:
        if pieces:
            pieces.append(marker)
        pieces.append(np.asarray(r, dtype=np.uint32))
    return np.concatenate(pieces)


def indirect_commands(runs: Sequence[np.ndarray], instances: int) -> np.ndarray:
    """(len(runs), 5) uint32 ``DrawElementsIndirectCommand`` rows drawing each run of the joined buffer.

    Each row is (count, instanceCount, firstIndex, baseVertex, baseInstance)
    with ``firstIndex`` into :func:`join_with_restart`'s buffer of the same
    runs, so one buffer serves both the restart draw and the multi-draw.
    """
    lengths = np.array([len(r) for r in runs], dtype=np.int64)
    first = np.concatenate([[0], np.cumsum(lengths + 1)[:-1]]) if len(lengths) else lengths
    out = np.zeros((len(lengths), 5), np.uint32)
    out[:, 0] = lengths
    out[:, 1] = instances
    out[:, 2] = first
    return out


def expand_triangles(indices: np.ndarray) -> np.ndarray:
    """The corner of each vertex of independent triangles: the (T, 3) indices flattened to (3T,) int64."""
    return np.asarray(indices, dtype=np.int64).reshape(-1)


def degenerate(tris: np.ndarray) -> np.ndarray:
    """(T,) bool: triangles with a vertex twice (they cover no pixels)."""
    t = np.asarray(tris).reshape(-1, 3)
    same: np.ndarray = (t[:, 0] == t[:, 1]) | (t[:, 1] == t[:, 2]) | (t[:, 0] == t[:, 2])
    return same


def _canonical(tris: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Key of each triangle up to rotation (winding kept) and the rotation that starts it at its least vertex."""
    rot = np.argmin(tris, axis=1)
    rows = np.arange(len(tris))[:, None]
    turned = tris[rows, (rot[:, None] + np.arange(3)) % 3]
    return (turned[:, 0] * n + turned[:, 1]) * n + turned[:, 2], rot


def _occurrence(keys: np.ndarray) -> np.ndarray:
    """For each key, how many equal keys come before it (0 for the first copy)."""
    order = np.argsort(keys, kind="stable")
    ranked = keys[order]
    starts = np.flatnonzero(np.r_[True, ranked[1:] != ranked[:-1]])
    rank = np.arange(len(keys)) - np.repeat(starts, np.diff(np.r_[starts, len(keys)]))
    out = np.empty(len(keys), np.int64)
    out[order] = rank
    return out


def _commands(model: MD2Model) -> list[GLCommand]:
    if model.glcmds:
        return [c for c in model.glcmds if len(c.indices) >= 3]
    from popecs.md2.glcmds import build_glcmds

    return build_glcmds(model.triangles, model.triangle_texcoords, model.texcoords)


def md2_strips_and_fans(model: MD2Model) -> StripsAndFans:
    """The model's GL commands as strips and fans of ``model.unwelded()`` corner ids.

    Every command triangle is matched with the file triangle that has the
    same vertices in the same winding, which gives its corners (and so its
    texcoords); a degenerate command triangle (a join inside a strip) is
    kept, its lone vertices given any corner of their model vertex. A command whose
    triangles do not all match, or whose shared
    vertices would need different texcoords, is split into one 3-corner
    strip per matched triangle (unmatched ones are dropped: the file's
    triangle list is what the other two ways draw); file triangles no
    command covers are added the same way. A model without GL commands
    gets them built from its triangles (popecs.md2.glcmds).
    """
    um = model.unwelded()
    corners = np.asarray(um.indices, dtype=np.int64).reshape(-1, 3)
    file_tris = np.asarray(model.triangles, dtype=np.int64).reshape(-1, 3)
    commands = _commands(model)
    if not commands or len(file_tris) == 0:
        return StripsAndFans([], [])
    n = max(int(model.num_vertices), 1)
    lengths = np.array([len(c.indices) for c in commands], dtype=np.int64)
    is_fan = np.array([c.kind == "fan" for c in commands])
    flat = np.concatenate([np.asarray(c.indices, dtype=np.int64) for c in commands])
    starts = np.concatenate([[0], np.cumsum(lengths)[:-1]])
    ntri = lengths - 2
    cmd = np.repeat(np.arange(len(commands)), ntri)
    i = np.arange(int(ntri.sum())) - np.repeat(np.concatenate([[0], np.cumsum(ntri)[:-1]]), ntri)
    s, fan, odd = starts[cmd], is_fan[cmd], i % 2 == 1
    pos = np.stack([np.where(fan, s, np.where(odd, s + i + 1, s + i)),
                    np.where(fan, s + i + 1, np.where(odd, s + i, s + i + 1)), s + i + 2], axis=1)
    verts = np.clip(flat[pos], 0, n - 1)

    ckey, crot = _canonical(verts, n)
    fkey, frot = _canonical(np.clip(file_tris, 0, n - 1), n)
    order = np.argsort(fkey, kind="stable")
    sorted_keys = fkey[order]
    first = np.searchsorted(sorted_keys, ckey)
    at = np.clip(first + _occurrence(ckey), 0, len(order) - 1)  # the j-th copy of a triangle -> the j-th file copy
    at = np.where(sorted_keys[at] == ckey, at, np.clip(first, 0, len(order) - 1))
    matched = (sorted_keys[at] == ckey) & ~degenerate(verts) & (flat[pos] < n).all(axis=1)
    t = order[at]
    slot = (frot[t][:, None] + np.arange(3)[None, :] - crot[:, None]) % 3
    tri_corners = corners[t[:, None], slot]                 # (K, 3) corners of each command triangle

    corner_at = np.full(len(flat), -1, np.int64)
    corner_at[pos[matched].ravel()] = tri_corners[matched].ravel()
    consistent = matched & (corner_at[pos] == tri_corners).all(axis=1)
    # a degenerate triangle inside a run (a tool's join) draws nothing, whatever the texcoords of a
    # vertex only it uses: give such a vertex any corner of its model vertex
    any_corner = np.full(n, -1, np.int64)
    vertex_ids = np.asarray(um.vertex_ids, dtype=np.int64)
    any_corner[vertex_ids[::-1]] = np.arange(len(vertex_ids) - 1, -1, -1)
    unset = (corner_at < 0) & (flat < n)
    corner_at[unset] = any_corner[flat[unset]]
    consistent |= degenerate(verts) & (corner_at[pos] >= 0).all(axis=1)
    whole = np.ones(len(commands), bool)
    np.logical_and.at(whole, cmd, consistent)

    strips: list[np.ndarray] = []
    fans: list[np.ndarray] = []
    for c in np.flatnonzero(whole).tolist():
        run = corner_at[starts[c]:starts[c] + lengths[c]]
        (fans if is_fan[c] else strips).append(run)
    broken = matched & ~whole[cmd]
    strips.extend(list(tri_corners[broken]))
    covered = np.zeros(len(file_tris), bool)
    covered[t[matched]] = True
    covered |= np.isin(fkey, ckey[matched])                 # duplicates of a drawn triangle
    missing = ~covered & ~degenerate(file_tris)
    strips.extend(list(corners[missing]))
    return StripsAndFans(strips, fans)
