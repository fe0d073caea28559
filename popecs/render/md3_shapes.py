"""A small MD3 player made in code (boxes joined by tags), for tests and benchmarks that need no model files.

Real :class:`popecs.md3.MD3Model` / :class:`popecs.md3.player.MD3Player` objects, built with
:func:`popecs.md3.build_model` instead of read from files, so the renderer, the rig and the draw counts
work without ../shared/md3. :func:`box_player` is the player: legs (two surfaces), a torso, a head and a
gun held forward on the torso's tag_weapon. :func:`write_box_player` saves it as a real player folder
(lower/upper/head.md3, animation.cfg, default skins and a skin picture) and its gun as an .md3 file.
"""
from __future__ import annotations

import os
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
    spec = box(size, centre, frames, name, ("box.png",))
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
    head = build_model([box((8, 8, 8), (0, 0, 4), 1, "h_head", ("box.png",))])
    gun = build_model([box((16, 3, 3), (8, 0, 0), 1, "w_gun", ("box.png",))]) if weapon else None
    md3 = MD3Player(folder=Path("boxman"), skin_name="default", lower=lower, upper=upper, head=head,
                    animations=None, skins={}, weapon=gun)
    return PlayerRig(md3, PlayerAnimations(ANIMATIONS), name="boxman")


#: the box player's animation.cfg, Quake III's positional layout (legs numbered in lower.md3's frames: the
#: first legs line starts where TORSO_GESTURE does, so the legs offset is 0)
ANIMATION_CFG = """// the box player of popecs.render.md3_shapes: first frame, frames, looping frames, fps
sex m
0 4 0 10 // BOTH_DEATH1
3 1 0 10 // BOTH_DEAD1
0 4 0 10 // BOTH_DEATH2
3 1 0 10 // BOTH_DEAD2
0 4 0 10 // BOTH_DEATH3
3 1 0 10 // BOTH_DEAD3
4 2 0 15 // TORSO_GESTURE
4 2 0 15 // TORSO_ATTACK
4 2 0 15 // TORSO_ATTACK2
4 2 0 15 // TORSO_DROP
4 2 0 15 // TORSO_RAISE
6 1 0 5 // TORSO_STAND
6 1 0 5 // TORSO_STAND2
4 1 1 10 // LEGS_WALKCR
1 4 4 15 // LEGS_WALK
1 4 4 15 // LEGS_RUN
1 4 4 15 // LEGS_BACK
1 4 4 15 // LEGS_SWIM
5 2 0 15 // LEGS_JUMP
5 2 0 15 // LEGS_LAND
5 2 0 15 // LEGS_JUMPB
5 2 0 15 // LEGS_LANDB
7 1 1 8 // LEGS_IDLE
7 1 1 8 // LEGS_IDLECR
7 1 1 8 // LEGS_TURN
"""


def write_box_player(folder: str | os.PathLike[str]) -> Path:
    """Save the box player as a player folder (and ``gun.md3`` in it, a weapon); returns the folder.

    Every surface wears ``box.png`` (an 8x8 picture written beside the models): its own shader names
    it, and so do the ``*_default.skin`` files. Made from numbers only, so tests and examples have a complete player
    without any third-party files.
    """
    from PIL import Image

    from popecs.md3 import save

    root = Path(folder)
    root.mkdir(parents=True, exist_ok=True)
    rig = box_player()
    for part, model in rig.parts().items():
        save(model, root / ("gun.md3" if part == "weapon" else f"{part}.md3"))
        if part != "weapon":
            lines = [f"{s.name},box.png" for s in model.surfaces] + [f"{t}," for t in model.tag_names]
            (root / f"{part}_default.skin").write_text("\n".join(lines) + "\n")
    (root / "animation.cfg").write_text(ANIMATION_CFG)
    check = (np.indices((8, 8)).sum(axis=0) % 2).astype(np.uint8)
    picture = np.where(check[..., None] == 1, [230, 180, 60, 255], [60, 120, 230, 255]).astype(np.uint8)
    Image.fromarray(picture, "RGBA").save(root / "box.png")
    return root
