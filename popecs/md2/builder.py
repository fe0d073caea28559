"""Building MD2 models from arrays: a known mesh with known frames, ready to :func:`save`.

Used by the tests and by content scripts. Positions are snapped to the
per-frame grid a file stores, and normals are the table normals nearest
to the area-weighted vertex normals, so ``load(save(build_model(...)))``
gives back exactly the arrays of the built model.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from popecs.md2.errors import MD2Error
from popecs.md2.glcmds import build_glcmds
from popecs.md2.model import MD2Model
from popecs.md2.normals import nearest_normal_indices
from popecs.md2.writer import quantise

Frames = Mapping[str, Sequence[np.ndarray]] | Sequence[tuple[str, np.ndarray]]


def build_model(frames: Frames, triangles: np.ndarray, texcoords_px: np.ndarray | None = None,
                triangle_texcoords: np.ndarray | None = None, *, skin_width: int = 256,
                skin_height: int = 256, skins: Sequence[str] = ()) -> MD2Model:
    """An :class:`MD2Model` from frame positions, triangles and pixel texcoords.

    ``frames`` is either a mapping animation name -> list of (verts, 3)
    position arrays (frames are named ``name01``, ``name02``...) or a list
    of (frame name, positions). ``triangles`` (tris, 3) index vertices and
    are wound as Quake II files are: clockwise seen from outside (the
    outward normal is ``cross(c - a, b - a)``). ``texcoords_px`` (num_st, 2)
    are skin pixels; ``triangle_texcoords`` defaults to ``triangles``
    (one st per vertex). GL commands are built as strips and fans.
    """
    names, positions = _frames(frames)
    tris = np.asarray(triangles, dtype=np.int32).reshape(-1, 3)
    nv = positions.shape[1]
    if tris.size and (tris.min() < 0 or tris.max() >= nv):
        raise MD2Error(f"triangles: vertex index out of range 0..{nv - 1}")
    if texcoords_px is None:
        texcoords_px = np.zeros((nv, 2))
    st_px = np.rint(np.asarray(texcoords_px, dtype=np.float64).reshape(-1, 2))
    tri_st = tris.copy() if triangle_texcoords is None else np.asarray(triangle_texcoords, np.int32).reshape(-1, 3)
    if tri_st.shape != tris.shape:
        raise MD2Error(f"triangle_texcoords has shape {tri_st.shape}, expected {tris.shape}")
    if tri_st.size and (tri_st.min() < 0 or tri_st.max() >= len(st_px)):
        raise MD2Error(f"triangle_texcoords: st index out of range 0..{len(st_px) - 1}")
    if skin_width <= 0 or skin_height <= 0:
        raise MD2Error(f"skin size is {skin_width}x{skin_height}, expected positive")

    q, scale, translate = quantise(positions)
    snapped = q.astype(np.float32) * scale[:, None] + translate[:, None]
    texcoords = np.empty(st_px.shape, np.float32)
    texcoords[:, 0] = st_px[:, 0].astype(np.float32) / np.float32(skin_width)
    texcoords[:, 1] = st_px[:, 1].astype(np.float32) / np.float32(skin_height)
    return MD2Model(
        skin_width=int(skin_width), skin_height=int(skin_height), skins=list(skins), frame_names=names,
        positions=snapped, normal_indices=vertex_normal_indices(snapped, tris), texcoords=texcoords,
        triangles=tris, triangle_texcoords=tri_st, glcmds=build_glcmds(tris, tri_st, texcoords),
        frame_scale=scale, frame_translate=translate,
    )


def _frames(frames: Frames) -> tuple[list[str], np.ndarray]:
    if isinstance(frames, Mapping):
        pairs = []
        for anim, seq in frames.items():
            width = max(2, len(str(len(seq))))
            pairs += [(f"{anim}{i + 1:0{width}d}", p) for i, p in enumerate(seq)]
    else:
        pairs = list(frames)
    if not pairs:
        raise MD2Error("frames is empty, expected at least one frame")
    arrays = [np.asarray(p, dtype=np.float32) for _, p in pairs]
    shape = arrays[0].shape
    for (name, _), arr in zip(pairs, arrays, strict=True):
        if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape != shape:
            raise MD2Error(f"frame {name!r} has shape {arr.shape}, expected {shape} like the first frame")
    return [str(name) for name, _ in pairs], np.stack(arrays)


def vertex_normal_indices(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Table normal indices (frames, verts) nearest to each frame's area-weighted vertex normals.

    Vertices no triangle touches get the up normal's nearest index.
    """
    p = np.asarray(positions, dtype=np.float32)
    tris = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    a, b, c = p[:, tris[:, 0]], p[:, tris[:, 1]], p[:, tris[:, 2]]
    face = np.cross(c - a, b - a)  # length is twice the area: area weighting for free
    nf, nv = p.shape[:2]
    acc = np.zeros((nf * nv, 3), np.float64)
    for k in range(3):  # scatter-add each face normal onto its three corners
        rows = (np.arange(nf)[:, None] * nv + tris[None, :, k]).ravel()
        for axis in range(3):
            acc[:, axis] += np.bincount(rows, weights=face[..., axis].ravel(), minlength=nf * nv)
    acc = acc.reshape(p.shape)
    lonely = np.linalg.norm(acc, axis=2) == 0
    acc[lonely] = (0.0, 0.0, 1.0)
    return nearest_normal_indices(acc)
