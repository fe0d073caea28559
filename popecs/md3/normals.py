"""MD3 normals: the 16-bit latitude/longitude code and unit vectors, both ways, in bulk.

The low byte is the longitude ``lng`` (angle from +z), the high byte the
latitude ``lat`` (azimuth in the xy plane), each 256 steps per turn as
Quake III's renderer reads them (its sine table)::

    n = (cos lat * sin lng, sin lat * sin lng, cos lng)

Decoding is one lookup in a 65,536-entry table built on first use.
"""
from __future__ import annotations

import math

import numpy as np

_TABLE: np.ndarray | None = None


def normal_table() -> np.ndarray:
    """float32 (65536, 3): the unit normal of every 16-bit code (built once)."""
    global _TABLE
    if _TABLE is None:
        codes = np.arange(65536, dtype=np.uint32)
        step = 2.0 * math.pi / 256.0
        lat = (codes >> 8).astype(np.float64) * step
        lng = (codes & 0xFF).astype(np.float64) * step
        table = np.empty((65536, 3), np.float64)
        table[:, 0] = np.cos(lat) * np.sin(lng)
        table[:, 1] = np.sin(lat) * np.sin(lng)
        table[:, 2] = np.cos(lng)
        table /= np.linalg.norm(table, axis=1, keepdims=True)
        _TABLE = table.astype(np.float32)
        _TABLE.setflags(write=False)
    return _TABLE


def decode_normals(codes: np.ndarray) -> np.ndarray:
    """float32 unit vectors (..., 3) for uint16 normal codes of any shape."""
    return normal_table()[np.asarray(codes, dtype=np.uint16)]


def encode_normals(normals: np.ndarray) -> np.ndarray:
    """uint16 codes (...) for vectors (..., 3) (normalised first; a zero vector encodes as +z).

    ``decode_normals(encode_normals(n))`` is within half a step (0.7 degrees
    in each angle) of ``n / |n|``.
    """
    n = np.asarray(normals, dtype=np.float64)
    length = np.linalg.norm(n, axis=-1)
    safe = np.where(length > 0, length, 1.0)[..., None]
    unit = np.where(length[..., None] > 0, n / safe, np.array([0.0, 0.0, 1.0]))
    steps = 256.0 / (2.0 * math.pi)
    lng = np.rint(np.arccos(np.clip(unit[..., 2], -1.0, 1.0)) * steps).astype(np.int64)
    lat = np.rint(np.arctan2(unit[..., 1], unit[..., 0]) * steps).astype(np.int64)
    pole = (lng == 0) | (lng == 128)
    lat = np.where(pole, 0, lat)
    codes: np.ndarray = (((lat & 0xFF) << 8) | (lng & 0xFF)).astype(np.uint16)
    return codes
