"""MD2 load time: popecs.md2's bulk numpy reader vs a straightforward struct-per-vertex reader."""
from __future__ import annotations

import os
import struct
import sys

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, timed_row
from popecs.md2 import NORMALS, build_model, load, save
from popecs.md2.shapes import torus

NAME = "md2_load"
DESCRIPTION = "load a 2048-vertex, 4096-triangle MD2 (N = frames) from bytes: bulk numpy vs struct per vertex"


def model_bytes(frames: int, segments: int = 64, sides: int = 32) -> bytes:
    """A saved torus model (segments * sides vertices, twice as many triangles) with ``frames`` frames."""
    mesh = torus(segments, sides)
    model = build_model({"stand": mesh.frames(frames)}, mesh.triangles, mesh.texcoords_px,
                        mesh.triangle_texcoords, skin_width=mesh.skin_width, skin_height=mesh.skin_height,
                        skins=["models/bench/skin.pcx"])
    return save(model)


def per_vertex_load(data: bytes) -> dict[str, np.ndarray]:
    """The baseline: read every field with struct.unpack, one vertex at a time."""
    (magic, version, skin_w, skin_h, framesize, num_skins, num_xyz, num_st, num_tris, _num_glcmds,
     num_frames, ofs_skins, ofs_st, ofs_tris, ofs_frames, _ofs_glcmds, _ofs_end) = struct.unpack_from("<17i", data)
    if magic != 844121161 or version != 8:
        raise ValueError("not an MD2")
    skins = [data[ofs_skins + 64 * i: ofs_skins + 64 * (i + 1)].split(b"\0")[0].decode("latin-1")
             for i in range(num_skins)]
    texcoords = []
    for i in range(num_st):
        s, t = struct.unpack_from("<2h", data, ofs_st + 4 * i)
        texcoords.append((s / skin_w, t / skin_h))
    triangles, tri_st = [], []
    for i in range(num_tris):
        a, b, c, sa, sb, sc = struct.unpack_from("<6H", data, ofs_tris + 12 * i)
        triangles.append((a, b, c))
        tri_st.append((sa, sb, sc))
    table = NORMALS.tolist()
    positions, normals, names = [], [], []
    for f in range(num_frames):
        base = ofs_frames + f * framesize
        sx, sy, sz, tx, ty, tz = struct.unpack_from("<6f", data, base)
        names.append(data[base + 24: base + 40].split(b"\0")[0].decode("latin-1"))
        frame_pos, frame_nrm = [], []
        for v in range(num_xyz):
            x, y, z, n = struct.unpack_from("<4B", data, base + 40 + 4 * v)
            frame_pos.append((x * sx + tx, y * sy + ty, z * sz + tz))
            frame_nrm.append(table[n])
        positions.append(frame_pos)
        normals.append(frame_nrm)
    return {"skins": skins, "frame_names": names, "texcoords": np.array(texcoords, np.float32),
            "triangles": np.array(triangles), "triangle_texcoords": np.array(tri_st),
            "positions": np.array(positions, np.float32), "normals": np.array(normals, np.float32)}


def check_same(data: bytes) -> None:
    """Both readers give the same arrays (positions within float32 rounding of the same formula)."""
    bulk, slow = load(data), per_vertex_load(data)
    assert np.allclose(bulk.positions, slow["positions"], rtol=0, atol=1e-5), "positions differ"
    assert np.array_equal(bulk.normals, slow["normals"]), "normals differ"
    assert np.allclose(bulk.texcoords, slow["texcoords"]), "texcoords differ"
    assert np.array_equal(bulk.triangles, slow["triangles"]), "triangles differ"
    assert np.array_equal(bulk.triangle_texcoords, slow["triangle_texcoords"]), "triangle st differ"
    assert bulk.frame_names == slow["frame_names"] and bulk.skins == slow["skins"]


def run(ctx: BenchContext) -> list[Row]:
    """Rows for each frame count: "bulk" (vs "per-vertex") and "per-vertex"."""
    rows: list[Row] = []
    tiny = ctx.tiny
    for frames in ctx.sizes([64, 512], quick=[512], tiny=[4]):
        ctx.progress(f"{NAME}: building a {frames}-frame model")
        data = model_bytes(frames, *((8, 4) if tiny else (64, 32)))
        check_same(data)
        info = dict(verts=8 * 4 if tiny else 2048, tris=2 * 8 * 4 if tiny else 4096, mb=round(len(data) / 2**20, 2))
        rows.append(timed_row(NAME, "bulk", frames, lambda: load(data), ctx, baseline="per-vertex", **info))
        rows.append(timed_row(NAME, "per-vertex", frames, lambda: per_vertex_load(data), ctx,
                              runs=2 if tiny else (3 if ctx.quick else 5), **info))
    return compare(rows)


if __name__ == "__main__":
    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, tiny="--tiny" in sys.argv,
                                 progress=lambda m: print("..", m, file=sys.stderr))))
