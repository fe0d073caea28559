"""The in-memory MD3 model: a header's frames and tags plus a list of surfaces, all numpy arrays."""
from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np

from popecs.md3.normals import decode_normals


def _same(a: object, b: object) -> bool:
    """Exact equality of two field values (arrays compared by dtype, shape and bytes: -0.0 and NaN too)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return a == b


@dataclass(eq=False, repr=False)
class MD3Surface:
    """One surface (mesh) of an MD3 model: its own vertices, triangles and shader names.

    ``positions`` float32 (frames, verts, 3) in model units (the file's
    int16 / 64, so exactly representable); ``normal_codes`` uint16
    (frames, verts) is the file's lat/lng pair and the source of truth for
    ``normals`` float32 (frames, verts, 3), unit vectors decoded from it.
    ``triangles`` int32 (tris, 3) index the vertices in the file's winding
    (clockwise seen from outside, Quake III's front faces); ``texcoords``
    float32 (verts, 2) are texture units (0..1 across the image, t down).
    ``shader_indices`` is the int32 each shader record carries (0 in files;
    the engine's handle at run time). ``layout`` is the order the four parts
    were found in (the writer keeps it so a file saves to the same bytes);
    it takes no part in equality.
    """

    name: str
    shaders: list[str]
    triangles: np.ndarray
    texcoords: np.ndarray
    positions: np.ndarray
    normal_codes: np.ndarray
    flags: int = 0
    shader_indices: list[int] = field(default_factory=list)
    layout: tuple[str, ...] = ("shaders", "triangles", "st", "xyznormal")
    _normals: np.ndarray | None = field(default=None, init=False)
    _normals_of: np.ndarray | None = field(default=None, init=False)  # the codes they were decoded from

    def __post_init__(self) -> None:
        if len(self.shader_indices) != len(self.shaders):
            self.shader_indices = [0] * len(self.shaders)

    @property
    def normals(self) -> np.ndarray:
        """float32 (frames, verts, 3) unit normals decoded from ``normal_codes``.

        Decoded on first use and cached until ``normal_codes`` is replaced by
        another array (after changing it in place, assign it again).
        """
        if self._normals is None or self._normals_of is not self.normal_codes:
            self._normals = decode_normals(self.normal_codes)
            self._normals_of = self.normal_codes
        return self._normals

    @property
    def num_frames(self) -> int:
        """Frames of vertex positions this surface holds."""
        return int(self.positions.shape[0])

    @property
    def num_vertices(self) -> int:
        """Vertices per frame."""
        return int(self.positions.shape[1])

    @property
    def num_triangles(self) -> int:
        """Triangles (shared by every frame)."""
        return int(self.triangles.shape[0])

    def interpolate(self, frame_a: int, frame_b: int, blend: float) -> tuple[np.ndarray, np.ndarray]:
        """Positions and normals (verts, 3) a fraction ``blend`` of the way from ``frame_a`` to ``frame_b``.

        Normals are lerped and renormalised, as Quake III's renderer does.
        """
        pa, pb = self.positions[frame_a], self.positions[frame_b]
        na, nb = self.normals[frame_a], self.normals[frame_b]
        t = np.float32(blend)
        pos = pa + (pb - pa) * t
        nrm = na + (nb - na) * t
        length = np.linalg.norm(nrm, axis=1, keepdims=True)
        nrm = np.where(length > 1e-12, nrm / np.where(length > 1e-12, length, 1), na)
        return pos.astype(np.float32), nrm.astype(np.float32)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MD3Surface):
            return NotImplemented
        return all(_same(getattr(self, f.name), getattr(other, f.name)) for f in fields(self)
                   if f.name not in ("layout", "_normals", "_normals_of"))

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (f"MD3Surface({self.name!r}, frames={self.num_frames}, verts={self.num_vertices}, "
                f"triangles={self.num_triangles}, shaders={self.shaders!r})")


@dataclass(eq=False, repr=False)
class MD3Model:
    """A decoded MD3 model: per-frame boxes and tags, and a list of :class:`MD3Surface`.

    ``frame_bounds`` float32 (frames, 2, 3) holds each frame's mins and
    maxs, ``frame_origins`` (frames, 3) its local origin, ``frame_radii``
    (frames,) its radius, all as stored (the file's boxes may not cover every
    vertex: see :meth:`bounding_box`). ``tag_origins`` (frames, tags, 3) and
    ``tag_axes`` (frames, tags, 3, 3) are the tags as stored (row ``i`` of an
    axis matrix is the tag's i-th axis; real files scale them, so normalise
    before use, as :mod:`popecs.md3.player` does). ``name``, ``flags`` and
    ``num_skins`` are header fields kept for saving. ``warnings`` lists the
    oddities the reader tolerated; it takes no part in equality.
    """

    frame_names: list[str]
    frame_bounds: np.ndarray
    frame_origins: np.ndarray
    frame_radii: np.ndarray
    tag_names: list[str]
    tag_origins: np.ndarray
    tag_axes: np.ndarray
    surfaces: list[MD3Surface]
    name: str = ""
    flags: int = 0
    num_skins: int = 0
    warnings: list[str] = field(default_factory=list)

    @property
    def num_frames(self) -> int:
        """Frames in the model (every surface has this many)."""
        return len(self.frame_names)

    @property
    def num_tags(self) -> int:
        """Tags per frame."""
        return len(self.tag_names)

    def tag_index(self, name: str) -> int | None:
        """The index of the tag called ``name`` (case-insensitive), or None when the model has none."""
        lowered = name.lower()
        for i, tag in enumerate(self.tag_names):
            if tag.lower() == lowered:
                return i
        return None

    def surface(self, name: str) -> MD3Surface | None:
        """The first surface called ``name`` (case-insensitive), or None."""
        lowered = name.lower()
        return next((s for s in self.surfaces if s.name.lower() == lowered), None)

    def bounding_box(self) -> tuple[np.ndarray, np.ndarray]:
        """(min, max) float32 (3,) over every vertex of every frame and surface (zeros when there are none)."""
        boxes = [(s.positions.min(axis=(0, 1)), s.positions.max(axis=(0, 1))) for s in self.surfaces
                 if s.positions.size]
        if not boxes:
            zero = np.zeros(3, np.float32)
            return zero, zero.copy()
        return (np.min([b[0] for b in boxes], axis=0).astype(np.float32),
                np.max([b[1] for b in boxes], axis=0).astype(np.float32))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MD3Model):
            return NotImplemented
        return all(_same(getattr(self, f.name), getattr(other, f.name)) for f in fields(self)
                   if f.name != "warnings")

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (f"MD3Model({self.name!r}, frames={self.num_frames}, tags={self.tag_names!r}, "
                f"surfaces={[s.name for s in self.surfaces]!r})")
