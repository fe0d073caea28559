"""MD2 load time: popecs.md2's bulk reader vs a struct-per-vertex reader, and vs vgio on real files.

Two sets of rows:

- ``bulk`` / ``per-vertex`` (N = frames): one 2048-vertex, 4096-triangle model,
  :func:`popecs.md2.shapes.modelled_torus` (quads split along random
  diagonals, the skin cut into islands), saved with GL commands built by
  Quake's greedy stripifier (:func:`popecs.md2.build_glcmds`): about 1,100
  strips and fans of 3 to 4 triangles covering every triangle, as real files
  have. Both readers decode everything from bytes: header, skin names,
  texcoords (0..1 floats), triangles, every frame's float positions, table
  normals and name, and the GL commands (kind, 0..1 texcoords, vertex
  indices); popecs also derives the animations from the frame names.
- ``folder/popecs`` / ``folder/vgio`` (N = files): every ``*.md2`` in
  ``../shared/md2/models`` (skipped when that folder is absent), each read
  from its path. ``popecs.md2.load(path)`` gives an :class:`MD2Model`: skin
  names, texcoords as 0..1 float32, triangles, float32 positions (F, V, 3),
  float32 table normals (F, V, 3), frame names, the animations derived from
  them, and each GL command as arrays. vgio 1.3's ``Md2.open(path)`` reads
  the same sections into its objects (skin names, frame names, ``StVertex``
  ints, ``Triangle`` lists, one ``TriVertex`` per vertex, ``GlCommand`` with
  one ``GlVertex`` (s, t, vertex) per vertex); :func:`vgio_load` then does the
  rest of the same decoding the fastest plain way: one list comprehension
  over the ``TriVertex`` objects into one uint8 array, and numpy for scale +
  translate, the normal table lookup and the texcoord division. vgio's GL
  commands are left as its objects (already decoded); :func:`check_folder`
  converts them (untimed) to prove both readers give the same numbers.
"""
from __future__ import annotations

import gc
import os
import struct
import sys
from pathlib import Path
from typing import Any

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, timed_row
from popecs.md2 import NORMALS, MD2Model, build_model, load, save
from popecs.md2.shapes import modelled_torus

NAME = "md2_load"
DESCRIPTION = ("load MD2: a 2048-vertex, 4096-triangle model with ~1,100 strips/fans (N = frames), bulk vs struct "
               "per vertex; every file of ../shared/md2/models (N = files), popecs vs vgio 1.3")

#: the real models (absent in a user's fresh clone: the folder rows are then left out)
REAL_MODELS = Path(__file__).resolve().parents[1].parent / "shared" / "md2" / "models"


def model_bytes(frames: int, segments: int = 64, sides: int = 32) -> bytes:
    """A saved modelled torus (segments * sides vertices, twice as many triangles) with ``frames`` frames."""
    mesh = modelled_torus(segments, sides)
    model = build_model({"stand": mesh.frames(frames)}, mesh.triangles, mesh.texcoords_px,
                        mesh.triangle_texcoords, skin_width=mesh.skin_width, skin_height=mesh.skin_height,
                        skins=["models/bench/skin.pcx"])
    return save(model)


def per_vertex_load(data: bytes) -> dict[str, Any]:
    """The baseline: read every field with struct.unpack, one vertex at a time."""
    (magic, version, skin_w, skin_h, framesize, num_skins, num_xyz, num_st, num_tris, num_glcmds,
     num_frames, ofs_skins, ofs_st, ofs_tris, ofs_frames, ofs_glcmds, _ofs_end) = struct.unpack_from("<17i", data)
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
    glcmds = []
    pos = ofs_glcmds
    while pos < ofs_glcmds + 4 * num_glcmds:
        (count,) = struct.unpack_from("<i", data, pos)
        pos += 4
        if count == 0:
            break
        verts = []
        for _ in range(abs(count)):
            verts.append(struct.unpack_from("<2fi", data, pos))
            pos += 12
        glcmds.append(("strip" if count > 0 else "fan", verts))
    return {"skins": skins, "frame_names": names, "texcoords": np.array(texcoords, np.float32),
            "triangles": np.array(triangles), "triangle_texcoords": np.array(tri_st),
            "positions": np.array(positions, np.float32), "normals": np.array(normals, np.float32),
            "glcmds": glcmds}


def _same_glcmds(model: MD2Model, commands: list[tuple[str, list[tuple[float, float, int]]]]) -> bool:
    """Whether (kind, [(s, t, vertex), ...]) commands equal the model's GL commands exactly."""
    if len(commands) != len(model.glcmds):
        return False
    for ours, (kind, verts) in zip(model.glcmds, commands, strict=True):
        theirs = np.array(verts, np.float64).reshape(-1, 3)
        if (ours.kind != kind or not np.array_equal(ours.texcoords, theirs[:, :2].astype(np.float32))
                or not np.array_equal(ours.indices, theirs[:, 2].astype(np.int32))):
            return False
    return True


def check_same(data: bytes) -> None:
    """Both readers give the same arrays (positions within float32 rounding of the same formula)."""
    bulk, slow = load(data), per_vertex_load(data)
    assert np.allclose(bulk.positions, slow["positions"], rtol=0, atol=1e-5), "positions differ"
    assert np.array_equal(bulk.normals, slow["normals"]), "normals differ"
    assert np.allclose(bulk.texcoords, slow["texcoords"]), "texcoords differ"
    assert np.array_equal(bulk.triangles, slow["triangles"]), "triangles differ"
    assert np.array_equal(bulk.triangle_texcoords, slow["triangle_texcoords"]), "triangle st differ"
    assert bulk.frame_names == slow["frame_names"] and bulk.skins == slow["skins"]
    assert _same_glcmds(bulk, slow["glcmds"]), "GL commands differ"


def import_vgio_md2() -> Any:
    """vgio's MD2 module, or an error that says how to install it."""
    try:
        from vgio.quake2 import md2
    except ModuleNotFoundError as exc:
        raise ModuleNotFoundError("vgio is not installed: the md2_load benchmark compares against it; "
                                  "pip install -e '.[benchmarks]' (or the test extra)") from exc
    return md2


def vgio_load(path: Path) -> dict[str, Any]:
    """vgio 1.3 reads the file; numpy finishes the decoding popecs does (positions, normals, texcoords)."""
    with import_vgio_md2().Md2.open(str(path)) as m:
        frames = m.frames
        packed = np.array([(v.x, v.y, v.z, v.light_normal_index) for f in frames for v in f.vertexes],
                          np.uint8).reshape(len(frames), -1, 4)
        scale = np.array([f.scale for f in frames], np.float32)
        translate = np.array([f.translate for f in frames], np.float32)
        st = np.array([(s.s, s.t) for s in m.st_vertexes], np.float32).reshape(-1, 2)
        tris = np.array([t.vertexes + t.st_vertexes for t in m.triangles], np.int32).reshape(-1, 6)
        return {
            "skins": [s.name for s in m.skins],
            "frame_names": [f.name for f in frames],
            "positions": packed[..., :3] * scale[:, None] + translate[:, None],
            "normals": NORMALS[packed[..., 3]],
            "texcoords": st / np.array([m.skin_width, m.skin_height], np.float32),
            "triangles": tris[:, :3], "triangle_texcoords": tris[:, 3:],
            "glcmds": m.gl_commands,
        }


def check_folder(paths: list[Path]) -> None:
    """popecs and vgio read the same numbers from every real file (skin names: popecs drops empty slots)."""
    for path in paths:
        ours, theirs = load(path), vgio_load(path)
        where = path.name
        assert np.allclose(ours.positions, theirs["positions"], rtol=0, atol=1e-5), f"{where}: positions differ"
        assert np.array_equal(ours.normals, theirs["normals"]), f"{where}: normals differ"
        assert np.array_equal(ours.texcoords, theirs["texcoords"]), f"{where}: texcoords differ"
        assert np.array_equal(ours.triangles, theirs["triangles"]), f"{where}: triangles differ"
        assert np.array_equal(ours.triangle_texcoords, theirs["triangle_texcoords"]), f"{where}: st differ"
        assert ours.frame_names == theirs["frame_names"], f"{where}: frame names differ"
        assert ours.skins == [s.replace("\\", "/") for s in theirs["skins"] if s.strip()], f"{where}: skins differ"
        commands = [("strip" if c.mode > 0 else "fan", [(v.s, v.t, v.vertex) for v in c.vertexes])
                    for c in theirs["glcmds"]]
        assert _same_glcmds(ours, commands), f"{where}: GL commands differ"


def real_files() -> list[Path]:
    """Every MD2 of ../shared/md2/models, sorted; empty when the folder is absent."""
    return sorted(REAL_MODELS.glob("*.md2")) if REAL_MODELS.is_dir() else []


def run(ctx: BenchContext) -> list[Row]:
    """Rows per frame count ("bulk" vs "per-vertex") and for the real folder ("folder/popecs" vs "folder/vgio").

    The objects alive before the run (numba's, other benchmarks') are frozen
    out of the garbage collector meanwhile: the per-vertex reader and vgio
    make hundreds of thousands of small objects, and every collection they
    trigger would otherwise also walk that unrelated heap (about 1.5x their
    time in a process that has imported numba).
    """
    gc.collect()
    gc.freeze()
    try:
        return _rows(ctx)
    finally:
        gc.unfreeze()


def _rows(ctx: BenchContext) -> list[Row]:
    rows: list[Row] = []
    tiny = ctx.tiny
    for frames in ctx.sizes([64, 512], quick=[512], tiny=[4]):
        ctx.progress(f"{NAME}: building a {frames}-frame model")
        data = model_bytes(frames, *((8, 4) if tiny else (64, 32)))
        check_same(data)
        model = load(data)
        info = dict(verts=model.num_vertices, tris=len(model.triangles), glcmds=len(model.glcmds),
                    mb=round(len(data) / 2**20, 2))
        rows.append(timed_row(NAME, "bulk", frames, lambda: load(data), ctx, baseline="per-vertex", **info))
        rows.append(timed_row(NAME, "per-vertex", frames, lambda: per_vertex_load(data), ctx,
                              runs=2 if tiny else (3 if ctx.quick else 5), **info))
    paths = real_files()
    if tiny:  # the smoke test: the smallest file only
        paths = sorted(paths, key=lambda p: p.stat().st_size)[:1]
    if paths:
        import_vgio_md2()  # fail at once, and visibly, when the peer is missing
        check_folder(paths)
        info = dict(files=len(paths), frames=sum(load(p).num_frames for p in paths),
                    mb=round(sum(p.stat().st_size for p in paths) / 2**20, 2))
        rows.append(timed_row(NAME, "folder/popecs", len(paths), lambda: [load(p) for p in paths], ctx,
                              baseline="folder/vgio", **info))
        rows.append(timed_row(NAME, "folder/vgio", len(paths), lambda: [vgio_load(p) for p in paths], ctx,
                              runs=2 if tiny else (3 if ctx.quick else 7), **info))
    else:
        ctx.progress(f"{NAME}: {REAL_MODELS} is absent: no folder rows")
    return compare(rows)


if __name__ == "__main__":
    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, tiny="--tiny" in sys.argv,
                                 progress=lambda m: print("..", m, file=sys.stderr))))
