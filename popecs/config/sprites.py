"""Checking a prefab's composite, image and bubble sprite keys, and making its Sprite component.

The loader calls :func:`check_sprite` on every ``sprite`` table after the
schema check (:data:`popecs.config.model.SPRITE`): composite parts against
:data:`popecs.config.model.SPRITE_PART`, a flipbook's frame grid against the
picture's real size, the ``rotate`` flag. :func:`sprite_component` turns a
checked table into a :class:`~popecs.render.components.Sprite`.
"""
from __future__ import annotations

from typing import Any

from popecs.config import model as m
from popecs.config.errors import ConfigError
from popecs.config.schema import _CHECKS, check_table
from popecs.render.components import Sprite
from popecs.render.sprite_book import Part, image_size


def check_sprite(s: dict[str, Any], file: str, where: str) -> dict[str, Any]:
    """Check the kind-specific keys of a schema-checked sprite table ``s`` (at ``where``); returns it."""
    kind = s["kind"]
    if s["rotate"] is not None and not isinstance(s["rotate"], bool):
        raise ConfigError(file, f"{where}.rotate", f"must be true or false (or absent), got {s['rotate']!r}")
    parts = s["parts"]
    if not isinstance(parts, list) or not all(isinstance(p, dict) for p in parts):
        raise ConfigError(file, f"{where}.parts", f"must be a list of part tables like [{{shape = \"circle\"}}], "
                          f"got {parts!r}")
    if kind == "composite" and not parts:
        raise ConfigError(file, f"{where}.parts", "is required for kind = \"composite\": a list of part tables "
                          "such as [{shape = \"circle\"}, {shape = \"polygon\", sides = 3, offset = [1.0, 0.0]}]")
    if parts and kind != "composite":
        raise ConfigError(file, f"{where}.parts", f"only a kind = \"composite\" sprite has parts (this is {kind!r})")
    s["parts"] = [_check_part(p, file, f"{where}.parts[{i}]") for i, p in enumerate(parts)]
    frame = s["frame"]
    if not all(isinstance(x, int) for x in frame):
        raise ConfigError(file, f"{where}.frame", f"must be two whole numbers of pixels like [32, 32], got {frame!r}")
    if (frame[0] == 0) != (frame[1] == 0):
        raise ConfigError(file, f"{where}.frame", f"must be two sizes > 0, or [0, 0] for the whole picture, "
                          f"got {frame!r}")
    if kind in ("image", "texture"):
        if not s["image"]:
            raise ConfigError(file, f"{where}.image", f"is required for kind = \"{kind}\" (a picture or sprite "
                              "sheet: a path relative to the configuration, or content:models/coin_sheet.png)")
        _check_grid(s, file, where)
    return s


def _check_part(raw: dict[str, Any], file: str, where: str) -> dict[str, Any]:
    p = check_table(raw, m.SPRITE_PART, file, where)
    if p["color"] is not None and not _CHECKS["color"][0](p["color"]):
        raise ConfigError(file, f"{where}.color", f"must be {_CHECKS['color'][1]} (or absent), got {p['color']!r}")
    if p["shape"] == "line" and p["start"] == p["end"]:
        raise ConfigError(file, f"{where}.end", f"must differ from start (a line needs a length), got {p['end']!r}")
    return p


def _check_grid(s: dict[str, Any], file: str, where: str) -> None:
    """The flipbook's frame size divides the picture and its frames fit, read from the picture's header."""
    try:
        width, height = image_size(s["image"])
    except OSError as exc:
        raise ConfigError(file, f"{where}.image", f"cannot read {s['image']} as a picture: {exc}") from None
    fw, fh = s["frame"] if s["frame"] != [0, 0] else [width, height]
    if width % fw or height % fh:
        raise ConfigError(file, f"{where}.frame", f"the frame size {fw}x{fh} does not divide the {width}x{height} "
                          f"picture {s['image']} (expected a width dividing {width} and a height dividing {height})")
    cells = (width // fw) * (height // fh)
    if s["first_frame"] >= cells:
        raise ConfigError(file, f"{where}.first_frame", f"must be below the sheet's {cells} cells "
                          f"({width // fw}x{height // fh} of {fw}x{fh}), got {s['first_frame']}")
    if s["first_frame"] + s["frames"] > cells:
        raise ConfigError(file, f"{where}.frames", f"{s['frames']} frames from first_frame {s['first_frame']} do not "
                          f"fit in the sheet's {cells} cells ({width // fw}x{height // fh} of {fw}x{fh})")


def part_of(p: dict[str, Any]) -> Part:
    """The :class:`Part` a checked part table describes."""
    return Part(shape=p["shape"], offset=tuple(p["offset"]), scale=p["scale"], angle=p["angle"], sides=p["sides"],
                width=p["width"], start=tuple(p["start"]), end=tuple(p["end"]),
                color=None if p["color"] is None else tuple(p["color"]))


def sprite_component(s: dict[str, Any]) -> Sprite:
    """The Sprite component of a checked sprite table."""
    return Sprite(kind=s["kind"], color=tuple(s["color"]), sides=s["sides"], image=s["image"], model=s["model"],
                  skin=s["skin"], scale=s["scale"], offset=tuple(s["offset"]), animation=s["animation"],
                  parts=tuple(part_of(p) for p in s["parts"]), frame=tuple(s["frame"]), frames=s["frames"],
                  fps=s["fps"], first_frame=s["first_frame"], width=s["width"], rotate=s["rotate"])

