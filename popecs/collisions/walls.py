"""Static axis-aligned box walls (Pop's cCritterWall) that reflect bodies, with swept tests.

A wall is a box ``[xmin, xmax] x [ymin, ymax]``. A body meets it as its
bounding square (the disc's box, as the issue allows): the wall grown by the
body's radius is tested against the body's path this step, the segment from
``prev_pos`` (stored by the integrate system) to ``pos``. So however fast a
body moves and however thin the wall, it cannot pass through (no
tunnelling). On a hit the body is put back on the outside of the face it
crossed, the overshoot mirrored and scaled by the restitution; the normal
velocity is reversed and scaled, the tangential part kept. The restitution
is ``wall.bounciness * body.bounciness`` (the same product rule as
body-body contacts). A body whose path ends in a second wall is resolved
again, up to ``MAX_PASSES`` times a step.

A body that starts the step already inside a grown wall (spawned there, or
pushed in) is moved out through the nearest face. A body whose step is
longer than half the border on an axis is taken to have wrapped, and is
tested where it is now rather than along the wrap. Fixed bodies, sensors
(non-solid bodies) and bodies whose layers do not match the wall's are left
alone: a wall has ``layer`` and ``mask`` bits like a body.

Every hit is recorded (:attr:`Walls.last_hits`: body rows, wall indices,
normals from body to wall, depths), so the collision system can fire
rule-handler events for walls as it does for bodies (``on(Ball, Wall, fn)``).
"""
from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from popecs.collisions.response import Planes
from popecs.ecs import validate as v

#: how many times one body may be resolved against walls in one step (corners, wall pairs)
MAX_PASSES = 3


@dataclass(frozen=True)
class Wall:
    """One static box wall; bounciness in [0, 1], layer/mask as for bodies."""

    xmin: float
    ymin: float
    xmax: float
    ymax: float
    bounciness: float = 1.0
    layer: int = 1
    mask: int = 0xFFFFFFFF
    name: str = ""

    def __post_init__(self) -> None:
        label = f"Wall {self.name!r}" if self.name else "Wall"
        for field in ("xmin", "ymin", "xmax", "ymax"):
            v.finite_scalar(f"{label}.{field}", getattr(self, field))
        if not (self.xmax > self.xmin and self.ymax > self.ymin):
            raise v.ComponentValueError(
                f"{label} needs xmax > xmin and ymax > ymin, "
                f"got x {self.xmin}..{self.xmax}, y {self.ymin}..{self.ymax}")
        v.unit_interval(f"{label}.bounciness", self.bounciness)
        v.bits(f"{label}.layer", self.layer)
        v.bits(f"{label}.mask", self.mask)

    @classmethod
    def segment(cls, start: tuple[float, float], end: tuple[float, float], thickness: float = 0.1,
                **kwargs: Any) -> Wall:
        """A wall along the horizontal or vertical segment ``start``-``end``, ``thickness`` across (Pop's way)."""
        (x0, y0), (x1, y1) = start, end
        half = 0.5 * v.positive("Wall thickness", thickness)
        if y0 == y1:
            return cls(min(x0, x1), y0 - half, max(x0, x1), y0 + half, **kwargs)
        if x0 == x1:
            return cls(x0 - half, min(y0, y1), x0 + half, max(y0, y1), **kwargs)
        raise v.ComponentValueError(
            f"Wall.segment needs a horizontal or vertical segment, got {start} to {end} (walls are axis-aligned)")


@dataclass(frozen=True)
class WallHits:
    """(body row, wall) hits of one step: ``normal`` from the body to the wall, ``depth`` how far it went in."""

    row: np.ndarray
    wall: np.ndarray
    normal: np.ndarray
    depth: np.ndarray

    @classmethod
    def empty(cls) -> WallHits:
        """No hits."""
        return cls(np.empty(0, np.intp), np.empty(0, np.intp), np.empty((0, 2)), np.empty(0))

    def __len__(self) -> int:
        return len(self.row)


class Walls:
    """The world's static walls, kept as columns (one row per wall) for the vectorised test."""

    def __init__(self) -> None:
        self._walls: list[Wall] = []
        self._box = np.empty((0, 4))
        self._bounce = np.empty(0)
        self._layer = np.empty(0, dtype=np.uint32)
        self._mask = np.empty(0, dtype=np.uint32)
        self.last_hits = WallHits.empty()

    def __len__(self) -> int:
        return len(self._walls)

    def __iter__(self) -> Iterator[Wall]:
        return iter(self._walls)

    def add(self, wall: Wall) -> int:
        """Add a wall; returns its index."""
        if not isinstance(wall, Wall):
            raise TypeError(f"Walls.add needs a Wall, got {type(wall).__name__}")
        self._walls.append(wall)
        self._rebuild()
        return len(self._walls) - 1

    def add_box(self, xmin: float, ymin: float, xmax: float, ymax: float, **kwargs: Any) -> int:
        """Add ``Wall(xmin, ymin, xmax, ymax, **kwargs)``; returns its index."""
        return self.add(Wall(xmin, ymin, xmax, ymax, **kwargs))

    def clear(self) -> None:
        """Remove every wall."""
        self._walls.clear()
        self._rebuild()

    def replace(self, walls: list[Wall]) -> None:
        """Make ``walls`` the world's walls, in one rebuild (a game whose walls move: Dambuilder's dam).

        Wall indices are the list's order; hits and touching pairs kept from
        before name the old indices, so call it between steps or before the
        collision system runs.
        """
        if not all(isinstance(w, Wall) for w in walls):
            raise TypeError("Walls.replace needs a list of Wall")
        self._walls = list(walls)
        self._rebuild()

    def _rebuild(self) -> None:
        w = self._walls
        self._box = np.array([[x.xmin, x.ymin, x.xmax, x.ymax] for x in w], dtype=np.float64).reshape(-1, 4)
        self._bounce = np.array([x.bounciness for x in w], dtype=np.float64)
        self._layer = np.array([x.layer for x in w], dtype=np.uint32)
        self._mask = np.array([x.mask for x in w], dtype=np.uint32)

    # -- the test ---------------------------------------------------------------
    def apply(self, pos: np.ndarray, prev_pos: np.ndarray, vel: np.ndarray, radius: np.ndarray,
              bounciness: np.ndarray, active: np.ndarray, layer: np.ndarray, mask: np.ndarray,
              wrap_span: tuple[float, float] = (np.inf, np.inf)) -> int:
        """Reflect every ``active`` body whose path this step meets a wall; ``pos`` and ``vel`` change in place.

        ``active`` marks the rows walls act on (solid, not fixed).
        ``wrap_span`` is half the border (width, height): a longer step on an
        axis counts as a wrap. Returns the number of (body, wall) hits.
        """
        self.last_hits = WallHits.empty()
        if not self._walls or len(pos) == 0:
            return 0
        start = prev_pos.copy()
        wrapped = np.abs(pos - start) > np.asarray(wrap_span)
        if wrapped.any():
            start = np.where(wrapped.any(axis=1)[:, None], pos, start)
        rows = np.flatnonzero(active)
        found: list[WallHits] = []
        for _ in range(MAX_PASSES):
            if len(rows) == 0:
                break
            body, wall = self._candidates(rows, start, pos, radius, layer, mask)
            if len(body) == 0:
                break
            hit = self._resolve(body, wall, start, pos, vel, radius, bounciness)
            if len(hit) == 0:
                break
            found.append(hit)
            rows = np.unique(hit.row)
        if found:
            self.last_hits = WallHits(*(np.concatenate([getattr(h, f) for h in found])
                                        for f in ("row", "wall", "normal", "depth")))
        return len(self.last_hits)

    def planes(self, rows: np.ndarray, pos: np.ndarray, radius: np.ndarray, active: np.ndarray, layer: np.ndarray,
               mask: np.ndarray) -> tuple[Planes, np.ndarray]:
        """The walls as constraints for the contact solver, for the ``active`` ones of ``rows``; and their wall indices.

        One plane per (body, wall) whose bounding boxes come within the
        body's radius of each other (layers matching): the wall face the body
        is outside of (or, from inside, the nearest), normal from the body
        into the wall, depth its overlap now (negative: the gap). A body
        beyond a corner on both axes gets no plane from that wall.
        """
        if not self._walls or len(rows) == 0:
            return Planes.empty(), np.empty(0, dtype=np.intp)
        rows = rows[active[rows]]
        r = radius[rows][:, None]
        p = np.take(pos, rows, axis=0).reshape(-1, 2)
        box = self._box
        lo, hi = p - 2 * r, p + 2 * r  # the body's box grown by its radius: the reach of one step's pushes
        meet = (lo[:, 0:1] < box[None, :, 2]) & (hi[:, 0:1] > box[None, :, 0])
        meet &= (lo[:, 1:2] < box[None, :, 3]) & (hi[:, 1:2] > box[None, :, 1])
        b, w = np.nonzero(meet)
        body = rows[b]
        ok = ((layer[body] & self._mask[w]) != 0) & ((self._layer[w] & mask[body]) != 0)
        body, w = body[ok], w[ok]
        gap, normal, across = self._faces(body, w, pos, radius)
        keep = across <= 0  # within the face's span on the other axis
        body, w = body[keep], w[keep]
        return Planes(body, normal[keep], -gap[keep], self._bounce[w]), w

    def record(self, rows: np.ndarray, walls: np.ndarray, normal: np.ndarray, depth: np.ndarray) -> None:
        """Add the contact solver's hits (body rows, wall indices, normals into the wall, depths) to :attr:`last_hits`.

        They come after the swept test's hits; a body that both hit a wall and
        was held off it by the solver is in both (the first counts for events).
        """
        hits = WallHits(rows, walls, normal.reshape(-1, 2), depth)
        if len(hits) == 0:
            return
        last = self.last_hits
        self.last_hits = WallHits(*(np.concatenate([getattr(last, f), getattr(hits, f)])
                                    for f in ("row", "wall", "normal", "depth")))

    def gaps(self, rows: np.ndarray, walls: np.ndarray, pos: np.ndarray,
             radius: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """How far each body's box is from its wall (negative: inside), and the normal from body to wall.

        For the pairs (``rows[k]``, ``walls[k]``); the collision system keeps
        a wall contact touching while this gap is under its skin.
        """
        gap, normal, _ = self._faces(rows, walls, pos, radius)
        return gap, normal

    def _faces(self, rows: np.ndarray, walls: np.ndarray, pos: np.ndarray,
               radius: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(gap, normal, across) of each body's box to its wall's: on the axis it is farthest out, and on the other."""
        r = radius[rows][:, None]
        lo = self._box[walls, 0:2] - r
        hi = self._box[walls, 2:4] + r
        p = np.take(pos, rows, axis=0).reshape(-1, 2)
        below, above = lo - p, p - hi            # > 0: outside past the low / high face on that axis
        out = np.maximum(below, above)
        axis = (out[:, 1] > out[:, 0]).astype(np.intp)
        k = np.arange(len(rows))
        gap = out[k, axis]
        normal = np.zeros((len(rows), 2))
        normal[k, axis] = np.where(below[k, axis] >= above[k, axis], 1.0, -1.0)
        return gap, normal, out[k, 1 - axis]

    def _candidates(self, rows: np.ndarray, start: np.ndarray, pos: np.ndarray, radius: np.ndarray,
                    layer: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(body row, wall index) pairs whose swept bounding box meets the wall and whose layers match."""
        p0, p1, r = np.take(start, rows, axis=0), np.take(pos, rows, axis=0), radius[rows][:, None]
        lo = np.minimum(p0, p1) - r
        hi = np.maximum(p0, p1) + r
        box = self._box
        meet = (lo[:, 0:1] < box[None, :, 2]) & (hi[:, 0:1] > box[None, :, 0])
        meet &= (lo[:, 1:2] < box[None, :, 3]) & (hi[:, 1:2] > box[None, :, 1])
        b, w = np.nonzero(meet)
        if len(b) == 0:
            return b, w
        body = rows[b]
        ok = ((layer[body] & self._mask[w]) != 0) & ((self._layer[w] & mask[body]) != 0)
        return body[ok], w[ok]

    def _resolve(self, body: np.ndarray, wall: np.ndarray, start: np.ndarray, pos: np.ndarray, vel: np.ndarray,
                 radius: np.ndarray, bounciness: np.ndarray) -> WallHits:
        """Resolve the earliest wall each candidate body meets; returns the hits (the rows that were moved)."""
        r = radius[body][:, None]
        box_lo = self._box[wall, 0:2] - r
        box_hi = self._box[wall, 2:4] + r
        p0, p1 = np.take(start, body, axis=0), np.take(pos, body, axis=0)
        d = p1 - p0
        # slab test of the segment p0 -> p1 against the grown box, per axis
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (box_lo - p0) / d
            t2 = (box_hi - p0) / d
        still = d == 0
        inside_axis = (p0 > box_lo) & (p0 < box_hi)
        t_near = np.where(still, np.where(inside_axis, -np.inf, np.inf), np.minimum(t1, t2))
        t_far = np.where(still, np.where(inside_axis, np.inf, -np.inf), np.maximum(t1, t2))
        axis = (t_near[:, 1] > t_near[:, 0]).astype(np.intp)  # the axis entered last is the face crossed
        t_enter = t_near.max(axis=1)
        t_exit = t_far.min(axis=1)
        started_inside = inside_axis.all(axis=1)
        swept = ~started_inside & (t_enter <= t_exit) & (t_enter >= 0) & (t_enter < 1)
        ended_inside = ((p1 > box_lo) & (p1 < box_hi)).all(axis=1)
        pushed = started_inside & ended_inside

        # one wall per body: the earliest swept hit, else the shallowest overlap
        depth_lo, depth_hi = p1 - box_lo, box_hi - p1
        pen = np.minimum(depth_lo, depth_hi)
        out_axis = (pen[:, 1] < pen[:, 0]).astype(np.intp)
        score = np.where(swept, t_enter, np.where(pushed, 2.0 + pen.min(axis=1), np.inf))
        use = np.isfinite(score)
        if not use.any():
            return WallHits.empty()
        idx = np.flatnonzero(use)
        idx = idx[np.lexsort((score[idx], body[idx]))]
        first = np.ones(len(idx), dtype=bool)
        first[1:] = body[idx][1:] != body[idx][:-1]
        idx = idx[first]

        rows, w = body[idx], wall[idx]
        is_swept = swept[idx]
        ax = np.where(is_swept, axis[idx], out_axis[idx])
        k = np.arange(len(idx))
        # which face: for a swept hit, the one the path runs into; for an overlap, the nearer one
        toward_hi = np.where(is_swept, d[idx, ax] < 0, depth_hi[idx, ax] < depth_lo[idx, ax])
        face = np.where(toward_hi, box_hi[idx, ax], box_lo[idx, ax])
        e = self._bounce[w] * bounciness[rows]
        coord = pos[rows, ax]
        over = coord - face
        depth = np.where(is_swept, np.abs(over), pen[idx, ax])
        normal = np.zeros((len(idx), 2))
        normal[k, ax] = np.where(toward_hi, -1.0, 1.0)  # from the body (outside the face) into the wall
        new = np.where(is_swept, face - e * over, face)
        # stay on the outside of the face whatever the rounding
        new = np.where(toward_hi, np.maximum(new, face), np.minimum(new, face))
        # the path continues from the contact point next pass
        contact = p0[idx] + d[idx] * np.where(is_swept, t_enter[idx], 1.0)[:, None]
        contact[k, ax] = face
        pos[rows, ax] = new
        speed = vel[rows, ax]
        into = np.where(toward_hi, speed < 0, speed > 0)
        vel[rows, ax] = np.where(into, -speed * e, speed)
        start[rows] = contact
        return WallHits(rows, w, normal, depth)
