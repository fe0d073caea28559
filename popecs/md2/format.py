"""The MD2 file layout: header fields, engine limits and numpy record dtypes.

Everything here is a fact of Quake II's ``qfiles.h``; the reader and the
writer share it so that they can never disagree about the layout.
"""
from __future__ import annotations

import numpy as np

MAGIC = 844121161  # b"IDP2" read as a little-endian int32
VERSION = 8

MAX_TRIANGLES = 4096
MAX_VERTICES = 2048
MAX_FRAMES = 512
MAX_SKINS = 32
SKIN_NAME_BYTES = 64
FRAME_NAME_BYTES = 16
FRAME_HEADER_BYTES = 40  # scale[3] + translate[3] + name[16]
NUM_NORMALS = 162

HEADER_FIELDS = (
    "magic", "version", "skin_width", "skin_height", "framesize",
    "num_skins", "num_xyz", "num_st", "num_tris", "num_glcmds", "num_frames",
    "ofs_skins", "ofs_st", "ofs_tris", "ofs_frames", "ofs_glcmds", "ofs_end",
)
HEADER_DTYPE = np.dtype([(name, "<i4") for name in HEADER_FIELDS])
HEADER_BYTES = HEADER_DTYPE.itemsize  # 68

#: Upper bound of each count field (None: no engine limit, only the file size).
COUNT_LIMITS: dict[str, int | None] = {
    "num_skins": MAX_SKINS,
    "num_xyz": MAX_VERTICES,
    "num_st": None,
    "num_tris": MAX_TRIANGLES,
    "num_glcmds": None,
    "num_frames": MAX_FRAMES,
}

#: Counts Quake II requires to be at least 1 ("model has no vertices / triangles / frames").
NONZERO_COUNTS = ("num_xyz", "num_tris", "num_frames")

SKIN_DTYPE = np.dtype((np.bytes_, SKIN_NAME_BYTES))
ST_DTYPE = np.dtype([("s", "<i2"), ("t", "<i2")])
TRIANGLE_DTYPE = np.dtype([("xyz", "<u2", (3,)), ("st", "<u2", (3,))])
GLCMD_VERTEX_DTYPE = np.dtype([("s", "<f4"), ("t", "<f4"), ("index", "<i4")])


def frame_dtype(num_xyz: int) -> np.dtype:
    """The record of one frame: scale, translate, name, then ``num_xyz`` packed vertices.

    Each vertex is 4 bytes: x, y, z (uint8, to be scaled) and a normal index.
    """
    return np.dtype([
        ("scale", "<f4", (3,)),
        ("translate", "<f4", (3,)),
        ("name", np.bytes_, FRAME_NAME_BYTES),
        ("verts", "u1", (num_xyz, 4)),
    ])


def framesize_for(num_xyz: int) -> int:
    """The byte size of one frame with ``num_xyz`` vertices (40 + 4 * num_xyz)."""
    return FRAME_HEADER_BYTES + 4 * num_xyz
