"""Skins: reading PCX / BMP / PNG images into RGBA arrays and finding a model's skin on disk.

Quake tools wrote 8-bit paletted RLE PCX and 8- or 24-bit BMP; Pillow
decodes those (and PNG). Stored skin paths are usually stale
(``players\\male\\weapon.pcx``), so :func:`find_skin` searches beside the
model, case-insensitively.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from popecs.md2.errors import SkinError

if TYPE_CHECKING:
    from popecs.md2.model import MD2Model

#: Image suffixes a skin may have, in order of preference.
SKIN_SUFFIXES = (".pcx", ".bmp", ".png")

#: Refuse images with more pixels than this (a 16k x 16k skin is already absurd).
MAX_SKIN_PIXELS = 16384 * 16384


def load_skin(path: str | os.PathLike) -> np.ndarray:
    """The image at ``path`` as an (h, w, 4) uint8 RGBA array, row 0 at the top.

    Raises :class:`SkinError` naming the file when it is missing or is not
    a readable PCX, BMP or PNG image.
    """
    from PIL import Image  # Pillow is only needed for skins

    path = Path(path)
    try:
        with Image.open(path) as im:
            if im.width * im.height > MAX_SKIN_PIXELS or im.width <= 0 or im.height <= 0:
                raise SkinError(f"skin {str(path)!r} is {im.width}x{im.height} pixels, "
                                f"expected at most {MAX_SKIN_PIXELS} pixels")
            return np.array(im.convert("RGBA"), dtype=np.uint8)
    except SkinError:
        raise
    except FileNotFoundError as exc:
        raise SkinError(f"skin {str(path)!r} does not exist") from exc
    except Exception as exc:  # Pillow raises many types for corrupt images
        raise SkinError(f"skin {str(path)!r} cannot be read as PCX, BMP or PNG: {exc}") from exc


def find_skin(model_path: str | os.PathLike, model: MD2Model | None = None) -> Path | None:
    """The skin image for the model at ``model_path``, or None when nothing fits.

    Tried in order, comparing names case-insensitively among the images
    beside the model: each stored skin path relative to the model's folder;
    the stored name's basename; any image with the stored name's stem; an
    image with the model's stem (``sydney.bmp`` for ``sydney.md2``, also
    for models with zero skins); an image whose stem starts with the
    model's stem or ends with a stored skin's stem; the only image there.
    """
    model_path = Path(model_path)
    folder = model_path.parent
    try:
        images = sorted(p for p in folder.iterdir() if p.suffix.lower() in SKIN_SUFFIXES and p.is_file())
    except OSError:
        return None
    stored = [s.replace("\\", "/") for s in (model.skins if model is not None else [])]
    for name in stored:
        direct = folder / name
        if direct.is_file():
            return direct
    by_name = {p.name.lower(): p for p in images}
    by_stem: dict[str, list[Path]] = {}
    for p in images:
        by_stem.setdefault(p.stem.lower(), []).append(p)
    skin_stems = [Path(n.rsplit("/", 1)[-1]).stem.lower() for n in stored]
    for name in stored:
        hit = by_name.get(name.rsplit("/", 1)[-1].lower())
        if hit is not None:
            return hit
    model_stem = model_path.stem.lower()
    for stem in [*skin_stems, model_stem]:
        if stem in by_stem:
            return _preferred(by_stem[stem])
    loose = [p for p in images if p.stem.lower().startswith(model_stem)
             or any(s and p.stem.lower().endswith(s) for s in skin_stems)]
    if loose:
        return _preferred(loose)
    return images[0] if len(images) == 1 else None


def _preferred(paths: list[Path]) -> Path:
    return min(paths, key=lambda p: (SKIN_SUFFIXES.index(p.suffix.lower()), p.name))
