"""The world border and Pop's edge strategies, applied to whole columns at once.

Edge strategies (per body, per axis, against the border shrunk by the
body's radius): ``bounce`` reflects, keeping ``bounciness`` of the normal
speed; ``wrap`` moves the centre to the other side; ``clamp`` stops at the
edge; ``die`` stops at the edge and asks for the body's deletion. After
:func:`apply_edges` no centre lies outside the border, whatever the speed.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from popecs.ecs import validate as v

BOUNCE, WRAP, CLAMP, DIE = (v.EDGE_CODES[n] for n in ("bounce", "wrap", "clamp", "die"))


class WorldShape(enum.IntEnum):
    """Pop's world shapes: how the viewer follows the player."""

    RECT = 0
    XSCROLLER = 1
    YSCROLLER = 2

    @classmethod
    def parse(cls, value: "str | int | WorldShape") -> "WorldShape":
        """A shape from its name ('rect', 'xscroller', 'yscroller') or number."""
        if isinstance(value, str):
            key = value.upper().replace("-", "").replace("_", "")
            if key in cls.__members__:
                return cls[key]
        elif isinstance(value, int) and value in (0, 1, 2):
            return cls(value)
        raise v.ComponentValueError(f"world shape must be one of rect, xscroller, yscroller; got {value!r}")


@dataclass(frozen=True)
class Border:
    """The world's bounding box (Pop's default 14.4 x 9.6 centred on the origin)."""

    xmin: float = -7.2
    ymin: float = -4.8
    xmax: float = 7.2
    ymax: float = 4.8

    def __post_init__(self) -> None:
        for name in ("xmin", "ymin", "xmax", "ymax"):
            v.finite_scalar(f"Border.{name}", getattr(self, name))
        if not (self.xmax > self.xmin and self.ymax > self.ymin):
            raise v.ComponentValueError(
                f"Border needs xmax > xmin and ymax > ymin, got x {self.xmin}..{self.xmax}, y {self.ymin}..{self.ymax}")

    @classmethod
    def sized(cls, width: float, height: float, origin: tuple[float, float] = (0.0, 0.0)) -> "Border":
        """A border ``width`` x ``height`` whose lower-left corner is ``origin``."""
        w, h = v.positive("border width", width), v.positive("border height", height)
        return cls(origin[0], origin[1], origin[0] + w, origin[1] + h)

    @property
    def width(self) -> float:
        """xmax - xmin."""
        return self.xmax - self.xmin

    @property
    def height(self) -> float:
        """ymax - ymin."""
        return self.ymax - self.ymin

    @property
    def center(self) -> tuple[float, float]:
        """The middle of the box."""
        return (0.5 * (self.xmin + self.xmax), 0.5 * (self.ymin + self.ymax))


def _edge_axis(pos: np.ndarray, vel: np.ndarray, radius: np.ndarray, bounciness: np.ndarray,
               codes: np.ndarray, lo_edge: float, hi_edge: float) -> np.ndarray | None:
    """Apply the strategies on one axis in place; returns the rows that hit a ``die`` edge (or None)."""
    dead = None
    first = int(codes[0]) if len(codes) else BOUNCE
    uniform = bool((codes == first).all())
    groups = [(first, slice(None))] if uniform else [(c, np.flatnonzero(codes == c)) for c in (BOUNCE, WRAP, CLAMP, DIE)]
    for code, rows in groups:
        if not uniform and len(rows) == 0:
            continue
        p, vel_r = pos[rows], vel[rows]
        if code == WRAP:
            width = hi_edge - lo_edge
            out = (p < lo_edge) | (p >= hi_edge)
            if out.any():
                p = np.where(out, lo_edge + np.mod(p - lo_edge, width), p)
                p = np.minimum(p, np.nextafter(hi_edge, lo_edge))
                pos[rows] = p
            continue
        r = radius[rows]
        lo = lo_edge + r
        hi = hi_edge - r
        too_big = lo > hi
        if too_big.any():
            mid = 0.5 * (lo_edge + hi_edge)
            lo = np.where(too_big, mid, lo)
            hi = np.where(too_big, mid, hi)
        below, above = p < lo, p > hi
        hit = below | above
        if not hit.any():
            continue
        if code == BOUNCE:
            b = bounciness[rows]
            p = np.where(below, 2 * lo - p, np.where(above, 2 * hi - p, p))
            vel_r = np.where(below, np.abs(vel_r) * b, np.where(above, -np.abs(vel_r) * b, vel_r))
        else:  # CLAMP, DIE: stop at the edge, no outward speed
            vel_r = np.where(below, np.maximum(vel_r, 0.0), np.where(above, np.minimum(vel_r, 0.0), vel_r))
            if code == DIE:
                idx = np.flatnonzero(hit)
                dead = idx if uniform else rows[idx]
        pos[rows] = np.clip(p, lo, hi)
        vel[rows] = vel_r
    return dead


def apply_edges(border: Border, pos: np.ndarray, vel: np.ndarray, radius: np.ndarray,
                bounciness: np.ndarray, edge_x: np.ndarray, edge_y: np.ndarray) -> np.ndarray:
    """Keep every body inside ``border`` by its edge strategies; returns the rows that hit a ``die`` edge."""
    dead_x = _edge_axis(pos[:, 0], vel[:, 0], radius, bounciness, edge_x, border.xmin, border.xmax)
    dead_y = _edge_axis(pos[:, 1], vel[:, 1], radius, bounciness, edge_y, border.ymin, border.ymax)
    parts = [d for d in (dead_x, dead_y) if d is not None]
    if not parts:
        return np.empty(0, dtype=np.intp)
    return np.unique(np.concatenate(parts))
