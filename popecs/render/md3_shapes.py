"""A small MD3 player made in code (boxes joined by tags), for tests and benchmarks that need no model files.

Real :class:`popecs.md3.MD3Model` / :class:`popecs.md3.player.MD3Player` objects, built with
:func:`popecs.md3.build_model` instead of read from files, so the renderer, the rig and the draw counts
work without ../shared/md3. :func:`box_player` is the player: legs (two surfaces), a torso, a head and a
gun held forward on the torso's tag_weapon.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from popecs.md3.builder import SurfaceSpec, box, build_model
from popecs.md3.player import MD3Player
from popecs.render.md3_rig import PlayerAnimation, PlayerAnimations, PlayerRig

#: the box player's animation table (its frames in both models' numbering)
ANIMATIONS = [
    PlayerAnimation("BOTH_DEATH1", 0, 3, 10.0, False, "both"),
    PlayerAnimation("TORSO_ATTACK", 4, 5, 15.0, False, "torso"),
    PlayerAnimation("TORSO_STAND", 6, 6, 5.0, True, "torso"),
    PlayerAnimation("LEGS_RUN", 1, 4, 15.0, True, "legs"),
    PlayerAnimation("LEGS_JUMP", 5, 6, 15.0, False, "legs"),
    PlayerAnimation("LEGS_IDLE", 7, 7, 8.0, True, "legs"),
]


def swaying_box(name: str, size: tuple[float, float, float], centre: tuple[float, float, float], frames: int = 1,
                sway: float = 0.0) -> SurfaceSpec:
    """A box surface moved ``sway`` model units along x per frame (frame f is f * sway forward)."""
    spec = box(size, centre, frames, name, (name,))
    spec.positions = spec.positions + (np.arange(frames) * sway)[:, None, None] * np.array([1.0, 0.0, 0.0])
    return spec


def _tags(origins: dict[str, tuple[float, float, float]]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    return {name: (np.array(o, np.float32), np.eye(3, dtype=np.float32)) for name, o in origins.items()}


def box_player(frames: int = 8, weapon: bool = True) -> PlayerRig:
    """A box player 56 units tall: legs (2 surfaces), torso, head and a gun held forward at the hand."""
    lower = build_model([swaying_box("l_left", (6, 6, 24), (0, 5, -12), frames, 0.5),
                         swaying_box("l_right", (6, 6, 24), (0, -5, -12), frames, -0.5)],
                        tags=_tags({"tag_torso": (0, 0, 2)}))
    upper = build_model([swaying_box("u_torso", (8, 16, 20), (0, 0, 10), frames)],
                        tags=_tags({"tag_head": (0, 0, 20), "tag_weapon": (6, -10, 12)}))
    head = build_model([box((8, 8, 8), (0, 0, 4), 1, "h_head", ("h_head",))])
    gun = build_model([box((16, 3, 3), (8, 0, 0), 1, "w_gun", ("w_gun",))]) if weapon else None
    md3 = MD3Player(folder=Path("boxman"), skin_name="default", lower=lower, upper=upper, head=head,
                    animations=None, skins={}, weapon=gun)
    return PlayerRig(md3, PlayerAnimations(ANIMATIONS), name="boxman")
