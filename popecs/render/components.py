"""The ECS side of drawing: the Sprite component and the per-body columns the render system streams.

A Sprite says how a critter looks (Pop's cSprite family). Its numbers are
mirrored into columns (kind, colour, size, polygon sides, MD2 model and
animation state) so drawing reads whole columns, never per-entity Python.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from popecs.ecs.columns import ColumnSpec
from popecs.ecs.components import component

if TYPE_CHECKING:
    from popecs.ecs.world import World

SPRITE_KINDS = ("none", "circle", "polygon", "texture", "md2", "composite", "image", "bubble", "md3")
KIND_CODES = {name: code for code, name in enumerate(SPRITE_KINDS)}

SPRITE_COLUMNS: dict[str, ColumnSpec] = {
    "sprite_kind": ColumnSpec(np.int8, (), 0),
    "color": ColumnSpec(np.float32, (4,), 1.0),
    "sprite_scale": ColumnSpec(np.float32, (), 1.0),
    "sprite_sides": ColumnSpec(np.int16, (), 0),
    "sprite_layer": ColumnSpec(np.int16, (), 0),      # texture layer or MD2 model index
    "anim_state": ColumnSpec(np.int16, (), 0),        # index into the model's AnimationSet
    "anim_time": ColumnSpec(np.float64, (), 0.0),     # seconds in the current state
    "sprite_rotate": ColumnSpec(np.int8, (), -1),     # 1: faces its heading, 0: never turns, -1: its kind's way
}


@component
@dataclass
class Sprite:
    """How a critter looks: a shaded circle, a polygon, a textured quad, an animated MD2 model or MD3 player, a
    composite of parts (``parts``: :class:`popecs.render.sprite_book.Part` s), a flipbook image from a sprite sheet
    (``image``, ``frame`` size in pixels, ``frames``, ``fps``, ``first_frame``) or a bubble (a ring of
    ``width`` times the radius).

    ``rotate`` True turns it with the body's heading, False never; None is its kind's way (polygons
    and composites turn, the rest do not).
    """

    kind: str = "circle"
    color: tuple[float, ...] = (1.0, 1.0, 1.0, 1.0)
    sides: int = 0
    image: str = ""
    model: str = ""
    skin: str = ""
    scale: float = 1.0
    offset: tuple[float, float] = (0.0, 0.0)
    animation: str = "stand"
    extra: dict[str, Any] = field(default_factory=dict)
    parts: tuple[Any, ...] = ()
    frame: tuple[int, int] = (0, 0)
    frames: int = 0
    fps: float = 8.0
    first_frame: int = 0
    width: float = 0.15
    rotate: bool | None = None

    def __post_init__(self) -> None:
        if self.kind not in KIND_CODES:
            raise ValueError(f"Sprite.kind must be one of {', '.join(SPRITE_KINDS)}, got {self.kind!r}")
        color = tuple(float(c) for c in self.color)
        if len(color) == 3:
            color = (*color, 1.0)
        if len(color) != 4 or not all(0.0 <= c <= 1.0 for c in color):
            raise ValueError(f"Sprite.color must be 3 or 4 numbers in [0, 1], got {self.color!r}")
        self.color = color
        if any(isinstance(p, dict) for p in self.parts):  # loaded from a save: the Parts as plain dicts
            from popecs.render.sprite_book import Part

            def part(data: dict[str, Any]) -> Part:
                fields: dict[str, Any] = {k: tuple(v) if isinstance(v, list) else v for k, v in data.items()}
                return Part(**fields)

            self.parts = tuple(part(p) if isinstance(p, dict) else p for p in self.parts)


def add_sprite_columns(world: World) -> None:
    """Give ``world`` the sprite columns (idempotent)."""
    for name, spec in SPRITE_COLUMNS.items():
        world.add_column(name, spec)


def sprite_row_values(sprite: Sprite, layer: int = 0) -> dict[str, Any]:
    """The column values a body with ``sprite`` starts with (``layer``: texture layer, model index or book entry)."""
    return {
        "sprite_kind": KIND_CODES[sprite.kind],
        "color": sprite.color,
        "sprite_scale": sprite.scale,
        "sprite_sides": sprite.sides,
        "sprite_layer": layer,
        "anim_state": 0,
        "anim_time": 0.0,
        "sprite_rotate": -1 if sprite.rotate is None else int(bool(sprite.rotate)),
    }
