"""Reading MD2 files: validate the header against the file, then decode every section in bulk.

Sizes are checked against the file length before anything is allocated, so
a corrupt file raises :class:`MD2Error` quickly and never asks for more
memory than the file could describe.
"""
from __future__ import annotations


import numpy as np

from popecs.binary_source import Source, read_source
from popecs.md2 import format as fmt
from popecs.md2.errors import MD2Error
from popecs.md2._kernels import GLCMDS_BAD_INDEX, GLCMDS_NO_END, GLCMDS_OVERRUN, decode_frames, walk_glcmds
from popecs.md2.model import GLCommandList, MD2Model
from popecs.md2.normals import NORMALS



def load(source: Source) -> MD2Model:
    """Read an MD2 model from a path, a binary file object or bytes.

    Raises :class:`MD2Error` for every malformed input, naming the field
    and the offending value or offset.
    """
    return parse(_read_bytes(source))


def _read_bytes(source: Source) -> bytes:
    return read_source(source, "MD2", MD2Error)


def parse(data: bytes) -> MD2Model:
    """Decode the bytes of a whole MD2 file (trailing bytes after ``ofs_end`` are ignored)."""
    if not isinstance(data, bytes):  # one kind of buffer for the kernels (read-only), so one compile
        data = bytes(data)
    h = read_header(data)
    nf, nv = h["num_frames"], h["num_xyz"]
    skins = _read_skins(data, h)
    texcoords = _read_st(data, h)
    triangles, triangle_st = _read_triangles(data, h)
    frames = np.frombuffer(data, dtype=fmt.frame_dtype(nv), count=nf, offset=h["ofs_frames"])
    scale = np.array(frames["scale"], dtype=np.float32)  # copies: the model owns writable arrays
    translate = np.array(frames["translate"], dtype=np.float32)
    names = _cstrings(frames["name"])
    _check_finite(scale, "scale")
    _check_finite(translate, "translate")
    positions = np.empty((nf, nv, 3), np.float32)
    normals = np.empty((nf, nv, 3), np.float32)
    normal_indices = np.empty((nf, nv), np.uint8)
    section = np.frombuffer(data, dtype=np.uint8, count=nf * h["framesize"], offset=h["ofs_frames"])
    bad = decode_frames(section, h["framesize"], scale, translate, NORMALS, positions, normals, normal_indices)
    if bad[0] >= 0:
        f, v = (int(x) for x in bad)
        raise MD2Error(f"frame {f} vertex {v}: normal index {frames['verts'][f, v, 3]} "
                       f"(expected < {fmt.NUM_NORMALS})")
    with np.errstate(over="ignore", invalid="ignore"):
        # byte * scale + translate is monotonic in byte: bytes 0 and 255 bound every position
        top = np.float32(255) * scale + translate
    if not np.isfinite(top).all():
        f = int(np.argwhere(~np.isfinite(top))[0][0])
        raise MD2Error(f"frame {f}: scale {scale[f].tolist()} and translate {translate[f].tolist()} "
                       f"overflow float32 positions, expected finite positions")
    return MD2Model(
        skin_width=h["skin_width"], skin_height=h["skin_height"], skins=skins, frame_names=names,
        positions=positions, normal_indices=normal_indices, texcoords=texcoords,
        triangles=triangles, triangle_texcoords=triangle_st, glcmds=_read_glcmds(data, h),
        frame_scale=scale, frame_translate=translate, normals=normals,
    )


def read_header(data: bytes) -> dict[str, int]:
    """The 17 header fields as a dict, checked for magic, version, counts, limits and section bounds."""
    if len(data) < fmt.HEADER_BYTES:
        raise MD2Error(f"file is {len(data)} bytes, shorter than the {fmt.HEADER_BYTES}-byte MD2 header")
    raw = np.frombuffer(data, dtype=fmt.HEADER_DTYPE, count=1)[0]
    h = {name: int(raw[name]) for name in fmt.HEADER_FIELDS}
    if h["magic"] != fmt.MAGIC:
        raise MD2Error(f"magic is {data[:4]!r} ({h['magic']}), expected b'IDP2' ({fmt.MAGIC})")
    if h["version"] != fmt.VERSION:
        raise MD2Error(f"version is {h['version']}, expected {fmt.VERSION}")
    for name in ("skin_width", "skin_height"):
        if h[name] < 0:
            raise MD2Error(f"{name} is {h[name]}, expected >= 0")
    for name, limit in fmt.COUNT_LIMITS.items():
        if h[name] < 0:
            raise MD2Error(f"{name} is {h[name]}, expected >= 0")
        if limit is not None and h[name] > limit:
            raise MD2Error(f"{name} is {h[name]}, above the engine limit of {limit}")
    for name in fmt.NONZERO_COUNTS:
        if h[name] == 0:
            raise MD2Error(f"{name} is 0, expected at least 1 (Quake II refuses such a model)")
    if h["num_st"] and (h["skin_width"] == 0 or h["skin_height"] == 0):
        raise MD2Error(f"skin size is {h['skin_width']}x{h['skin_height']} with {h['num_st']} texcoords; "
                       f"expected a non-zero skin_width and skin_height")
    if h["framesize"] != fmt.framesize_for(h["num_xyz"]):
        raise MD2Error(f"framesize is {h['framesize']}, expected 40 + 4 * num_xyz = "
                       f"{fmt.framesize_for(h['num_xyz'])}")
    end = h["ofs_end"]
    if not fmt.HEADER_BYTES <= end <= len(data):
        raise MD2Error(f"ofs_end is {end}, expected between {fmt.HEADER_BYTES} and the file size {len(data)}")
    sizes = {
        "skins": h["num_skins"] * fmt.SKIN_NAME_BYTES,
        "st": h["num_st"] * fmt.ST_DTYPE.itemsize,
        "tris": h["num_tris"] * fmt.TRIANGLE_DTYPE.itemsize,
        "frames": h["num_frames"] * h["framesize"],
        "glcmds": h["num_glcmds"] * 4,
    }
    for section, size in sizes.items():
        ofs = h[f"ofs_{section}"]
        if size == 0:
            continue
        if ofs < fmt.HEADER_BYTES or ofs + size > end:
            raise MD2Error(f"ofs_{section} is {ofs}: its {size} bytes would end at {ofs + size}, outside "
                           f"{fmt.HEADER_BYTES}..ofs_end ({end})")
    return h


def _cstrings(raw: np.ndarray) -> list[str]:
    """Fixed-size C strings (an ``S<n>`` array) as latin-1 text, each cut at its first NUL, in bulk."""
    if len(raw) == 0:
        return []
    size = raw.dtype.itemsize
    chars = np.ascontiguousarray(raw).view(np.uint8).reshape(len(raw), size).copy()
    chars[np.logical_or.accumulate(chars == 0, axis=1)] = 0  # everything from the first NUL on
    cut: list[bytes] = chars.view(f"S{size}").ravel().tolist()  # numpy drops the trailing NULs
    return b"\0".join(cut).decode("latin-1").split("\0")  # no NUL is left inside a name


def _check_finite(values: np.ndarray, field: str) -> None:
    bad = ~np.isfinite(values)
    if bad.any():
        f = int(np.argwhere(bad)[0][0])
        raise MD2Error(f"frame {f}: {field} is {values[f].tolist()}, expected finite numbers")


def _read_skins(data: bytes, h: dict[str, int]) -> list[str]:
    """Skin names with empty slots dropped and backslashes normalised to '/'."""
    if not h["num_skins"]:
        return []
    raw = np.frombuffer(data, dtype=fmt.SKIN_DTYPE, count=h["num_skins"], offset=h["ofs_skins"])
    names = (n.strip().replace("\\", "/") for n in _cstrings(raw))  # at most 32 skins
    return [n for n in names if n]


def _read_st(data: bytes, h: dict[str, int]) -> np.ndarray:
    if not h["num_st"]:
        return np.zeros((0, 2), np.float32)
    st = np.frombuffer(data, dtype=fmt.ST_DTYPE, count=h["num_st"], offset=h["ofs_st"])
    out = np.empty((len(st), 2), np.float32)
    out[:, 0] = st["s"] / np.float32(h["skin_width"])
    out[:, 1] = st["t"] / np.float32(h["skin_height"])
    return out


def _read_triangles(data: bytes, h: dict[str, int]) -> tuple[np.ndarray, np.ndarray]:
    if not h["num_tris"]:
        return np.zeros((0, 3), np.int32), np.zeros((0, 3), np.int32)
    tris = np.frombuffer(data, dtype=fmt.TRIANGLE_DTYPE, count=h["num_tris"], offset=h["ofs_tris"])
    xyz, st = tris["xyz"].astype(np.int32), tris["st"].astype(np.int32)
    for arr, field, what in ((xyz, "num_xyz", "vertex"), (st, "num_st", "st")):
        bad = arr >= h[field]
        if bad.any():
            t, c = np.argwhere(bad)[0]
            raise MD2Error(f"triangle {t}: {what} index {arr[t, c]} out of range ({field} is {h[field]}) "
                           f"at offset {h['ofs_tris'] + fmt.TRIANGLE_DTYPE.itemsize * int(t)}")
    return xyz, st


def _read_glcmds(data: bytes, h: dict[str, int]) -> GLCommandList:
    """Decode the strip/fan stream in one compiled walk; each run must end in the section and name valid vertices."""
    n_words = h["num_glcmds"]
    ofs = h["ofs_glcmds"]
    if not n_words:
        return GLCommandList(np.zeros(0, np.int32), np.zeros((0, 2), np.float32), np.zeros(0, np.int32))
    words = np.frombuffer(data, dtype="<i4", count=n_words, offset=ofs).astype(np.int32, copy=False)
    counts, texcoords, indices, status = walk_glcmds(words, words.view(np.float32), h["num_xyz"])
    code, pos, k, value = (int(x) for x in status)
    if code == GLCMDS_NO_END:
        raise MD2Error(f"glcmds: no terminating 0 within num_glcmds ({n_words}) words "
                       f"(section at offset {ofs})")
    if code == GLCMDS_OVERRUN:
        raise MD2Error(f"glcmds: command at word {pos} (offset {ofs + 4 * pos}) has {value} vertices, "
                       f"running past the section's {n_words} words")
    if code == GLCMDS_BAD_INDEX:
        raise MD2Error(f"glcmds: command at word {pos} (offset {ofs + 4 * pos}) vertex {k}: "
                       f"index {value} out of range (num_xyz is {h['num_xyz']})")
    return GLCommandList(counts, texcoords, indices)
