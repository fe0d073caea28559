"""A tiny synthetic MD3 player made in code (boxes joined by tags), for tests that need no model files.

It has the attributes the drawing side reads from ``popecs.md3`` models (surfaces with
positions/normals/texcoords/triangles per frame, tags per frame), so the renderer, the rig and the
draw counts are tested without ../shared/md3.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from popecs.render.md3_rig import PlayerAnimation, PlayerAnimations, PlayerRig

# the 12 triangles of a unit box, wound clockwise seen from outside (as Quake III files are)
_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=np.float64)
_FACES = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]


@dataclass
class Surface:
    name: str
    shaders: list[str]
    triangles: np.ndarray
    texcoords: np.ndarray
    positions: np.ndarray
    normals: np.ndarray


@dataclass
class Model:
    surfaces: list[Surface]
    tag_names: list[str] = field(default_factory=list)
    tag_origins: np.ndarray = field(default_factory=lambda: np.zeros((1, 0, 3)))
    tag_axes: np.ndarray = field(default_factory=lambda: np.zeros((1, 0, 3, 3)))

    @property
    def num_frames(self) -> int:
        return int(self.surfaces[0].positions.shape[0]) if self.surfaces else 1


def box_surface(name: str, half: tuple[float, float, float], centre: tuple[float, float, float],
                frames: int = 1, sway: float = 0.0) -> Surface:
    """A box (24 vertices, flat normals), moved ``sway`` units along x per frame."""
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
    pos = np.stack([base + np.array([sway * f, 0.0, 0.0]) for f in range(frames)])
    return Surface(name, [name], np.array(tris, np.int32), np.array(uvs, np.float32), pos.astype(np.float32),
                   np.broadcast_to(np.array(normals, np.float32), pos.shape).copy())


def tags(names: list[str], origins: list[tuple[float, float, float]], frames: int) -> tuple[np.ndarray, np.ndarray]:
    o = np.broadcast_to(np.array(origins, np.float64), (frames, len(names), 3)).copy()
    a = np.broadcast_to(np.eye(3), (frames, len(names), 3, 3)).copy()
    return o, a


def player(frames: int = 8, weapon: bool = True) -> PlayerRig:
    """A box player 56 units tall: legs (2 surfaces), torso, head and a gun sticking forward from the hand."""
    lower = Model([box_surface("l_left", (3, 3, 12), (0, 5, -12), frames, 0.5),
                   box_surface("l_right", (3, 3, 12), (0, -5, -12), frames, -0.5)])
    lower.tag_names = ["tag_torso"]
    lower.tag_origins, lower.tag_axes = tags(["tag_torso"], [(0, 0, 2)], frames)
    upper = Model([box_surface("u_torso", (4, 8, 10), (0, 0, 10), frames)])
    upper.tag_names = ["tag_head", "tag_weapon"]
    upper.tag_origins, upper.tag_axes = tags(upper.tag_names, [(0, 0, 20), (6, -10, 12)], frames)
    head = Model([box_surface("h_head", (4, 4, 4), (0, 0, 4))])
    gun = Model([box_surface("w_gun", (8, 1.5, 1.5), (8, 0, 0))]) if weapon else None
    anims = PlayerAnimations([
        PlayerAnimation("BOTH_DEATH1", 0, 3, 10.0, False, "both"),
        PlayerAnimation("TORSO_ATTACK", 4, 5, 15.0, False, "torso"),
        PlayerAnimation("TORSO_STAND", 6, 6, 5.0, True, "torso"),
        PlayerAnimation("LEGS_RUN", 1, 4, 15.0, True, "legs"),
        PlayerAnimation("LEGS_JUMP", 5, 6, 15.0, False, "legs"),
        PlayerAnimation("LEGS_IDLE", 7, 7, 8.0, True, "legs"),
    ])
    return PlayerRig(lower, upper, head, gun, anims, name="boxman")
