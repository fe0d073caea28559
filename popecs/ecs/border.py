"""The world's border box and shape (Pop's worldShape): what a World is bounded by.

The edge strategies that keep bodies inside it are physics
(:mod:`popecs.physics.border`).
"""
from __future__ import annotations

import enum
from dataclasses import dataclass

from popecs.ecs import validate as v


class WorldShape(enum.IntEnum):
    """Pop's world shapes: how the viewer follows the player."""

    RECT = 0
    XSCROLLER = 1
    YSCROLLER = 2

    @classmethod
    def parse(cls, value: str | int | WorldShape) -> WorldShape:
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
    def sized(cls, width: float, height: float, origin: tuple[float, float] = (0.0, 0.0)) -> Border:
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
