"""Reading MD3 files: validate the header and each surface against the file, then decode in bulk.

Every size is checked against the file before anything is allocated, so a
corrupt file raises :class:`MD3Error` quickly and never asks for more memory
than the file could describe. Oddities real files have (trailing bytes,
bytes no offset describes, scaled tag axes, empty surfaces, more than 32
surfaces, odd header fields) are tolerated: recorded in the model's
``warnings`` and logged on the ``popecs.md3`` logger (a file's once per process:
:func:`popecs.md3.errors.reading_file`).
"""
from __future__ import annotations

import os

import numpy as np

from popecs.binary_source import Source, read_source
from popecs.md3 import format as fmt
from popecs.md3.errors import MD3Error, reading_file, warn
from popecs.md3.model import MD3Model, MD3Surface



def load(source: Source) -> MD3Model:
    """Read an MD3 model from a path, a binary file object or bytes.

    Raises :class:`MD3Error` for every malformed input, naming the field
    and the offending value or offset.
    """
    data = read_bytes(source)
    where = os.fspath(source) if isinstance(source, (str, os.PathLike)) else None
    try:
        if where is None:
            return parse(data)
        with reading_file(where):
            return parse(data)
    except MD3Error as exc:
        if where is None:
            raise
        raise MD3Error(f"{where}: {exc}") from None


def read_bytes(source: Source) -> bytes:
    """The bytes of ``source`` (a path, bytes-like or binary file object); MD3Error when unreadable."""
    return read_source(source, "MD3", MD3Error)


def cstring(raw: bytes) -> str:
    """A fixed-size, NUL-terminated name field as text (latin-1; bytes after the first NUL dropped)."""
    return raw.split(b"\0", 1)[0].decode("latin-1")


def read_header(data: bytes) -> dict[str, int | str]:
    """The 12 header fields as a dict (``name`` as text), checked for ident, version, counts and bounds."""
    if len(data) < fmt.HEADER_BYTES:
        raise MD3Error(f"file is {len(data)} bytes, shorter than the {fmt.HEADER_BYTES}-byte MD3 header")
    raw = np.frombuffer(data, dtype=fmt.HEADER_DTYPE, count=1)[0]
    h: dict[str, int | str] = {name: (cstring(bytes(raw[name])) if name == "name" else int(raw[name]))
                               for name in fmt.HEADER_FIELDS}
    if h["ident"] != fmt.IDENT:
        raise MD3Error(f"ident is {data[:4]!r}, expected {fmt.IDENT_BYTES!r}")
    if h["version"] != fmt.VERSION:
        raise MD3Error(f"version is {h['version']}, expected {fmt.VERSION}")
    nf, nt, ns = _int(h, "num_frames"), _int(h, "num_tags"), _int(h, "num_surfaces")
    if not 1 <= nf <= fmt.MAX_FRAMES:
        raise MD3Error(f"num_frames is {nf}, expected 1..{fmt.MAX_FRAMES} (Quake III refuses a model "
                       f"without frames; MD3_MAX_FRAMES is {fmt.MAX_FRAMES})")
    if not 0 <= nt <= fmt.MAX_TAGS:
        raise MD3Error(f"num_tags is {nt}, expected 0..{fmt.MAX_TAGS} (MD3_MAX_TAGS)")
    if ns < 0:
        raise MD3Error(f"num_surfaces is {ns}, expected >= 0")
    end = _int(h, "ofs_eof")
    if not fmt.HEADER_BYTES <= end <= len(data):
        raise MD3Error(f"ofs_eof is {end}, expected between {fmt.HEADER_BYTES} and the file size {len(data)} "
                       f"(a larger value means the file is truncated)")
    sections = {"frames": nf * fmt.FRAME_DTYPE.itemsize, "tags": nf * nt * fmt.TAG_DTYPE.itemsize,
                "surfaces": ns * fmt.SURFACE_BYTES}
    for section, size in sections.items():
        ofs = _int(h, f"ofs_{section}")
        if size and not (ofs >= fmt.HEADER_BYTES and ofs + size <= end):
            raise MD3Error(f"ofs_{section} is {ofs}: its {size} bytes would end at {ofs + size}, outside "
                           f"{fmt.HEADER_BYTES}..ofs_eof ({end})")
    return h


def _int(h: dict[str, int | str], name: str) -> int:
    value = h[name]
    assert isinstance(value, int)
    return value


def parse(data: bytes) -> MD3Model:
    """Decode the bytes of a whole MD3 file (bytes after ``ofs_eof`` are ignored, with a warning)."""
    notes: list[str] = []
    h = read_header(data)
    nf, ns, end = (_int(h, k) for k in ("num_frames", "num_surfaces", "ofs_eof"))
    if len(data) > end:
        warn(notes, f"{len(data) - end} byte(s) after ofs_eof ({end}) ignored")
    if ns > fmt.MAX_SURFACES:
        warn(notes, f"num_surfaces is {ns}, above MD3_MAX_SURFACES ({fmt.MAX_SURFACES}); read anyway")
    if _int(h, "flags") or _int(h, "num_skins"):
        warn(notes, f"header flags {h['flags']} and num_skins {h['num_skins']} (normally 0) are kept but unused")

    frames = np.frombuffer(data, dtype=fmt.FRAME_DTYPE, count=nf, offset=_int(h, "ofs_frames"))
    bounds = np.empty((nf, 2, 3), np.float32)
    bounds[:, 0], bounds[:, 1] = frames["mins"], frames["maxs"]
    origins, radii = np.array(frames["origin"], np.float32), np.array(frames["radius"], np.float32)
    frame_names = [cstring(bytes(n)) for n in frames["name"]]
    for what, values in (("box", bounds), ("local origin", origins), ("radius", radii)):
        if not np.isfinite(values).all():
            f = int(np.argwhere(~np.isfinite(values.reshape(nf, -1)))[0][0])
            warn(notes, f"frame {f}: {what} is not finite (kept; only culling uses it)")

    tag_names, tag_origins, tag_axes = _read_tags(data, h, notes)
    surfaces, chain_end = _read_surfaces(data, h, notes)
    if chain_end != end:
        warn(notes, f"the surface chain ends at {chain_end}, not at ofs_eof ({end})")
    _note_unread_bytes(h, chain_end, notes)
    return MD3Model(frame_names=frame_names, frame_bounds=bounds, frame_origins=origins, frame_radii=radii,
                    tag_names=tag_names, tag_origins=tag_origins, tag_axes=tag_axes, surfaces=surfaces,
                    name=str(h["name"]), flags=_int(h, "flags"), num_skins=_int(h, "num_skins"), warnings=notes)


def _read_tags(data: bytes, h: dict[str, int | str], notes: list[str]) -> tuple[list[str], np.ndarray, np.ndarray]:
    nf, nt = _int(h, "num_frames"), _int(h, "num_tags")
    if nt == 0:
        return [], np.zeros((nf, 0, 3), np.float32), np.zeros((nf, 0, 3, 3), np.float32)
    tags = np.frombuffer(data, dtype=fmt.TAG_DTYPE, count=nf * nt, offset=_int(h, "ofs_tags")).reshape(nf, nt)
    names = [cstring(bytes(n)) for n in tags["name"][0]]
    if nf > 1 and not (tags["name"] == tags["name"][:1]).all():  # the bytes differ: do the names?
        others = {tuple(cstring(bytes(n)) for n in row) for row in tags["name"][1:]}
        if others != {tuple(names)}:
            warn(notes, f"tag names differ between frames; frame 0's names {names} are used")
    origins = np.array(tags["origin"], np.float32)
    axes = np.array(tags["axis"], np.float32)
    for what, values in (("origin", origins), ("axis", axes)):
        bad = ~np.isfinite(values.reshape(nf, nt, -1)).all(axis=2)
        if bad.any():
            f, t = (int(i) for i in np.argwhere(bad)[0])
            raise MD3Error(f"frame {f} tag {names[t]!r}: {what} {values[f, t].tolist()} is not finite, "
                           f"expected finite numbers")
    gram = np.einsum("ftij,ftkj->ftik", axes.astype(np.float64), axes.astype(np.float64))
    deviation = float(np.abs(gram - np.eye(3)).max())
    if deviation > 1e-3:
        lengths = np.linalg.norm(axes.astype(np.float64), axis=3)
        warn(notes, f"tag axes are not orthonormal as stored (max |A.At - I| {deviation:.3g}, axis lengths "
                    f"{lengths.min():.3g}..{lengths.max():.3g}); normalise them before use")
    return names, origins, axes


def _read_surfaces(data: bytes, h: dict[str, int | str], notes: list[str]) -> tuple[list[MD3Surface], int]:
    """Every surface in chain order, and the offset where the chain ends."""
    end = _int(h, "ofs_eof")
    start = _int(h, "ofs_surfaces")
    surfaces = []
    for k in range(_int(h, "num_surfaces")):
        surface, size = _read_surface(data, start, k, h, notes)
        surfaces.append(surface)
        start += size
        if start > end:
            raise MD3Error(f"surface {k} ({surface.name!r}): ofs_end {size} runs to {start}, past ofs_eof ({end})")
    return surfaces, start


def _read_surface(data: bytes, start: int, k: int, h: dict[str, int | str], notes: list[str]) -> tuple[MD3Surface, int]:
    """Surface ``k`` starting at byte ``start``, and its size (``ofs_end``)."""
    end, nf = _int(h, "ofs_eof"), _int(h, "num_frames")
    if start + fmt.SURFACE_BYTES > end:
        raise MD3Error(f"surface {k} starts at {start}: its {fmt.SURFACE_BYTES}-byte header runs past "
                       f"ofs_eof ({end})")
    raw = np.frombuffer(data, dtype=fmt.SURFACE_DTYPE, count=1, offset=start)[0]
    s = {name: (cstring(bytes(raw[name])) if name == "name" else int(raw[name])) for name in fmt.SURFACE_FIELDS}
    name = str(s["name"])
    where = f"surface {k} ({name!r}) at {start}"
    if s["ident"] != fmt.IDENT:
        warn(notes, f"{where}: ident is {data[start:start + 4]!r}, expected {fmt.IDENT_BYTES!r} (read anyway)")
    counts = {"num_shaders": fmt.MAX_SHADERS, "num_verts": fmt.MAX_VERTS, "num_triangles": fmt.MAX_TRIANGLES}
    for field, limit in counts.items():
        value = int(s[field])
        if not 0 <= value <= limit:
            raise MD3Error(f"{where}: {field} is {value}, expected 0..{limit}")
    sf, nsh, nv, ntri = (int(s[f]) for f in ("num_frames", "num_shaders", "num_verts", "num_triangles"))
    if sf < nf:
        raise MD3Error(f"{where}: num_frames is {sf}, expected the header's {nf}")
    if sf > nf:
        warn(notes, f"{where}: num_frames is {sf}, the header has {nf}; only the first {nf} are read")
    size = int(s["ofs_end"])
    if size < fmt.SURFACE_BYTES or start + size > end:
        raise MD3Error(f"{where}: ofs_end is {size}, expected at least {fmt.SURFACE_BYTES} and at most "
                       f"{end - start} (ofs_eof {end})")
    lengths = {"shaders": nsh, "triangles": ntri, "st": nv, "xyznormal": sf * nv}
    placed: list[tuple[int, bool, int, str]] = []
    for part, count in lengths.items():
        ofs, nbytes = int(s[f"ofs_{part}"]), count * fmt.SURFACE_PARTS[part]
        if nbytes and not (ofs >= fmt.SURFACE_BYTES and ofs + nbytes <= size):
            raise MD3Error(f"{where}: ofs_{part} is {ofs}: its {nbytes} bytes would end at {ofs + nbytes}, "
                           f"outside the surface's {fmt.SURFACE_BYTES}..ofs_end ({size})")
        placed.append((ofs, nbytes > 0, len(placed), part))  # empty parts sort before a part at their offset
    layout = tuple(entry[3] for entry in sorted(placed))

    shaders_raw = np.frombuffer(data, dtype=fmt.SHADER_DTYPE, count=nsh, offset=start + int(s["ofs_shaders"])) \
        if nsh else np.zeros(0, fmt.SHADER_DTYPE)
    shaders = [cstring(bytes(n)) for n in shaders_raw["name"]]
    shader_indices = [int(i) for i in shaders_raw["index"]]
    triangles = np.array(np.frombuffer(data, dtype=fmt.TRIANGLE_DTYPE, count=ntri,
                                       offset=start + int(s["ofs_triangles"])), np.int32).reshape(ntri, 3) \
        if ntri else np.zeros((0, 3), np.int32)
    if triangles.size:
        bad = (triangles < 0) | (triangles >= nv)
        if bad.any():
            t, c = (int(i) for i in np.argwhere(bad)[0])
            raise MD3Error(f"{where}: triangle {t} vertex index {triangles[t, c]} out of range (num_verts is {nv})")
    texcoords = np.array(np.frombuffer(data, dtype=fmt.ST_DTYPE, count=nv, offset=start + int(s["ofs_st"])),
                         np.float32).reshape(nv, 2) if nv else np.zeros((0, 2), np.float32)
    if not np.isfinite(texcoords).all():
        v = int(np.argwhere(~np.isfinite(texcoords))[0][0])
        raise MD3Error(f"{where}: texcoord {v} is {texcoords[v].tolist()}, expected finite numbers")
    if nv:
        words = np.frombuffer(data, dtype="<i2", count=4 * nf * nv,
                              offset=start + int(s["ofs_xyznormal"])).reshape(nf, nv, 4)
        positions = np.empty((nf, nv, 3), np.float32)
        for axis in range(3):  # one axis at a time keeps numpy's inner loop long (verts, not 3)
            np.multiply(words[..., axis], np.float32(fmt.XYZ_SCALE), out=positions[..., axis], dtype=np.float32)
        codes = words[..., 3].view(np.uint16).copy()
    else:
        positions, codes = np.zeros((nf, 0, 3), np.float32), np.zeros((nf, 0), np.uint16)
    if nv == 0 or ntri == 0:
        warn(notes, f"{where}: {nv} vertices and {ntri} triangles (an empty surface, kept)")
    return MD3Surface(name=name, shaders=shaders, triangles=triangles, texcoords=texcoords, positions=positions,
                      normal_codes=codes, flags=int(s["flags"]), shader_indices=shader_indices, layout=layout), size


def _note_unread_bytes(h: dict[str, int | str], chain_end: int, notes: list[str]) -> None:
    """Warn when the header's sections leave a gap (bytes no offset describes) before the surfaces."""
    nf, nt = _int(h, "num_frames"), _int(h, "num_tags")
    spans = sorted([(_int(h, "ofs_frames"), _int(h, "ofs_frames") + nf * fmt.FRAME_DTYPE.itemsize),
                    (_int(h, "ofs_tags"), _int(h, "ofs_tags") + nf * nt * fmt.TAG_DTYPE.itemsize),
                    (_int(h, "ofs_surfaces"), chain_end)])
    at = fmt.HEADER_BYTES
    for lo, hi in spans:
        if hi <= lo:
            continue
        if lo > at:
            warn(notes, f"{lo - at} bytes at {at}..{lo} that no offset describes (ignored)")
        at = max(at, hi)
