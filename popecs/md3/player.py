"""Quake III players: lower, upper and head models joined by tags, posed in bulk for many players at once.

A player folder holds ``lower.md3`` (legs, with ``tag_torso``), ``upper.md3``
(torso, with ``tag_head`` and ``tag_weapon``), ``head.md3``, an
``animation.cfg`` and ``<part>_<skin>.skin`` files. The legs and the torso
animate independently (each has its own frame pair and blend); the head
follows the torso and a weapon sits on the torso's ``tag_weapon``.

Transforms follow Quake III's convention (``CG_PositionEntityOnTag``): a
part's ``axes`` (3, 3) has the part's x, y and z axes as *rows*, in world
coordinates, so a point ``p`` of the part's model is at
``origin + p @ axes``. A child on a tag of its parent is at::

    child.origin = parent.origin + tag.origin @ parent.axes
    child.axes   = tag.axes @ parent.axes

where ``tag`` is the parent model's tag lerped between the parent's two
frames, each axis normalised (``R_LerpTag``) and then re-orthonormalised.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from popecs.md3.animations import AnimationConfig, load_animation_cfg
from popecs.md3.errors import MD3Error, warn
from popecs.md3.model import MD3Model
from popecs.md3.reader import load
from popecs.md3.skins import Skin, find_file, load_skin_file

PARTS = ("lower", "upper", "head")


@dataclass
class MD3Player:
    """A loaded player: the three part models, their skins, animation.cfg and an optional weapon.

    ``skins`` maps each part (and "weapon") to its :class:`Skin`, or None
    when the folder has no ``<part>_<skin>.skin`` (the surfaces' own
    shader names are then used). ``animations`` is None when the folder has
    no animation.cfg. ``warnings`` gathers what loading tolerated.
    """

    folder: Path
    skin_name: str
    lower: MD3Model
    upper: MD3Model
    head: MD3Model
    animations: AnimationConfig | None
    skins: dict[str, Skin | None]
    weapon: MD3Model | None = None
    weapon_path: Path | None = None
    warnings: list[str] = field(default_factory=list)

    @property
    def parts(self) -> dict[str, MD3Model]:
        """{"lower", "upper", "head" (and "weapon" when there is one): model}."""
        out = {"lower": self.lower, "upper": self.upper, "head": self.head}
        if self.weapon is not None:
            out["weapon"] = self.weapon
        return out

    def pose(self, legs_frames: np.ndarray, legs_blend: np.ndarray, torso_frames: np.ndarray,
             torso_blend: np.ndarray, root_origins: np.ndarray | None = None,
             root_axes: np.ndarray | None = None) -> PlayerPose:
        """Every part's transform for N players; see :func:`pose_players`."""
        return pose_players(self, legs_frames, legs_blend, torso_frames, torso_blend, root_origins, root_axes)


@dataclass
class PartTransforms:
    """N transforms of one part: ``origins`` float32 (N, 3) and ``axes`` float32 (N, 3, 3) (rows = axes)."""

    origins: np.ndarray
    axes: np.ndarray

    def matrices(self) -> np.ndarray:
        """float32 (N, 4, 4) in the column-vector convention: ``M @ (x, y, z, 1)`` is the world point."""
        n = len(self.origins)
        m = np.zeros((n, 4, 4), np.float32)
        m[:, :3, :3] = np.swapaxes(self.axes, 1, 2)
        m[:, :3, 3] = self.origins
        m[:, 3, 3] = 1.0
        return m

    def apply(self, points: np.ndarray) -> np.ndarray:
        """World positions (N, P, 3) of model points (P, 3) or per-player points (N, P, 3)."""
        out: np.ndarray = (np.asarray(points, np.float32) @ self.axes) + self.origins[:, None, :]
        return out


@dataclass
class PlayerPose:
    """The world transforms of each part of N players (``weapon`` None without a weapon)."""

    lower: PartTransforms
    upper: PartTransforms
    head: PartTransforms
    weapon: PartTransforms | None = None

    def parts(self) -> dict[str, PartTransforms]:
        """{"lower", "upper", "head" (and "weapon"): transforms}."""
        out = {"lower": self.lower, "upper": self.upper, "head": self.head}
        if self.weapon is not None:
            out["weapon"] = self.weapon
        return out


def orthonormalise(axes: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3) nearest in spirit to ``axes``: Gram-Schmidt on the rows, x first.

    Row 0 keeps its direction, row 1 loses its part along row 0, row 2 is
    their cross product with the sign (handedness) of the given row 2. A
    degenerate row falls back to a perpendicular so the result is always
    orthonormal.
    """
    a = np.asarray(axes, np.float64)
    x = _unit(a[..., 0, :], np.array([1.0, 0.0, 0.0]))
    y = a[..., 1, :] - np.sum(a[..., 1, :] * x, axis=-1, keepdims=True) * x
    fallback = np.cross(x, np.where(np.abs(x[..., :1]) < 0.9, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])))
    y = _unit(y, fallback)
    z = np.cross(x, y)
    sign = np.where(np.sum(z * a[..., 2, :], axis=-1, keepdims=True) < 0, -1.0, 1.0)
    return np.stack([x, y, z * sign], axis=-2)


def _unit(v: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    small = length < 1e-9
    if np.any(small):
        fb = np.broadcast_to(fallback, v.shape)
        fb = fb / np.linalg.norm(fb, axis=-1, keepdims=True)
        return np.where(small, fb, v / np.where(small, 1.0, length))
    out: np.ndarray = v / length
    return out


def lerp_tag(model: MD3Model, tag: str | int, frames: np.ndarray, blend: np.ndarray) -> PartTransforms:
    """The tag of ``model`` for N frame pairs ``frames`` (N, 2) at ``blend`` (N,): 0 gives frame a, 1 frame b.

    Origins and axes are lerped, then the axes re-orthonormalised (the
    file's axes may be scaled). Raises MD3Error for an unknown tag or a
    frame outside the model.
    """
    index = model.tag_index(tag) if isinstance(tag, str) else tag
    if index is None or not 0 <= index < model.num_tags:
        raise MD3Error(f"model {model.name or '(unnamed)'} has no tag {tag!r} (its tags: {model.tag_names})")
    f = _frames(frames, model.num_frames, "frames")
    t = np.asarray(blend, np.float64).reshape(-1, 1)
    if len(t) != len(f):
        raise MD3Error(f"blend has {len(t)} values for {len(f)} frame pairs")
    o = model.tag_origins[:, index].astype(np.float64)
    a = model.tag_axes[:, index].astype(np.float64)
    a = a / np.maximum(np.linalg.norm(a, axis=2, keepdims=True), 1e-12)  # R_LerpTag normalises each axis
    origins = o[f[:, 0]] * (1 - t) + o[f[:, 1]] * t
    axes = a[f[:, 0]] * (1 - t)[:, :, None] + a[f[:, 1]] * t[:, :, None]
    return PartTransforms(origins.astype(np.float32), orthonormalise(axes).astype(np.float32))


def _frames(frames: np.ndarray, count: int, what: str) -> np.ndarray:
    f = np.asarray(frames)
    if f.ndim == 1 and f.shape == (2,):
        f = f[None]
    if f.ndim != 2 or f.shape[1] != 2 or not np.issubdtype(f.dtype, np.integer):
        raise MD3Error(f"{what} has shape {f.shape} and dtype {f.dtype}, expected integer (N, 2) frame pairs")
    if f.size and (f.min() < 0 or f.max() >= count):
        raise MD3Error(f"{what} holds frame {int(f.min()) if f.min() < 0 else int(f.max())}, expected 0..{count - 1}")
    return f.astype(np.intp)


def attach(parent: PartTransforms, tag: PartTransforms) -> PartTransforms:
    """The transforms of children on ``tag`` (in the parent's model space) of parents at ``parent``."""
    origins = parent.origins + np.einsum("ni,nij->nj", tag.origins, parent.axes)
    axes = np.einsum("nij,njk->nik", tag.axes, parent.axes)
    return PartTransforms(origins.astype(np.float32), axes.astype(np.float32))


def pose_players(player: MD3Player, legs_frames: np.ndarray, legs_blend: np.ndarray, torso_frames: np.ndarray,
                 torso_blend: np.ndarray, root_origins: np.ndarray | None = None,
                 root_axes: np.ndarray | None = None) -> PlayerPose:
    """Each part's world transform for N players, in bulk.

    ``legs_frames`` (N, 2) are lower.md3 frame pairs (frame numbers as
    :class:`~popecs.md3.animations.AnimationConfig` gives them, legs offset
    applied), ``legs_blend`` (N,) how far from the first to the second;
    ``torso_frames`` / ``torso_blend`` the same for upper.md3 (the head and
    weapon follow the torso). ``root_origins`` (N, 3) / ``root_axes`` (N, 3, 3)
    place each player's lower part (default: at the origin, unrotated).
    lower -> tag_torso -> upper -> tag_head -> head; the weapon on upper's tag_weapon.
    """
    legs = _frames(legs_frames, player.lower.num_frames, "legs_frames")
    n = len(legs)
    if root_origins is None:
        root_origins = np.zeros((n, 3), np.float32)
    if root_axes is None:
        root_axes = np.broadcast_to(np.eye(3, dtype=np.float32), (n, 3, 3))
    lower = PartTransforms(np.asarray(root_origins, np.float32).reshape(n, 3),
                           np.asarray(root_axes, np.float32).reshape(n, 3, 3))
    torso_tag = lerp_tag(player.lower, "tag_torso", legs, legs_blend)
    upper = attach(lower, torso_tag)
    torso = _frames(torso_frames, player.upper.num_frames, "torso_frames")
    if len(torso) != n:
        raise MD3Error(f"torso_frames has {len(torso)} pairs for {n} legs pairs")
    head = attach(upper, lerp_tag(player.upper, "tag_head", torso, torso_blend))
    weapon = None
    if player.weapon is not None:
        weapon = attach(upper, lerp_tag(player.upper, "tag_weapon", torso, torso_blend))
    return PlayerPose(lower, upper, head, weapon)


def load_player(folder: str | os.PathLike[str], skin: str = "default",
                weapon: str | os.PathLike[str] | MD3Model | None = None) -> MD3Player:
    """Load the player in ``folder``: lower.md3, upper.md3, head.md3, animation.cfg and the ``skin`` skins.

    File names match case-insensitively. ``weapon`` (a path or a loaded
    model) is placed on upper.md3's ``tag_weapon``. Raises MD3Error when a
    part is missing or broken or lacks the tag that joins it (lower's
    ``tag_torso``, upper's ``tag_head``, and ``tag_weapon`` with a weapon);
    a missing animation.cfg or skin is only a warning.
    """
    root = Path(folder)
    if not root.is_dir():
        raise MD3Error(f"player folder {str(root)!r} does not exist")
    notes: list[str] = []
    models = {}
    for part in PARTS:
        path = find_file(root, f"{part}.md3")
        if path is None:
            raise MD3Error(f"player {str(root)!r} has no {part}.md3 (a player needs lower, upper and head)")
        models[part] = load(path)
        notes += [f"{part}.md3: {w}" for w in models[part].warnings]
    for part, tag in (("lower", "tag_torso"), ("upper", "tag_head")):
        if models[part].tag_index(tag) is None:
            raise MD3Error(f"player {str(root)!r}: {part}.md3 has no {tag} (its tags: {models[part].tag_names})")
    cfg_path = find_file(root, "animation.cfg")
    animations = None
    if cfg_path is None:
        warn(notes, f"player {str(root)!r} has no animation.cfg")
    else:
        animations = load_animation_cfg(cfg_path)
        notes += [f"animation.cfg: {w}" for w in animations.warnings]
        for problem in animations.check_frames(models["lower"].num_frames, models["upper"].num_frames):
            warn(notes, f"animation.cfg: {problem}")
    skins: dict[str, Skin | None] = {}
    for part in PARTS:
        path = find_file(root, f"{part}_{skin}.skin")
        if path is None:
            warn(notes, f"player {str(root)!r} has no {part}_{skin}.skin (the surfaces' own shaders are used)")
            skins[part] = None
        else:
            skins[part] = load_skin_file(path)
    weapon_model, weapon_path = None, None
    if weapon is not None:
        if isinstance(weapon, MD3Model):
            weapon_model = weapon
        else:
            weapon_path = Path(weapon)
            weapon_model = load(weapon_path)
        if models["upper"].tag_index("tag_weapon") is None:
            raise MD3Error(f"player {str(root)!r}: upper.md3 has no tag_weapon to hold a weapon "
                           f"(its tags: {models['upper'].tag_names})")
    return MD3Player(folder=root, skin_name=skin, lower=models["lower"], upper=models["upper"], head=models["head"],
                     animations=animations, skins=skins, weapon=weapon_model, weapon_path=weapon_path, warnings=notes)
