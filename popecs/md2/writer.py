"""Writing MD2 files: quantise frames on a per-frame grid and lay the sections out as Quake does."""
from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import BinaryIO

import numpy as np

from popecs.md2 import format as fmt
from popecs.md2.errors import MD2Error
from popecs.md2.glcmds import build_glcmds
from popecs.md2.model import GLCommand, GLCommandList, MD2Model

Target = str | os.PathLike[str] | BinaryIO | None


def save(model: MD2Model, target: Target = None, *, rebuild_glcmds: bool = False) -> bytes:
    """Write ``model`` as MD2 to a path or binary file object, and return the bytes.

    With ``target=None`` only the bytes are returned. The model's own GL
    commands are written when it has some (pass ``rebuild_glcmds=True``
    after changing triangles); otherwise strips and fans are built from
    the triangles. Raises :class:`MD2Error` when the model cannot be
    represented (counts over the engine limits, names too long, ...).
    """
    data = to_bytes(model, rebuild_glcmds=rebuild_glcmds)
    if target is None:
        return data
    if isinstance(target, (str, os.PathLike)):
        Path(target).write_bytes(data)
    else:
        target.write(data)
    return data


def quantise(positions: np.ndarray, scale: np.ndarray | None = None,
             translate: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Bytes (frames, verts, 3) uint8 plus per-frame float32 scale and translate (frames, 3).

    The given ``scale`` / ``translate`` are kept when they reproduce
    ``positions`` exactly (a loaded model saves to the same bytes);
    otherwise each frame's grid spans its bounding box, so every position
    comes back within half a quantisation step (scale / 2).
    """
    p = np.asarray(positions, dtype=np.float32)
    if p.ndim != 3 or p.shape[2] != 3:
        raise MD2Error(f"positions has shape {p.shape}, expected (frames, verts, 3)")
    if not np.isfinite(p).all():
        raise MD2Error("positions contain non-finite values, expected finite numbers")
    if scale is not None and translate is not None and _fits(p, scale, translate):
        s = np.asarray(scale, np.float32)
        t = np.asarray(translate, np.float32)
        q = np.rint((p - t[:, None]) / np.where(s > 0, s, 1)[:, None])
        return q.astype(np.uint8), s.copy(), t.copy()
    if p.shape[1] == 0:
        zeros = np.zeros((p.shape[0], 3), np.float32)
        return np.zeros(p.shape, np.uint8), zeros, zeros.copy()
    lo, hi = p.min(axis=1), p.max(axis=1)
    s = ((hi - lo) / np.float32(255)).astype(np.float32)
    safe = np.where(s > 0, s, np.float32(1))
    q = np.clip(np.rint((p - lo[:, None]) / safe[:, None]), 0, 255).astype(np.uint8)
    return q, s, lo.astype(np.float32)


def _fits(p: np.ndarray, scale: np.ndarray, translate: np.ndarray) -> bool:
    s = np.asarray(scale, np.float32)
    t = np.asarray(translate, np.float32)
    if s.shape != (p.shape[0], 3) or t.shape != s.shape or not (np.isfinite(s).all() and np.isfinite(t).all()):
        return False
    q = np.rint((p - t[:, None]) / np.where(s > 0, s, 1)[:, None])
    if q.size and (q.min() < 0 or q.max() > 255):
        return False
    return bool(np.array_equal(q.astype(np.uint8).astype(np.float32) * s[:, None] + t[:, None], p))


def _encode_name(name: str, size: int, what: str) -> bytes:
    try:
        raw = name.encode("latin-1")
    except UnicodeEncodeError as exc:
        raise MD2Error(f"{what} {name!r} is not latin-1 text") from exc
    if len(raw) >= size:
        raise MD2Error(f"{what} {name!r} is {len(raw)} bytes, expected at most {size - 1}")
    return raw


def _check_counts(model: MD2Model, nf: int, nv: int, nt: int) -> None:
    for what, count, limit in (("frames", nf, fmt.MAX_FRAMES), ("vertices", nv, fmt.MAX_VERTICES),
                               ("triangles", nt, fmt.MAX_TRIANGLES), ("skins", len(model.skins), fmt.MAX_SKINS)):
        if count > limit:
            raise MD2Error(f"cannot save {count} {what}: the engine limit is {limit}")
    for what, count in (("frames", nf), ("vertices", nv), ("triangles", nt)):
        if count == 0:
            raise MD2Error(f"cannot save a model with no {what}: Quake II refuses it")
    if len(model.frame_names) != nf:
        raise MD2Error(f"frame_names has {len(model.frame_names)} names for {nf} frames")
    if np.shape(model.normal_indices) != (nf, nv):
        raise MD2Error(f"normal_indices has shape {np.shape(model.normal_indices)}, expected {(nf, nv)}")


def _glcmd_words(commands: Sequence[GLCommand], nv: int) -> np.ndarray:
    """The GL command section's int32 words, laid out in bulk from the packed commands."""
    packed = GLCommandList.pack(commands)
    idx = packed.indices
    bad = (idx < 0) | (idx >= nv)
    if bad.any():
        k = int(np.searchsorted(packed.starts, int(np.argmax(bad)), side="right")) - 1
        raise MD2Error(f"glcmd {k}: vertex index out of range 0..{nv - 1}")
    sizes = packed.starts[1:] - packed.starts[:-1]
    words = np.zeros(len(packed) + 3 * len(idx) + 1, "<i4")  # the last word stays 0: the end
    words[3 * packed.starts[:-1] + np.arange(len(packed))] = packed.counts
    at = 3 * np.arange(len(idx)) + np.repeat(np.arange(len(packed)), sizes) + 1  # each vertex's first word
    words[at] = packed.texcoords[:, 0].view(np.int32)
    words[at + 1] = packed.texcoords[:, 1].view(np.int32)
    words[at + 2] = idx
    return words


def to_bytes(model: MD2Model, *, rebuild_glcmds: bool = False) -> bytes:
    """The MD2 file for ``model``: header, skins, st, triangles, frames, GL commands."""
    nf, nv = model.positions.shape[:2] if np.ndim(model.positions) == 3 else (0, 0)
    tris = np.asarray(model.triangles, dtype=np.int64).reshape(-1, 3)
    tri_st = np.asarray(model.triangle_texcoords, dtype=np.int64).reshape(-1, 3)
    tc = np.asarray(model.texcoords, dtype=np.float64).reshape(-1, 2)
    _check_counts(model, nf, nv, len(tris))
    if tri_st.shape != tris.shape:
        raise MD2Error(f"triangle_texcoords has shape {tri_st.shape}, expected {tris.shape}")
    if tris.size and (tris.min() < 0 or tris.max() >= nv):
        raise MD2Error(f"triangles: vertex index out of range 0..{nv - 1}")
    if tri_st.size and (tri_st.min() < 0 or tri_st.max() >= len(tc)):
        raise MD2Error(f"triangle_texcoords: st index out of range 0..{len(tc) - 1}")

    if len(tc) and (model.skin_width <= 0 or model.skin_height <= 0):
        raise MD2Error(f"skin size is {model.skin_width}x{model.skin_height} with {len(tc)} texcoords, "
                       f"expected a positive skin_width and skin_height")
    skins = b"".join(_encode_name(s, fmt.SKIN_NAME_BYTES, "skin name").ljust(fmt.SKIN_NAME_BYTES, b"\0")
                     for s in model.skins)
    st_px = np.rint(tc * np.array([model.skin_width, model.skin_height], np.float64))
    if st_px.size and (st_px.min() < -32768 or st_px.max() > 32767):
        raise MD2Error("texcoords do not fit int16 skin pixels for this skin size")
    st = np.zeros(len(tc), fmt.ST_DTYPE)
    st["s"], st["t"] = st_px.astype(np.int16).T
    tri = np.zeros(len(tris), fmt.TRIANGLE_DTYPE)
    tri["xyz"], tri["st"] = tris, tri_st

    q, scale, translate = quantise(model.positions, model.frame_scale, model.frame_translate)
    frames = np.zeros(nf, fmt.frame_dtype(nv))
    frames["scale"], frames["translate"] = scale, translate
    frames["name"] = [_encode_name(n, fmt.FRAME_NAME_BYTES, "frame name") for n in model.frame_names]
    frames["verts"][..., :3] = q
    frames["verts"][..., 3] = model.normal_indices

    commands = model.glcmds if (model.glcmds and not rebuild_glcmds) else build_glcmds(tris, tri_st, tc)
    words = _glcmd_words(commands, nv)

    sections = [skins, st.tobytes(), tri.tobytes(), frames.tobytes(), words.tobytes()]
    offsets, at = [], fmt.HEADER_BYTES
    for sec in sections:
        offsets.append(at)
        at += len(sec)
    header = np.zeros(1, fmt.HEADER_DTYPE)
    values = [fmt.MAGIC, fmt.VERSION, model.skin_width, model.skin_height, fmt.framesize_for(nv),
              len(model.skins), nv, len(tc), len(tris), len(words), nf, *offsets, at]
    for name, value in zip(fmt.HEADER_FIELDS, values, strict=True):
        header[name] = value
    return header.tobytes() + b"".join(sections)
