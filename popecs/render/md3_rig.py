"""A Quake III player as a rig: three models joined by tags, placed in bulk for N instances.

A player is ``lower`` (legs) -> ``tag_torso`` -> ``upper`` (torso) -> ``tag_head``
-> ``head``, with a weapon on the upper's ``tag_weapon``. The legs and the torso
play separate animations (the legs clock picks lower.md3's frames, the torso
clock upper.md3's). :meth:`PlayerRig.place` takes N instances' positions,
yaws, scales and both clocks' (frame_a, frame_b, blend) and returns every
part's per-instance placement (an origin and a 3x3 matrix, model units ->
world) with the frames that part shows: all numpy over the N instances, the
tags lerped between the two frames and their axes normalised as Quake III's
R_LerpTag does.

:class:`PlayerAnimations` is the animation.cfg table in each part's own frame
numbering, indexable by small ids (the ``anim_state`` / torso state columns).

Space: Quake's model space is x forward, y left, z up; the world is x right,
y up, z toward the viewer, so at yaw 0 a player faces +x and stands upright.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

from popecs.render.animation import frame_pairs

#: model (x forward, y left, z up) -> world (x right, y up, z toward the viewer)
MODEL_TO_WORLD = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])

PARTS = ("lower", "upper", "head", "weapon")


class TaggedModel(Protocol):
    """What the rig needs of an MD3 model (popecs.md3.MD3Model has it)."""

    tag_names: list[str]
    tag_origins: np.ndarray   # (F, T, 3)
    tag_axes: np.ndarray      # (F, T, 3, 3): axes[f, t, i] is the tag's i-th axis vector
    surfaces: list[Any]


def lerp_tags(model: TaggedModel, tag: str, frame_a: npt.ArrayLike, frame_b: npt.ArrayLike,
              blend: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Tag ``tag`` of ``model`` between two frames for N instances: origins (N, 3), axes (N, 3, 3), normalised.

    A missing tag (or a model without frames) gives the identity at the origin, so a part whose parent lacks
    the tag still shows, at the parent's own origin.
    """
    fa = np.atleast_1d(np.asarray(frame_a, dtype=np.intp))
    n = len(fa)
    if tag not in model.tag_names or np.asarray(model.tag_origins).shape[0] == 0:
        return np.zeros((n, 3)), np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
    t_index = model.tag_names.index(tag)
    last = np.asarray(model.tag_origins).shape[0] - 1
    fa = np.clip(fa, 0, last)
    fb = np.clip(np.broadcast_to(np.asarray(frame_b, dtype=np.intp), fa.shape), 0, last)
    t = np.broadcast_to(np.asarray(blend, dtype=np.float64), fa.shape)[:, None]
    origins = np.asarray(model.tag_origins, dtype=np.float64)[:, t_index]
    axes = np.asarray(model.tag_axes, dtype=np.float64)[:, t_index]
    o = origins[fa] + (origins[fb] - origins[fa]) * t
    a = axes[fa] + (axes[fb] - axes[fa]) * t[:, :, None]
    length = np.linalg.norm(a, axis=2, keepdims=True)
    a = np.where(length > 1e-12, a / np.where(length > 1e-12, length, 1.0), np.eye(3)[None])
    return o, a


def attach(origin: np.ndarray, matrix: np.ndarray, tag_origin: np.ndarray,
           tag_axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The placement of a child hung on a tag: child point p -> origin + matrix @ (tag_origin + tag_axes^T p)."""
    child_origin = origin + np.einsum("nij,nj->ni", matrix, tag_origin)
    child_matrix = np.matmul(matrix, np.transpose(tag_axes, (0, 2, 1)))
    return child_origin, child_matrix


def base_placement(positions: np.ndarray, yaws: npt.ArrayLike, scales: npt.ArrayLike,
                   offset: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(origins (N, 3), matrices (N, 3, 3)) of the lower part: turned by yaw about the model's z, scaled, upright.

    ``positions`` is (N, 2) (z = 0) or (N, 3); ``offset`` a model-space shift applied before turning.
    """
    positions = np.asarray(positions, dtype=np.float64)
    n = len(positions)
    pos3 = np.zeros((n, 3))
    pos3[:, : positions.shape[1]] = positions
    yaw = np.broadcast_to(np.asarray(yaws, dtype=np.float64), (n,))
    scale = np.broadcast_to(np.asarray(scales, dtype=np.float64), (n,))
    c, s = np.cos(yaw), np.sin(yaw)
    turn = np.zeros((n, 3, 3))
    turn[:, 0, 0], turn[:, 0, 1], turn[:, 1, 0], turn[:, 1, 1], turn[:, 2, 2] = c, -s, s, c, 1.0
    matrix = np.matmul(MODEL_TO_WORLD[None], turn) * scale[:, None, None]
    return pos3 + np.einsum("nij,j->ni", matrix, np.asarray(offset, np.float64)), matrix


@dataclass(frozen=True)
class PlayerAnimation:
    """One animation.cfg line: the frames it shows in its part's model, its rate and whether it loops."""

    name: str
    first: int
    last: int
    fps: float
    loop: bool
    part: str  # "both", "torso" or "legs"


class PlayerAnimations:
    """A player's animations indexable by id; legs animations are in lower.md3's numbering already.

    :meth:`frames` maps (N,) ids and seconds to the renderer's (frame_a, frame_b, blend).
    """

    def __init__(self, animations: list[PlayerAnimation]) -> None:
        if not animations:
            raise ValueError("a player needs at least one animation")
        self.animations = list(animations)
        self.names = [a.name for a in animations]
        self._ids = {a.name: i for i, a in enumerate(animations)}
        self.first = np.array([a.first for a in animations], dtype=np.int32)
        self.last = np.array([a.last for a in animations], dtype=np.int32)
        self.fps = np.array([a.fps for a in animations], dtype=np.float64)
        self.loop = np.array([a.loop for a in animations], dtype=bool)
        self.length = (self.last - self.first + 1) / np.maximum(self.fps, 1e-9)  # seconds for one play

    def __contains__(self, name: str) -> bool:
        return name in self._ids

    def index(self, name: str) -> int:
        """The id of animation ``name``; KeyError listing the known names otherwise."""
        try:
            return self._ids[name]
        except KeyError:
            raise KeyError(f"no animation {name!r}; this player has {', '.join(self.names)}") from None

    def pick(self, *names: str) -> int:
        """The id of the first of ``names`` the player has, -1 if none."""
        return next((self._ids[n] for n in names if n in self._ids), -1)

    def frames(self, ids: npt.ArrayLike, elapsed: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(frame_a, frame_b, blend) for (N,) animation ids and seconds elapsed in each."""
        ids = np.asarray(ids, dtype=np.int64)
        return frame_pairs(self.first[ids], self.last[ids], self.fps[ids], elapsed, self.loop[ids])


@dataclass
class PartPlacement:
    """Where N instances of one part go: origins (N, 3), matrices (N, 3, 3) and the frames they show."""

    origins: np.ndarray
    matrices: np.ndarray
    frame_a: np.ndarray
    frame_b: np.ndarray
    blend: np.ndarray


@dataclass
class PlayerRig:
    """A player's models (``head`` and ``weapon`` may be None), its animations and its placement constants.

    ``offset`` (model units, lower.md3's space) moves the standing player's box centre onto the
    instance position; ``unit_scale`` is the scale at which that standing player is 2 world units tall,
    so a critter of radius r is drawn ``2 r`` tall at ``r * unit_scale``.
    """

    lower: Any
    upper: Any
    head: Any
    weapon: Any
    animations: PlayerAnimations
    name: str = ""
    offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    unit_scale: float = 1.0
    reach: float = 1.0  # the furthest a drawn vertex gets from the position, per unit radius (any frame, bounded)
    player: Any = None  # the popecs.md3.MD3Player it was made from, when it was

    def __post_init__(self) -> None:
        self.offset, self.unit_scale, self.reach = self._fit()

    def parts(self) -> dict[str, Any]:
        """The present parts by name, in drawing order."""
        found = {"lower": self.lower, "upper": self.upper, "head": self.head, "weapon": self.weapon}
        return {k: v for k, v in found.items() if v is not None}

    def standing(self) -> tuple[int, int]:
        """The (legs, torso) animation ids of a standing player."""
        a = self.animations
        legs = a.pick("LEGS_IDLE", "LEGS_WALK", "LEGS_RUN")
        torso = a.pick("TORSO_STAND", "TORSO_STAND2", "TORSO_GESTURE")
        return max(legs, 0), max(torso, 0)

    def _fit(self) -> tuple[np.ndarray, float, float]:
        legs, torso = self.standing()
        fa_l, _, _ = self.animations.frames([legs], [0.0])
        fa_t, _, _ = self.animations.frames([torso], [0.0])
        placed = self.place(np.zeros((1, 3)), 0.0, 1.0, (fa_l, fa_l, np.zeros(1)), (fa_t, fa_t, np.zeros(1)),
                            offset=np.zeros(3))
        points = []
        for name, model in self.parts().items():
            if name == "weapon":  # the box is the body's: a gun held forward must not shift the player back
                continue
            p = placed[name]
            for s in model.surfaces:
                verts = np.asarray(s.positions)
                if verts.size == 0:
                    continue
                f = int(np.clip(p.frame_a[0], 0, len(verts) - 1))
                points.append(verts[f] @ p.matrices[0].T + p.origins[0])
        if not points:
            return np.zeros(3), 1.0, 1.0
        allp = np.concatenate(points)
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        centre_world = (lo + hi) / 2
        height = float(hi[1] - lo[1]) or 1.0
        # the model's z axis is the body's vertical axis: shift only along it, centring the box's height
        offset = np.array([0.0, 0.0, -centre_world[1]])
        centre_world = np.array([0.0, centre_world[1], 0.0])
        unit = 2.0 / height
        reach = float(np.linalg.norm(allp - centre_world, axis=1).max()) * unit * 1.5  # poses move: leave room
        return offset, unit, max(reach, 1.0)

    def place(self, positions: np.ndarray, yaws: npt.ArrayLike, scales: npt.ArrayLike,
              legs: tuple[np.ndarray, np.ndarray, np.ndarray], torso: tuple[np.ndarray, np.ndarray, np.ndarray],
              offset: np.ndarray | None = None) -> dict[str, PartPlacement]:
        """Every present part's placement for N instances (``scales`` in model units per world unit).

        ``legs`` and ``torso`` are each (frame_a, frame_b, blend) arrays of N, in lower.md3's and
        upper.md3's numbering. The head and the weapon show their frame 0.
        """
        origin, matrix = base_placement(positions, yaws, scales, self.offset if offset is None else offset)
        n = len(origin)
        out = {"lower": PartPlacement(origin, matrix, *legs)}
        to, ta = lerp_tags(self.lower, "tag_torso", *legs)
        u_origin, u_matrix = attach(origin, matrix, to, ta)
        out["upper"] = PartPlacement(u_origin, u_matrix, *torso)
        still = (np.zeros(n, np.int32), np.zeros(n, np.int32), np.zeros(n, np.float32))
        if self.head is not None:
            ho, ha = lerp_tags(self.upper, "tag_head", *torso)
            out["head"] = PartPlacement(*attach(u_origin, u_matrix, ho, ha), *still)
        if self.weapon is not None:
            wo, wa = lerp_tags(self.upper, "tag_weapon", *torso)
            out["weapon"] = PartPlacement(*attach(u_origin, u_matrix, wo, wa), *still)
        return out
