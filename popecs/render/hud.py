"""HUD text (score, health, messages, FPS) rasterised with Pillow, drawn as screen quads.

Each text item is rasterised into its own small texture only when its text,
colour or size changes; drawing is one textured screen-space quad per item.
:meth:`Hud.set_timings` adds an optional per-system timing overlay from a
``{system name: milliseconds}`` dict.

Positions are pixels from the top-left corner; ``anchor`` picks which point
of the text box sits there ("lt" top-left, "rt" top-right, "mm" centre ...).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any
from collections.abc import Sequence

import moderngl
import numpy as np

from popecs.render.shaders import load_program, uniform
from popecs.render.stats import RenderStats

if TYPE_CHECKING:
    from PIL import ImageFont

    #: a font Pillow can draw with (a TrueType font, or its built-in bitmap font)
    Font = ImageFont.FreeTypeFont | ImageFont.ImageFont

FONT_CANDIDATES = (
    "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf",
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
)
CORNERS = np.array([[0, 0], [1, 0], [0, 1], [1, 1]], dtype=np.float32)
#: pixels a text's background box reaches beyond the text on every side
BACKGROUND_PAD = 4


def load_font(size: int, path: str | None = None) -> Font:
    """A Pillow font of ``size`` px: ``path``, else DejaVu Sans when installed, else Pillow's default."""
    from PIL import ImageFont

    for candidate in ([path] if path else []) + [p for p in FONT_CANDIDATES if Path(p).exists()]:
        try:
            return ImageFont.truetype(candidate, size)
        except OSError:
            continue
    return ImageFont.load_default(size)


def rasterise(text: str, font: Font, color: Sequence[int] = (255, 255, 255, 255),
              shadow: tuple[int, int, int, int] = (0, 0, 0, 200),
              background: tuple[int, int, int, int] | None = None) -> np.ndarray:
    """``text`` (may have several lines) as an (h, w, 4) uint8 RGBA image with a 1 px drop shadow.

    ``background`` fills a box behind the text, :data:`BACKGROUND_PAD` pixels wider on every side
    (readable text over a busy scene); None leaves the image clear round the text.
    """
    from PIL import Image, ImageDraw

    probe = ImageDraw.Draw(Image.new("RGBA", (1, 1)))
    left, top, right, bottom = probe.multiline_textbbox((0, 0), text or " ", font=font)
    pad = BACKGROUND_PAD if background is not None else 0
    w, h = max(1, math.ceil(right - left + 3)) + 2 * pad, max(1, math.ceil(bottom - top + 3)) + 2 * pad
    img = Image.new("RGBA", (w, h), tuple(background) if background is not None else (0, 0, 0, 0))
    draw = ImageDraw.Draw(img)
    draw.multiline_text((1 - left + 1 + pad, 1 - top + 1 + pad), text, font=font, fill=shadow)
    draw.multiline_text((1 - left + pad, 1 - top + pad), text, font=font, fill=tuple(color))
    return np.asarray(img, dtype=np.uint8)


def _pair(pos: Sequence[float]) -> tuple[float, float]:
    x, y = pos
    return x, y


def _rgba(color: Sequence[int]) -> tuple[int, int, int, int]:
    r, g, b, a = color
    return r, g, b, a


@dataclass
class _Item:
    text: str
    pos: tuple[float, float]
    color: tuple[int, int, int, int]
    size: int
    anchor: str
    texture: moderngl.Texture | None = None
    key: tuple[Any, ...] | None = None
    background: tuple[int, int, int, int] | None = None


class Hud:
    """Named text items over the scene; re-rasterised only when their text changes.

    ``rasterise_count`` counts rasterisations (tests check it stays put
    while the text does).
    """

    def __init__(self, ctx: moderngl.Context, stats: RenderStats | None = None, *,
                 font_size: int = 20, font_path: str | None = None) -> None:
        self.ctx = ctx
        self.stats = stats if stats is not None else RenderStats()
        self.font_size = font_size
        self.font_path = font_path
        self._fonts: dict[int, Font] = {}
        self._items: dict[str, _Item] = {}
        self.program = load_program(ctx, "hud")
        self._quad = ctx.buffer(CORNERS.tobytes())
        self._vao = ctx.vertex_array(self.program, [(self._quad, "2f", "in_corner")])
        self.rasterise_count = 0

    def _font(self, size: int) -> Font:
        if size not in self._fonts:
            self._fonts[size] = load_font(size, self.font_path)
        return self._fonts[size]

    def set_text(self, key: str, text: str, pos: tuple[float, float] = (10, 10), *,
                 color: tuple[int, int, int, int] = (255, 255, 255, 255), size: int | None = None,
                 anchor: str = "lt", background: tuple[int, int, int, int] | None = None) -> None:
        """Show ``text`` under ``key`` at pixel ``pos`` (replacing what ``key`` showed), over ``background``."""
        item = self._items.get(key)
        size = int(size or self.font_size)
        if item is None:
            item = self._items[key] = _Item(text, _pair(pos), _rgba(color), size, anchor)
        else:
            item.text, item.pos, item.color, item.size, item.anchor = text, _pair(pos), _rgba(color), size, anchor
        item.background = _rgba(background) if background is not None else None

    def text_size(self, text: str, size: int | None = None) -> tuple[int, int]:
        """(width, height) in pixels that ``text`` takes at font ``size`` (default: the HUD's), shadow included."""
        from PIL import Image, ImageDraw

        font = self._font(int(size or self.font_size))
        left, top, right, bottom = ImageDraw.Draw(Image.new("RGBA", (1, 1))).multiline_textbbox(
            (0, 0), text or " ", font=font)
        return max(1, math.ceil(right - left + 3)), max(1, math.ceil(bottom - top + 3))

    def remove(self, key: str) -> None:
        """Stop showing ``key``."""
        item = self._items.pop(key, None)
        if item is not None and item.texture is not None:
            item.texture.release()

    def set_timings(self, timings: dict[str, float] | None, pos: tuple[float, float] = (10, 40)) -> None:
        """The per-system timing overlay: one line per system, ``name  1.23 ms``; None hides it."""
        if not timings:
            self.remove("_timings")
            return
        width = max(len(k) for k in timings)
        text = "\n".join(f"{name:<{width}}  {ms:6.2f} ms" for name, ms in timings.items())
        self.set_text("_timings", text, pos, color=(255, 240, 120, 255), size=max(10, self.font_size * 3 // 4))

    def _texture(self, item: _Item) -> moderngl.Texture:
        key = (item.text, item.color, item.size, item.background)
        if item.key != key:
            rgba = rasterise(item.text, self._font(item.size), item.color, background=item.background)
            if item.texture is not None:
                item.texture.release()
            item.texture = self.ctx.texture((rgba.shape[1], rgba.shape[0]), 4, rgba.tobytes())
            item.texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
            item.key = key
            self.rasterise_count += 1
        assert item.texture is not None, "rasterised above"
        return item.texture

    def draw(self, viewport: tuple[int, int]) -> None:
        """Draw every item over whatever is in the bound framebuffer of size ``viewport``."""
        ctx = self.ctx
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        uniform(self.program, "u_viewport").value = (float(viewport[0]), float(viewport[1]))
        uniform(self.program, "u_texture").value = 0
        for item in self._items.values():  # bounded by the HUD's text items (status, fps, message, timings)
            if not item.text:
                continue
            tex = self._texture(item)
            w, h = tex.size
            x, y = _anchored(item.pos, (w, h), item.anchor)
            tex.use(location=0)
            uniform(self.program, "u_rect").value = (float(round(x)), float(round(y)), float(w), float(h))
            self._vao.render(moderngl.TRIANGLE_STRIP)
            self.stats.record("hud", 1)


def _anchored(pos: Sequence[float], size: Sequence[float], anchor: str) -> tuple[float, float]:
    fx = {"l": 0.0, "m": 0.5, "r": 1.0}[anchor[0]]
    fy = {"t": 0.0, "m": 0.5, "b": 1.0}[anchor[1]]
    return pos[0] - fx * size[0], pos[1] - fy * size[1]
