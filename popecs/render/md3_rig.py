"""A Quake III player as a rig: three models joined by tags, placed in bulk for N instances.

A player is ``lower`` (legs) -> ``tag_torso`` -> ``upper`` (torso) -> ``tag_head``
-> ``head``, with a weapon on the upper's ``tag_weapon``. The legs and the torso
play separate animations (the legs clock picks lower.md3's frames, the torso
clock upper.md3's). :meth:`PlayerRig.place` takes N instances' positions,
yaws, scales and both clocks' (frame_a, frame_b, blend) and returns every
part's per-instance placement (an origin and a 3x3 matrix, model units ->
world) with the frames that part shows: all numpy over the N instances, the
tags lerped and chained by :func:`popecs.md3.player.pose_players`.

:class:`PlayerAnimations` is the animation.cfg table in each part's own frame
numbering, indexable by small ids (the ``anim_state`` / torso state columns).

Space: Quake's model space is x forward, y left, z up; the world is x right,
y up, z toward the viewer, so at yaw 0 a player faces +x and stands upright.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from popecs.render.animation import frame_pairs

#: model (x forward, y left, z up) -> world (x right, y up, z toward the viewer)
MODEL_TO_WORLD = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])

PARTS = ("lower", "upper", "head", "weapon")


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

    :meth:`frames` maps (N,) ids and seconds to the renderer's (frame_a, frame_b, blend). With a
    ``table`` (a :class:`popecs.md3.animations.AnimationTable` of the same animations, in the same
    order) the frames are Quake III's (partial loops of the last ``looping`` frames, reversed
    animations); without one (a player made in code) a looping animation cycles all its frames.
    """

    def __init__(self, animations: list[PlayerAnimation], table: Any = None) -> None:
        if not animations:
            raise ValueError("a player needs at least one animation")
        if table is not None and list(table.names) != [a.name for a in animations]:
            raise ValueError(f"the animation table's names {table.names} differ from the animations'")
        self.table = table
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

    def __getitem__(self, name: str) -> PlayerAnimation:
        return self.animations[self.index(name)]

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
        if self.table is not None:
            pairs, blend = self.table.frames_at(ids, np.broadcast_to(np.asarray(elapsed, np.float64), ids.shape))
            return pairs[:, 0].astype(np.int32), pairs[:, 1].astype(np.int32), np.asarray(blend, np.float32)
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
    """A loaded player (a :class:`popecs.md3.MD3Player`), its animation table and its placement constants.

    ``offset`` (model units, lower.md3's space) moves the standing player's box centre onto the
    instance position; ``unit_scale`` is the scale at which that standing player is 2 world units tall,
    so a critter of radius r is drawn ``2 r`` tall at ``r * unit_scale``.
    """

    player: Any
    animations: PlayerAnimations
    name: str = ""
    offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    unit_scale: float = 1.0
    reach: float = 1.0  # the furthest a drawn vertex gets from the position, per unit radius (any frame, bounded)

    def __post_init__(self) -> None:
        self.offset, self.unit_scale, self.reach = self._fit()

    def parts(self) -> dict[str, Any]:
        """The present part models by name (lower, upper, head, weapon when held), in drawing order."""
        parts: dict[str, Any] = self.player.parts
        return parts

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
        upper.md3's numbering (clipped to the models' frames). The tags are lerped and chained by
        :func:`popecs.md3.player.pose_players`; the head and the weapon show their frame 0.
        """
        from popecs.md3.player import pose_players

        origin, matrix = base_placement(positions, yaws, scales, self.offset if offset is None else offset)
        n = len(origin)
        player = self.player

        def pairs(frames: tuple[np.ndarray, np.ndarray, np.ndarray], count: int) -> np.ndarray:
            a = np.broadcast_to(np.asarray(frames[0], np.int64), (n,))
            b = np.broadcast_to(np.asarray(frames[1], np.int64), (n,))
            return np.clip(np.column_stack([a, b]), 0, max(count - 1, 0))

        lp, tp = pairs(legs, player.lower.num_frames), pairs(torso, player.upper.num_frames)
        lb = np.broadcast_to(np.asarray(legs[2], np.float64), (n,))
        tb = np.broadcast_to(np.asarray(torso[2], np.float64), (n,))
        pose = pose_players(player, lp, lb, tp, tb, origin, np.transpose(matrix, (0, 2, 1)))
        still = (np.zeros(n, np.int32), np.zeros(n, np.int32), np.zeros(n, np.float32))
        frames = {"lower": (lp[:, 0], lp[:, 1], lb), "upper": (tp[:, 0], tp[:, 1], tb)}
        return {name: PartPlacement(t.origins, np.transpose(t.axes, (0, 2, 1)), *frames.get(name, still))
                for name, t in pose.parts().items()}
