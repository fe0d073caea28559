"""Writing MD3 files: the header, frames, tags, then each surface's header and parts, as Quake III lays them out.

Positions are written as int16 in 1/64 units (a loaded model's positions
are exactly on that grid, so it saves to the same numbers); normals from
``normal_codes``. Each surface's parts keep the order they were read in
(``MD3Surface.layout``), so a canonical file saves to the same bytes.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import BinaryIO

import numpy as np

from popecs.md3 import format as fmt
from popecs.md3.errors import MD3Error
from popecs.md3.model import MD3Model, MD3Surface

Target = str | os.PathLike[str] | BinaryIO | None


def save(model: MD3Model, target: Target = None) -> bytes:
    """Write ``model`` as MD3 to a path or binary file object, and return the bytes.

    With ``target=None`` only the bytes are returned. Raises
    :class:`MD3Error` when the model cannot be represented (counts beyond
    the format's limits, names too long, positions outside int16 / 64,
    mismatched array shapes).
    """
    data = to_bytes(model)
    if target is None:
        return data
    if isinstance(target, (str, os.PathLike)):
        try:
            Path(target).write_bytes(data)
        except OSError as exc:
            raise MD3Error(f"cannot write MD3 file {os.fspath(target)!r}: {exc.strerror or exc}") from exc
    else:
        target.write(data)
    return data


def encode_name(name: str, size: int, what: str) -> bytes:
    """``name`` as a NUL-padded field of ``size`` bytes; MD3Error when it does not fit (a NUL must end it)."""
    try:
        raw = name.encode("latin-1")
    except UnicodeEncodeError as exc:
        raise MD3Error(f"{what} {name!r} is not latin-1 text") from exc
    if len(raw) >= size:
        raise MD3Error(f"{what} {name!r} is {len(raw)} bytes, expected at most {size - 1}")
    return raw


def _check_model(model: MD3Model) -> int:
    nf = len(model.frame_names)
    if not 1 <= nf <= fmt.MAX_FRAMES:
        raise MD3Error(f"cannot save {nf} frames: expected 1..{fmt.MAX_FRAMES}")
    nt = len(model.tag_names)
    if nt > fmt.MAX_TAGS:
        raise MD3Error(f"cannot save {nt} tags: MD3_MAX_TAGS is {fmt.MAX_TAGS}")
    for what, arr, shape in (("frame_bounds", model.frame_bounds, (nf, 2, 3)),
                             ("frame_origins", model.frame_origins, (nf, 3)),
                             ("frame_radii", model.frame_radii, (nf,)),
                             ("tag_origins", model.tag_origins, (nf, nt, 3)),
                             ("tag_axes", model.tag_axes, (nf, nt, 3, 3))):
        if np.shape(arr) != shape:
            raise MD3Error(f"{what} has shape {np.shape(arr)}, expected {shape}")
    return nf


def _surface_bytes(surface: MD3Surface, nf: int, k: int) -> bytes:
    where = f"surface {k} ({surface.name!r})"
    nv = surface.positions.shape[1] if np.ndim(surface.positions) == 3 else -1
    tris = np.asarray(surface.triangles).reshape(-1, 3)
    for what, arr, shape in (("positions", surface.positions, (nf, nv, 3)),
                             ("normal_codes", surface.normal_codes, (nf, nv)),
                             ("texcoords", surface.texcoords, (nv, 2))):
        if nv < 0 or np.shape(arr) != shape:
            raise MD3Error(f"{where}: {what} has shape {np.shape(arr)}, expected {shape}")
    for what, count, limit in (("shaders", len(surface.shaders), fmt.MAX_SHADERS), ("vertices", nv, fmt.MAX_VERTS),
                               ("triangles", len(tris), fmt.MAX_TRIANGLES)):
        if count > limit:
            raise MD3Error(f"{where}: cannot save {count} {what}, the format's limit is {limit}")
    if tris.size and (tris.min() < 0 or tris.max() >= nv):
        raise MD3Error(f"{where}: triangles index vertices outside 0..{nv - 1}")
    scaled = np.rint(np.asarray(surface.positions, np.float64) * 64.0)
    if scaled.size and (not np.isfinite(scaled).all() or scaled.min() < -32768 or scaled.max() > 32767):
        raise MD3Error(f"{where}: positions must be finite and within -512..511.98 model units (int16 / 64)")
    shaders = np.zeros(len(surface.shaders), fmt.SHADER_DTYPE)
    shaders["name"] = [encode_name(s, fmt.MAX_QPATH, f"{where}: shader name") for s in surface.shaders]
    indices = surface.shader_indices if len(surface.shader_indices) == len(surface.shaders) else [0] * len(shaders)
    shaders["index"] = indices
    xyzn = np.zeros((nf, nv), fmt.XYZNORMAL_DTYPE)
    xyzn["xyz"] = scaled.astype(np.int16)
    xyzn["normal"] = surface.normal_codes
    parts = {"shaders": shaders.tobytes(), "triangles": tris.astype("<i4").tobytes(),
             "st": np.asarray(surface.texcoords, "<f4").tobytes(), "xyznormal": xyzn.tobytes()}
    order = [p for p in surface.layout if p in parts]
    order += [p for p in fmt.SURFACE_PARTS if p not in order]
    offsets, at = {}, fmt.SURFACE_BYTES
    for part in order:
        offsets[part] = at
        at += len(parts[part])
    header = np.zeros(1, fmt.SURFACE_DTYPE)
    values = {"ident": fmt.IDENT, "name": encode_name(surface.name, fmt.MAX_QPATH, f"{where}: name"),
              "flags": surface.flags, "num_frames": nf, "num_shaders": len(shaders), "num_verts": nv,
              "num_triangles": len(tris), "ofs_end": at, **{f"ofs_{p}": o for p, o in offsets.items()}}
    for name, value in values.items():
        header[name] = value
    return header.tobytes() + b"".join(parts[p] for p in order)


def to_bytes(model: MD3Model) -> bytes:
    """The MD3 file for ``model``: header, frames, tags (frame-major), surfaces."""
    nf = _check_model(model)
    nt = len(model.tag_names)
    if len(model.surfaces) > 2**31 - 1:
        raise MD3Error("too many surfaces")
    frames = np.zeros(nf, fmt.FRAME_DTYPE)
    bounds = np.asarray(model.frame_bounds, np.float32)
    frames["mins"], frames["maxs"] = bounds[:, 0], bounds[:, 1]
    frames["origin"], frames["radius"] = model.frame_origins, model.frame_radii
    frames["name"] = [encode_name(n, fmt.FRAME_NAME_BYTES, "frame name") for n in model.frame_names]
    tags = np.zeros((nf, nt), fmt.TAG_DTYPE)
    if nt:
        tags["name"] = [encode_name(n, fmt.MAX_QPATH, "tag name") for n in model.tag_names]
        tags["origin"], tags["axis"] = model.tag_origins, model.tag_axes
    surfaces = b"".join(_surface_bytes(s, nf, k) for k, s in enumerate(model.surfaces))
    ofs_frames = fmt.HEADER_BYTES
    ofs_tags = ofs_frames + frames.nbytes
    ofs_surfaces = ofs_tags + tags.nbytes
    header = np.zeros(1, fmt.HEADER_DTYPE)
    values = {"ident": fmt.IDENT, "version": fmt.VERSION, "name": encode_name(model.name, fmt.MAX_QPATH, "model name"),
              "flags": model.flags, "num_frames": nf, "num_tags": nt, "num_surfaces": len(model.surfaces),
              "num_skins": model.num_skins, "ofs_frames": ofs_frames, "ofs_tags": ofs_tags,
              "ofs_surfaces": ofs_surfaces, "ofs_eof": ofs_surfaces + len(surfaces)}
    for name, value in values.items():
        header[name] = value
    return header.tobytes() + frames.tobytes() + tags.tobytes() + surfaces
