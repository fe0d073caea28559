"""MD3 players: load a three-part player (lower/upper/head, animation.cfg, skins) from ../shared/md3, and pose many.

``player/<name>`` loads every real complete player in ../shared/md3 with
:func:`popecs.md3.load_player` (N = the vertex records its three models
hold), against ``per-vertex/<name>``, a straightforward reader that unpacks
every vertex with struct. ``pose`` places the parts of N players (legs and
torso frame pairs and blends, a weapon) in one bulk call, against
``pose/per-player``, the same call once per player. Without ../shared/md3
(a user's fresh clone) there are no player rows.
"""
from __future__ import annotations

import math
import os
import struct
import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np

from benchmarks.harness import BenchContext, Row, compare, timed_row
from popecs.md3 import load_player, pose_players

NAME = "md3_load"
DESCRIPTION = "load each real three-part MD3 player of ../shared/md3 (N = vertex records), and pose N players"

SHARED = Path(__file__).resolve().parents[1].parent / "shared" / "md3"
PLAYER_FOLDERS = (
    "q3shafe+trepidation/game-media/pak0-gpl2data/models/players/major",
    "q3shafe+trepidation/game-media/pak1-ccdata/models/players/zveeep",
    "q3shafe+trepidation/game-media/pak0-gpl2data/models/players/beret",
)
WEAPON = "q3shafe+trepidation/game-media/pak1-ccdata/models/weapons2/bfg/bfg.md3"


def players() -> list[Path]:
    """The complete real players present (empty without ../shared/md3)."""
    return [SHARED / f for f in PLAYER_FOLDERS if (SHARED / f / "lower.md3").is_file()]


def per_vertex_md3(data: bytes) -> dict[str, object]:
    """The baseline: an MD3 read with struct.unpack, one record (and one vertex) at a time."""
    (_ident, _version, _name, _flags, nf, nt, ns, _skins, ofs_frames, ofs_tags, ofs_surfaces,
     _eof) = struct.unpack_from("<ii64siiiiiiiii", data)
    frames = [struct.unpack_from("<10f16s", data, ofs_frames + 56 * f) for f in range(nf)]
    tags = [struct.unpack_from("<64s12f", data, ofs_tags + 112 * k) for k in range(nf * nt)]
    surfaces, start = [], ofs_surfaces
    for _ in range(ns):
        fields = struct.unpack_from("<i64s10i", data, start)
        (_i, name, _fl, sf, nsh, nv, ntri, o_tri, o_sh, o_st, o_xyz, o_end) = fields
        shaders = [struct.unpack_from("<64si", data, start + o_sh + 68 * i)[0].split(b"\0")[0] for i in range(nsh)]
        tris = [struct.unpack_from("<3i", data, start + o_tri + 12 * i) for i in range(ntri)]
        st = [struct.unpack_from("<2f", data, start + o_st + 8 * i) for i in range(nv)]
        positions, normals = [], []
        for f in range(sf):
            fp, fn = [], []
            for v in range(nv):
                x, y, z, code = struct.unpack_from("<3hH", data, start + o_xyz + 8 * (f * nv + v))
                fp.append((x / 64.0, y / 64.0, z / 64.0))
                lat, lng = (code >> 8) * (2 * math.pi / 256), (code & 255) * (2 * math.pi / 256)
                fn.append((math.cos(lat) * math.sin(lng), math.sin(lat) * math.sin(lng), math.cos(lng)))
            positions.append(fp)
            normals.append(fn)
        surfaces.append((name, shaders, np.array(tris), np.array(st, np.float32), np.array(positions, np.float32),
                         np.array(normals, np.float32)))
        start += o_end
    return {"frames": frames, "tags": tags, "surfaces": surfaces}


def per_vertex_player(folder: Path) -> list[dict[str, object]]:
    """The baseline for a player: its three models through :func:`per_vertex_md3` (skins and cfg are small)."""
    return [per_vertex_md3((folder / f"{part}.md3").read_bytes()) for part in ("lower", "upper", "head")]


def check_same(folder: Path) -> int:
    """Both readers give the same positions and normals; returns the player's vertex records."""
    player = load_player(folder)
    slow = per_vertex_player(folder)
    records = 0
    for model, ref in zip((player.lower, player.upper, player.head), slow, strict=True):
        for surface, (_name, _sh, _tris, _st, positions, normals) in zip(model.surfaces, ref["surfaces"], strict=True):
            assert np.array_equal(surface.positions, positions), f"{folder.name} {surface.name}: positions differ"
            assert np.allclose(surface.normals, normals, atol=1e-6), f"{folder.name} {surface.name}: normals differ"
            records += surface.positions.shape[0] * surface.positions.shape[1]
    return records


def run(ctx: BenchContext) -> list[Row]:
    """A "player/<name>" row (vs "per-vertex/<name>") per real player, then "pose" (vs "pose/per-player")."""
    rows: list[Row] = []
    found = players()[:1] if ctx.tiny else players()
    for folder in found:
        records = check_same(folder)
        name = folder.name
        rows.append(timed_row(NAME, f"player/{name}", records, lambda f=folder: load_player(f), ctx,
                              baseline=f"per-vertex/{name}", parts=3))
        rows.append(timed_row(NAME, f"per-vertex/{name}", records, lambda f=folder: per_vertex_player(f), ctx,
                              runs=1 if ctx.tiny else 3))
    if found:
        player = load_player(found[0], weapon=SHARED / WEAPON if (SHARED / WEAPON).is_file() else None)
        rng = np.random.default_rng(0)
        for n in ctx.sizes([100, 1000], quick=[1000], tiny=[10]):
            legs = rng.integers(0, player.lower.num_frames, (n, 2))
            torso = rng.integers(0, player.upper.num_frames, (n, 2))
            blend = rng.random(n)

            def one_by_one(n: int = n, legs: np.ndarray = legs, torso: np.ndarray = torso,
                           blend: np.ndarray = blend) -> None:
                for i in range(n):
                    pose_players(player, legs[i:i + 1], blend[i:i + 1], torso[i:i + 1], blend[i:i + 1])

            rows.append(timed_row(NAME, "pose", n, lambda: pose_players(player, legs, blend, torso, blend), ctx,
                                  baseline="pose/per-player", player=found[0].name))
            rows.append(timed_row(NAME, "pose/per-player", n, one_by_one, ctx, runs=1 if ctx.tiny else 3))
    return compare(rows)


if __name__ == "__main__":
    from benchmarks.report import print_table

    print_table(run(BenchContext(quick="--quick" in sys.argv, tiny="--tiny" in sys.argv,
                                 progress=lambda m: print("..", m, file=sys.stderr))))
