"""The MD3 file layout: header fields, Quake III's limits and numpy record dtypes.

Everything here is a fact of Quake III's ``qfiles.h``; the reader and the
writer share it so that they can never disagree about the layout. All
numbers are little-endian; every offset in a surface header is relative to
the surface's own start.
"""
from __future__ import annotations

import numpy as np

IDENT = 860898377  # b"IDP3" read as a little-endian int32
IDENT_BYTES = b"IDP3"
VERSION = 15

MAX_QPATH = 64
MAX_FRAMES = 1024       # MD3_MAX_FRAMES
MAX_TAGS = 16           # MD3_MAX_TAGS (per frame)
MAX_SURFACES = 32       # MD3_MAX_SURFACES (real files exceed it: only warned about)
MAX_SHADERS = 256       # MD3_MAX_SHADERS (per surface)
MAX_VERTS = 4096        # MD3_MAX_VERTS (per surface)
MAX_TRIANGLES = 8192    # MD3_MAX_TRIANGLES (per surface)
FRAME_NAME_BYTES = 16
XYZ_SCALE = 1.0 / 64    # MD3_XYZ_SCALE: int16 positions are in 1/64 model units

HEADER_FIELDS = (
    "ident", "version", "name", "flags", "num_frames", "num_tags", "num_surfaces", "num_skins",
    "ofs_frames", "ofs_tags", "ofs_surfaces", "ofs_eof",
)
HEADER_DTYPE = np.dtype([
    ("ident", "<i4"), ("version", "<i4"), ("name", "S64"), ("flags", "<i4"),
    ("num_frames", "<i4"), ("num_tags", "<i4"), ("num_surfaces", "<i4"), ("num_skins", "<i4"),
    ("ofs_frames", "<i4"), ("ofs_tags", "<i4"), ("ofs_surfaces", "<i4"), ("ofs_eof", "<i4"),
])
HEADER_BYTES = HEADER_DTYPE.itemsize  # 108

FRAME_DTYPE = np.dtype([
    ("mins", "<f4", (3,)), ("maxs", "<f4", (3,)), ("origin", "<f4", (3,)), ("radius", "<f4"),
    ("name", "S16"),
])  # 56 bytes
TAG_DTYPE = np.dtype([("name", "S64"), ("origin", "<f4", (3,)), ("axis", "<f4", (3, 3))])  # 112 bytes

SURFACE_FIELDS = (
    "ident", "name", "flags", "num_frames", "num_shaders", "num_verts", "num_triangles",
    "ofs_triangles", "ofs_shaders", "ofs_st", "ofs_xyznormal", "ofs_end",
)
SURFACE_DTYPE = np.dtype([
    ("ident", "<i4"), ("name", "S64"), ("flags", "<i4"), ("num_frames", "<i4"), ("num_shaders", "<i4"),
    ("num_verts", "<i4"), ("num_triangles", "<i4"), ("ofs_triangles", "<i4"), ("ofs_shaders", "<i4"),
    ("ofs_st", "<i4"), ("ofs_xyznormal", "<i4"), ("ofs_end", "<i4"),
])
SURFACE_BYTES = SURFACE_DTYPE.itemsize  # 108

SHADER_DTYPE = np.dtype([("name", "S64"), ("index", "<i4")])  # 68 bytes
TRIANGLE_DTYPE = np.dtype(("<i4", (3,)))  # 12 bytes
ST_DTYPE = np.dtype(("<f4", (2,)))  # 8 bytes
XYZNORMAL_DTYPE = np.dtype([("xyz", "<i2", (3,)), ("normal", "<u2")])  # 8 bytes

#: The four parts of a surface, in qfiles.h order, with the byte size of one record of each.
SURFACE_PARTS: dict[str, int] = {
    "shaders": SHADER_DTYPE.itemsize,
    "triangles": TRIANGLE_DTYPE.itemsize,
    "st": ST_DTYPE.itemsize,
    "xyznormal": XYZNORMAL_DTYPE.itemsize,
}
