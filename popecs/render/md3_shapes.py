"""A small MD3 player made in code (boxes joined by tags), for tests and benchmarks that need no model files.

Real :class:`popecs.md3.MD3Model` / :class:`popecs.md3.player.MD3Player` objects, built from numbers
instead of read from files, so the renderer, the rig and the draw counts work without ../shared/md3.
:func:`box_player` is the player: legs (two surfaces), a torso, a head and a gun held forward.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from popecs.md3 import MD3Model, MD3Surface, encode_normals
from popecs.md3.player import MD3Player
from popecs.render.md3_rig import PlayerAnimation, PlayerAnimations, PlayerRig

# a unit box's faces (corner indices), each wound clockwise seen from outside (as Quake III files are)
_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=np.float64)
_FACES = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]


def box_surface(name: str, half: tuple[float, float, float], centre: tuple[float, float, float],
                frames: int = 1, sway: float = 0.0) -> MD3Surface:
    """A box (24 vertices, flat outward normals), moved ``sway`` units along x per frame."""
    verts, normals, uvs, tris = [], [], [], []
    for face in _FACES:
        quad = _CORNERS[list(face)]
        n = np.cross(quad[2] - quad[0], quad[1] - quad[0])
        n /= np.linalg.norm(n)
        start = len(verts)
        verts += list(quad)
        normals += [n] * 4
        uvs += [(0, 0), (1, 0), (1, 1), (0, 1)]
        tris += [(start, start + 1, start + 2), (start, start + 2, start + 3)]
    base = np.array(verts) * np.array(half) + np.array(centre)
    pos = np.stack([base + np.array([sway * f, 0.0, 0.0]) for f in range(frames)]).astype(np.float32)
    codes = encode_normals(np.broadcast_to(np.array(normals), pos.shape))
    return MD3Surface(name, [name], np.array(tris, np.int32), np.array(uvs, np.float32), pos, codes)


def model(surfaces: list[MD3Surface], tags: dict[str, tuple[float, float, float]], frames: int) -> MD3Model:
    """An MD3Model of ``surfaces`` with fixed ``tags`` (name: origin, identity axes) on every frame."""
    names = list(tags)
    origins = np.broadcast_to(np.array([tags[n] for n in names], np.float32).reshape(len(names), 3),
                              (frames, len(names), 3)).copy()
    axes = np.broadcast_to(np.eye(3, dtype=np.float32), (frames, len(names), 3, 3)).copy()
    bounds = np.zeros((frames, 2, 3), np.float32)
    return MD3Model(frame_names=[f"f{i}" for i in range(frames)], frame_bounds=bounds,
                    frame_origins=np.zeros((frames, 3), np.float32), frame_radii=np.zeros(frames, np.float32),
                    tag_names=names, tag_origins=origins, tag_axes=axes, surfaces=surfaces)


#: the box player's animation table (its frames in both models' numbering)
ANIMATIONS = [
    PlayerAnimation("BOTH_DEATH1", 0, 3, 10.0, False, "both"),
    PlayerAnimation("TORSO_ATTACK", 4, 5, 15.0, False, "torso"),
    PlayerAnimation("TORSO_STAND", 6, 6, 5.0, True, "torso"),
    PlayerAnimation("LEGS_RUN", 1, 4, 15.0, True, "legs"),
    PlayerAnimation("LEGS_JUMP", 5, 6, 15.0, False, "legs"),
    PlayerAnimation("LEGS_IDLE", 7, 7, 8.0, True, "legs"),
]


def box_player(frames: int = 8, weapon: bool = True) -> PlayerRig:
    """A box player 56 units tall: legs (2 surfaces), torso, head and a gun held forward at the hand."""
    lower = model([box_surface("l_left", (3, 3, 12), (0, 5, -12), frames, 0.5),
                   box_surface("l_right", (3, 3, 12), (0, -5, -12), frames, -0.5)], {"tag_torso": (0, 0, 2)}, frames)
    upper = model([box_surface("u_torso", (4, 8, 10), (0, 0, 10), frames)],
                  {"tag_head": (0, 0, 20), "tag_weapon": (6, -10, 12)}, frames)
    head = model([box_surface("h_head", (4, 4, 4), (0, 0, 4))], {}, 1)
    gun = model([box_surface("w_gun", (8, 1.5, 1.5), (8, 0, 0))], {}, 1) if weapon else None
    md3 = MD3Player(folder=Path("boxman"), skin_name="default", lower=lower, upper=upper, head=head,
                    animations=None, skins={}, weapon=gun)
    return PlayerRig(md3, PlayerAnimations(ANIMATIONS), name="boxman")
