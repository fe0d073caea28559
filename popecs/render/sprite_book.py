"""The sprite book: what composite, image and bubble sprites look like, one entry per distinct look.

A body's columns say only *which* entry it shows (``sprite_kind`` and
``sprite_layer``); the entries themselves live here, built once (by the
configuration's prefabs, or by hand) and read by the renderer:

- a :class:`Composite` is a list of :class:`Part` s (circles, rings, regular
  polygons, lines) with offsets, sizes and angles in units of the body's
  drawn radius. The parts turn with the body's heading, so a ship can show
  its nose and its gun. :meth:`SpriteBook.part_table` lays the parts of every
  composite end to end in flat arrays, so a frame's composites are expanded
  into one instanced draw with a few numpy gathers (no per-entity Python);
- a :class:`Flipbook` is a sprite sheet (a texture atlas): a picture cut into
  equal frames, left to right then top to bottom, played at ``fps`` from a
  body's age (:meth:`Flipbook.frame_at`);
- a bubble entry is a ring's width relative to the radius (a hollow circle).

:func:`kind_turns` and :func:`drawn_headings` are the ``rotate`` flag: which
rows turn with their heading, and at what angle they are drawn between two
steps.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from popecs.render.components import KIND_CODES

#: part shapes, in the code order the part shader knows (sprite_parts.frag.glsl)
PART_SHAPES = ("circle", "ring", "polygon", "line")
PART_CODES = {name: code for code, name in enumerate(PART_SHAPES)}

#: kinds that face their heading unless ``rotate = false`` (polygons always did; composites show a nose)
TURNING_KINDS = ("polygon", "composite")


@dataclass(frozen=True)
class Part:
    """One part of a composite sprite, in units of the body's drawn radius (radius times sprite scale).

    ``offset`` is where the part's centre sits when the heading is 0 (+x is forward); ``scale`` its
    radius (circle, ring, polygon: the circumradius; line: unused); ``angle`` its own turn
    (radians, a polygon's first vertex points along it); ``sides`` a polygon's sides; ``width`` a
    ring's or a line's thickness; a line runs from ``start`` to ``end`` (``offset`` is then ignored).
    ``color`` None draws the part in the body's own colour.
    """

    shape: str = "circle"
    offset: tuple[float, float] = (0.0, 0.0)
    scale: float = 1.0
    angle: float = 0.0
    sides: int = 3
    width: float = 0.2
    start: tuple[float, float] = (0.0, 0.0)
    end: tuple[float, float] = (1.0, 0.0)
    color: tuple[float, float, float, float] | None = None

    def __post_init__(self) -> None:
        if self.shape not in PART_CODES:
            raise ValueError(f"Part.shape must be one of {', '.join(PART_SHAPES)}, got {self.shape!r}")
        if self.shape == "polygon" and self.sides < 3:
            raise ValueError(f"a polygon part needs at least 3 sides, got {self.sides}")
        if not (self.scale > 0 and math.isfinite(self.scale)):
            raise ValueError(f"Part.scale must be a finite number > 0, got {self.scale!r}")
        if not (self.width > 0 and math.isfinite(self.width)):
            raise ValueError(f"Part.width must be a finite number > 0, got {self.width!r}")
        if self.shape == "line" and self.start == self.end:
            raise ValueError(f"a line part needs start != end, got {self.start!r} twice")
        if self.color is not None:
            color = tuple(float(c) for c in self.color)
            color = (*color, 1.0) if len(color) == 3 else color
            if len(color) != 4 or not all(0.0 <= c <= 1.0 for c in color):
                raise ValueError(f"Part.color must be 3 or 4 numbers in [0, 1], got {self.color!r}")
            object.__setattr__(self, "color", color)

    def placement(self) -> tuple[float, float, float, float, float]:
        """(centre x, centre y, half length, half width, angle) of the part's quad, in radius units."""
        if self.shape == "line":
            (x0, y0), (x1, y1) = self.start, self.end
            half = 0.5 * math.hypot(x1 - x0, y1 - y0)
            return 0.5 * (x0 + x1), 0.5 * (y0 + y1), half + 0.5 * self.width, 0.5 * self.width, \
                math.atan2(y1 - y0, x1 - x0)
        return self.offset[0], self.offset[1], self.scale, self.scale, self.angle

    def reach(self) -> float:
        """The furthest the part reaches from the body's centre, in radius units (at any heading)."""
        x, y, hx, hy, _ = self.placement()
        return math.hypot(x, y) + (math.hypot(hx, hy) if self.shape == "line" else hx)  # a bar's corner, or r


@dataclass(frozen=True)
class Composite:
    """A sprite made of parts, drawn in the listed order (later parts on top)."""

    parts: tuple[Part, ...]

    def __post_init__(self) -> None:
        if not self.parts:
            raise ValueError("a composite sprite needs at least one part")
        object.__setattr__(self, "parts", tuple(self.parts))

    def reach(self) -> float:
        """The furthest any part reaches from the body's centre, in radius units."""
        return max(p.reach() for p in self.parts)


@dataclass(frozen=True)
class Flipbook:
    """A sprite sheet: ``path`` cut into ``frame`` (width, height) pixel cells, played at ``fps``.

    Cells count left to right, then top to bottom; the animation shows ``frames`` cells from
    ``first`` (0: every cell from ``first`` on) and loops. ``frame = (0, 0)`` is the whole
    picture as one cell.
    """

    path: str
    frame: tuple[int, int] = (0, 0)
    frames: int = 0
    fps: float = 8.0
    first: int = 0

    def grid(self, image_size: tuple[int, int]) -> tuple[int, int, int, int]:
        """(columns, rows, cell width, cell height) of the sheet for a picture of ``image_size``.

        ValueError when the frame size does not divide the picture or the frames do not fit.
        """
        width, height = image_size
        fw, fh = self.frame if self.frame != (0, 0) else (width, height)
        if fw <= 0 or fh <= 0:
            raise ValueError(f"frame size must be two whole numbers > 0, got {list(self.frame)}")
        if width % fw or height % fh:
            raise ValueError(f"frame size {fw}x{fh} does not divide the {width}x{height} picture {self.path} "
                             f"(expected a size whose width divides {width} and height divides {height})")
        cols, rows = width // fw, height // fh
        cells = cols * rows
        if not 0 <= self.first < cells:
            raise ValueError(f"first frame {self.first} is outside the sheet's {cells} cells ({cols}x{rows})")
        if self.frames < 0 or self.first + self.frames > cells:
            raise ValueError(f"{self.frames} frames from frame {self.first} do not fit in the sheet's {cells} cells "
                             f"({cols}x{rows} of {fw}x{fh} in {self.path})")
        if not (self.fps > 0 and math.isfinite(self.fps)):
            raise ValueError(f"fps must be a finite number > 0, got {self.fps!r}")
        return cols, rows, fw, fh

    def count(self, cells: int) -> int:
        """How many frames the loop shows, on a sheet of ``cells`` cells."""
        return self.frames or cells - self.first

    def frame_at(self, seconds: np.ndarray, cells: int) -> np.ndarray:
        """The cell each body shows ``seconds`` after its animation started (its age): whole columns at once."""
        n = self.count(cells)
        ticks = np.floor(np.maximum(np.asarray(seconds, dtype=np.float64), 0.0) * self.fps).astype(np.int64)
        return self.first + ticks % n


@dataclass
class PartTable:
    """Every composite's parts laid end to end: composite ``c`` owns rows ``start[c]:start[c] + count[c]``.

    Positions, sizes and widths are in radius units; ``tint`` is 1 where the part takes the body's colour.
    """

    start: np.ndarray
    count: np.ndarray
    center: np.ndarray   # (P, 2)
    half: np.ndarray     # (P, 2)
    angle: np.ndarray
    shape: np.ndarray
    width: np.ndarray
    sides: np.ndarray
    color: np.ndarray    # (P, 4)
    tint: np.ndarray     # (P,) bool
    bound: np.ndarray    # (P,) the radius of the circle around the part's own centre that holds it


@dataclass
class SpriteBook:
    """The composite, flipbook and bubble entries a world's sprites index (their ``sprite_layer``).

    :meth:`add` returns the layer of a look, reusing the entry when the same look was added before.
    """

    composites: list[Composite] = field(default_factory=list)
    flipbooks: list[Flipbook] = field(default_factory=list)
    bubbles: list[float] = field(default_factory=list)  # ring width relative to the radius
    _table: PartTable | None = field(default=None, repr=False)

    def add(self, entry: Composite | Flipbook | float) -> int:
        """The layer of ``entry`` in its list (a Composite, a Flipbook, or a bubble's ring width)."""
        if isinstance(entry, Composite):
            return self._index(self.composites, entry)
        if isinstance(entry, Flipbook):
            return self._index(self.flipbooks, entry)
        width = float(entry)
        if not (0 < width <= 1):
            raise ValueError(f"a bubble's ring width is a fraction of its radius in (0, 1], got {entry!r}")
        return self._index(self.bubbles, width)

    def _index(self, items: list[Any], entry: Any) -> int:
        if entry not in items:
            items.append(entry)
            self._table = None
        return items.index(entry)

    def add_sprite(self, sprite: Any) -> int:
        """The layer a :class:`~popecs.render.components.Sprite` of kind composite, image, texture or bubble shows
        (0 for the other kinds)."""
        if sprite.kind == "composite":
            return self.add(Composite(tuple(sprite.parts)))
        if sprite.kind in ("image", "texture"):  # a texture is a picture of one cell
            return self.add(Flipbook(sprite.image, tuple(sprite.frame), sprite.frames, sprite.fps, sprite.first_frame))
        if sprite.kind == "bubble":
            return self.add(sprite.width)
        return 0

    def part_table(self) -> PartTable:
        """The flat part arrays of every composite (rebuilt only when a composite was added)."""
        if self._table is None:
            parts = [p for c in self.composites for p in c.parts]
            count = np.array([len(c.parts) for c in self.composites] or [0], dtype=np.intp)
            start = np.concatenate([[0], np.cumsum(count)[:-1]]).astype(np.intp)
            place = np.array([p.placement() for p in parts], dtype=np.float64).reshape(-1, 5)
            self._table = PartTable(
                start=start, count=count, center=place[:, 0:2], half=place[:, 2:4], angle=place[:, 4],
                shape=np.array([PART_CODES[p.shape] for p in parts], dtype=np.float32),
                width=np.array([p.width for p in parts], dtype=np.float64),
                sides=np.array([p.sides for p in parts], dtype=np.float32),
                color=np.array([p.color or (1.0, 1.0, 1.0, 1.0) for p in parts], dtype=np.float32).reshape(-1, 4),
                tint=np.array([p.color is None for p in parts], dtype=bool),
                bound=np.where(np.array([p.shape == "line" for p in parts], dtype=bool),
                               np.hypot(place[:, 2], place[:, 3]), place[:, 2]))
        return self._table

    def composite_reach(self) -> np.ndarray:
        """Each composite's reach in radius units (at least 1), indexed by layer."""
        return np.array([max(c.reach(), 1.0) for c in self.composites] or [1.0])


#: by kind code: 1 where the kind turns with its heading by default
_TURNS_BY_KIND = np.array([name in TURNING_KINDS for name in KIND_CODES], dtype=np.int8)


def kind_turns(kind: np.ndarray, rotate: np.ndarray) -> np.ndarray:
    """1 where a row turns with its heading, else 0: its ``rotate`` flag (0/1), or its kind's default (-1)."""
    default = _TURNS_BY_KIND[kind]
    out: np.ndarray = np.where(rotate < 0, default, rotate)
    return out


def drawn_headings(heading: np.ndarray, prev_heading: np.ndarray, alpha: float) -> np.ndarray:
    """Headings blended between the last two steps the short way round (as positions are interpolated)."""
    if alpha >= 1.0:
        return np.asarray(heading, dtype=np.float64).copy()
    turn = np.remainder(heading - prev_heading + math.pi, 2 * math.pi) - math.pi
    out: np.ndarray = prev_heading + alpha * turn
    return out


def expand_parts(table: PartTable, layer: np.ndarray, pos: np.ndarray, size: np.ndarray, rot: np.ndarray,
                 colors: np.ndarray, out: np.ndarray) -> int:
    """Fill ``out`` (rows of the part shader's 12 floats) with every part of every instance; returns the rows.

    Instance ``i`` shows composite ``layer[i]`` at ``pos[i]``, drawn radius ``size[i]``, turned by
    ``rot[i]``, in body colour ``colors[i]``; its parts follow one another (instance after instance,
    parts in their order). ``out`` must hold ``sum(table.count[layer])`` rows. One compiled pass
    (:mod:`popecs.render._sprite_kernels`); :func:`expand_parts_reference` is the numpy form.
    """
    from popecs.render import _sprite_kernels

    layer = np.ascontiguousarray(layer, dtype=np.intp)
    need = int(table.count[layer].sum()) if len(layer) else 0
    if len(out) < need:
        raise ValueError(f"the output holds {len(out)} rows, the parts need {need}")
    f64 = np.float64
    return int(_sprite_kernels.expand_parts(
        table.start, table.count, table.center, table.half, table.angle, table.shape, table.width, table.sides,
        table.color, table.tint, layer, np.ascontiguousarray(pos, dtype=f64), np.ascontiguousarray(size, dtype=f64),
        np.ascontiguousarray(rot, dtype=f64), np.ascontiguousarray(colors, dtype=np.float32), out))


def expand_parts_reference(table: PartTable, layer: np.ndarray, pos: np.ndarray, size: np.ndarray, rot: np.ndarray,
                           colors: np.ndarray, out: np.ndarray) -> int:
    """:func:`expand_parts` in whole-array numpy (a dozen gathers): the reference the kernel is tested against."""
    layer = np.asarray(layer, dtype=np.intp)
    counts = table.count[layer]
    total = int(counts.sum())
    if not total:
        return 0
    inst = np.repeat(np.arange(len(layer)), counts)
    first = np.cumsum(counts) - counts
    part = np.repeat(table.start[layer] - first, counts) + np.arange(total)
    s = size[inst]
    c, sn = np.cos(rot)[inst], np.sin(rot)[inst]
    local = table.center[part] * s[:, None]
    out[:total, 0] = pos[inst, 0] + c * local[:, 0] - sn * local[:, 1]
    out[:total, 1] = pos[inst, 1] + sn * local[:, 0] + c * local[:, 1]
    out[:total, 2:4] = table.half[part] * s[:, None]
    out[:total, 4] = rot[inst] + table.angle[part]
    out[:total, 5:9] = np.where(table.tint[part][:, None], colors[inst], table.color[part])
    out[:total, 9] = table.shape[part]
    out[:total, 10] = table.width[part] * s
    out[:total, 11] = table.sides[part]
    return total


def image_size(path: str | Path) -> tuple[int, int]:
    """(width, height) of a picture file, read from its header."""
    from PIL import Image

    with Image.open(path) as img:
        return int(img.width), int(img.height)
