"""Building MD3 models from arrays: known surfaces, frames and tags, ready to :func:`~popecs.md3.save`.

Used by the tests, the documentation and content scripts. Positions are
snapped to the file's 1/64 grid and normals are encoded to the file's
lat/lng codes (from the geometry when not given), so
``load(save(build_model(...)))`` gives back exactly the built model. Frame
boxes, origins and radii are computed from the vertices, as exporters do.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from popecs.md3 import format as fmt
from popecs.md3.errors import MD3Error
from popecs.md3.model import MD3Model, MD3Surface
from popecs.md3.normals import encode_normals


@dataclass
class SurfaceSpec:
    """One surface to build: ``positions`` (frames, verts, 3), ``triangles`` (tris, 3), ``texcoords`` (verts, 2).

    ``triangles`` are wound as MD3 files are: clockwise seen from outside
    (the outward normal is ``cross(c - a, b - a)``). ``normals``
    (frames, verts, 3) default to the area-weighted vertex normals of that
    winding.
    """

    name: str
    positions: np.ndarray
    triangles: np.ndarray
    texcoords: np.ndarray | None = None
    shaders: Sequence[str] = ()
    normals: np.ndarray | None = None


def vertex_normals(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted outward vertex normals (frames, verts, 3) of clockwise-wound triangles (zero where unused)."""
    p = np.asarray(positions, np.float64)
    t = np.asarray(triangles, np.intp).reshape(-1, 3)
    if not t.size:
        return np.zeros_like(p)
    a, b, c = p[:, t[:, 0]], p[:, t[:, 1]], p[:, t[:, 2]]
    face = np.swapaxes(np.cross(c - a, b - a), 0, 1)  # (tris, frames, 3)
    by_vertex = np.zeros((p.shape[1], p.shape[0], 3))
    for corner in range(3):
        np.add.at(by_vertex, t[:, corner], face)
    out = np.swapaxes(by_vertex, 0, 1)
    length = np.linalg.norm(out, axis=2, keepdims=True)
    normals: np.ndarray = np.where(length > 0, out / np.where(length > 0, length, 1), 0.0)
    return normals


def build_surface(spec: SurfaceSpec) -> MD3Surface:
    """The :class:`MD3Surface` for ``spec``, on the file's grid (MD3Error for shapes that do not fit)."""
    p = np.asarray(spec.positions, np.float64)
    if p.ndim != 3 or p.shape[2] != 3:
        raise MD3Error(f"surface {spec.name!r}: positions has shape {p.shape}, expected (frames, verts, 3)")
    nf, nv = p.shape[:2]
    tris = np.asarray(spec.triangles, np.int32).reshape(-1, 3)
    if tris.size and (tris.min() < 0 or tris.max() >= nv):
        raise MD3Error(f"surface {spec.name!r}: triangles index vertices outside 0..{nv - 1}")
    grid = np.rint(p * 64.0)
    if grid.size and (not np.isfinite(grid).all() or grid.min() < -32768 or grid.max() > 32767):
        raise MD3Error(f"surface {spec.name!r}: positions must be finite and within -512..511.98 model units")
    positions = (grid / 64.0).astype(np.float32)
    tc = np.zeros((nv, 2), np.float32) if spec.texcoords is None else np.asarray(spec.texcoords, np.float32)
    if tc.shape != (nv, 2):
        raise MD3Error(f"surface {spec.name!r}: texcoords has shape {tc.shape}, expected {(nv, 2)}")
    normals = vertex_normals(positions, tris) if spec.normals is None else np.asarray(spec.normals, np.float64)
    if normals.shape != (nf, nv, 3):
        raise MD3Error(f"surface {spec.name!r}: normals has shape {normals.shape}, expected {(nf, nv, 3)}")
    return MD3Surface(name=spec.name, shaders=list(spec.shaders), triangles=tris, texcoords=tc.copy(),
                      positions=positions, normal_codes=encode_normals(normals))


def build_model(surfaces: Sequence[SurfaceSpec], *, frame_names: Sequence[str] | None = None,
                tags: Mapping[str, tuple[np.ndarray, np.ndarray]] | None = None, name: str = "") -> MD3Model:
    """An :class:`MD3Model` from surfaces (each with the same number of frames) and tags.

    ``tags`` maps a tag name to (origins (frames, 3), axes (frames, 3, 3)),
    rows of ``axes`` being the tag's x, y and z axes (a single (3,) origin
    or (3, 3) axes is used for every frame). Frame names default to
    ``frame1, frame2, ...``.
    """
    built = [build_surface(s) for s in surfaces]
    counts = {s.num_frames for s in built}
    if len(counts) > 1:
        raise MD3Error(f"surfaces have different frame counts {sorted(counts)}, expected one")
    nf = counts.pop() if counts else len(frame_names or ()) or 1
    names = list(frame_names) if frame_names is not None else [f"frame{i + 1}" for i in range(nf)]
    if len(names) != nf:
        raise MD3Error(f"{len(names)} frame names for {nf} frames")
    if not 1 <= nf <= fmt.MAX_FRAMES:
        raise MD3Error(f"{nf} frames, expected 1..{fmt.MAX_FRAMES}")
    tag_names = list(tags or {})
    origins = np.zeros((nf, len(tag_names), 3), np.float32)
    axes = np.zeros((nf, len(tag_names), 3, 3), np.float32)
    for k, tag in enumerate(tag_names):
        o, a = (tags or {})[tag]
        origins[:, k] = np.broadcast_to(np.asarray(o, np.float32), (nf, 3))
        axes[:, k] = np.broadcast_to(np.asarray(a, np.float32), (nf, 3, 3))
    present = [s.positions for s in built if s.num_vertices]
    if present:
        every = np.concatenate(present, axis=1)
        lo, hi = every.min(axis=1), every.max(axis=1)
    else:
        lo = hi = np.zeros((nf, 3), np.float32)
    bounds = np.stack([lo, hi], axis=1).astype(np.float32)
    radii = np.linalg.norm(np.maximum(np.abs(lo), np.abs(hi)), axis=1).astype(np.float32)
    return MD3Model(frame_names=names, frame_bounds=bounds, frame_origins=np.zeros((nf, 3), np.float32),
                    frame_radii=radii, tag_names=tag_names, tag_origins=origins, tag_axes=axes, surfaces=built,
                    name=name)


def box(size: tuple[float, float, float] = (8.0, 8.0, 8.0), centre: tuple[float, float, float] = (0.0, 0.0, 0.0),
        frames: int = 1, name: str = "box", shaders: Sequence[str] = ()) -> SurfaceSpec:
    """A box surface (8 corners, 12 clockwise triangles) ``frames`` times over, for tests and examples."""
    half = np.asarray(size, np.float64) / 2
    corners = np.array([[x, y, z] for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)], np.float64) * half + centre
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]  # outward CCW
    tris = np.array([t for a, b, c, d in quads for t in ((a, c, b), (a, d, c))], np.int32)  # made clockwise
    tc = np.stack([(corners[:, 0] > centre[0]), (corners[:, 2] > centre[2])], axis=1).astype(np.float32)
    return SurfaceSpec(name, np.broadcast_to(corners, (frames, 8, 3)).copy(), tris, tc, shaders)
