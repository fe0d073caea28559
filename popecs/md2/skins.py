"""Skins: reading PCX / BMP / PNG / JPEG / TGA images into RGBA arrays and finding a model's skin on disk.

Quake tools wrote 8-bit paletted RLE PCX and 8- or 24-bit BMP; later tools
PNG, JPEG and TGA. Pillow decodes all of them. Stored skin paths are usually
stale (``players\\male\\weapon.pcx``), so :func:`find_skin` searches beside
the model by the header's names and the model's stem, case-insensitively,
and finds nothing rather than a neighbour's skin.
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
SKIN_SUFFIXES = (".pcx", ".bmp", ".png", ".jpg", ".jpeg", ".tga")

#: Refuse images with more pixels than this (a 16k x 16k skin is already absurd).
MAX_SKIN_PIXELS = 16384 * 16384


def load_skin(path: str | os.PathLike[str]) -> np.ndarray:
    """The image at ``path`` as an (h, w, 4) uint8 RGBA array, row 0 at the top.

    Raises :class:`SkinError` naming the file when it is missing or is not
    a readable PCX, BMP, PNG, JPEG or TGA image.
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
        raise SkinError(f"skin {str(path)!r} cannot be read as PCX, BMP, PNG, JPEG or TGA: {exc}") from exc


def find_skin(model_path: str | os.PathLike[str], model: MD2Model | None = None) -> Path | None:
    """The skin image for the model at ``model_path``, or None when no image there is its skin.

    Names are compared case-insensitively among the images beside the model
    (any of :data:`SKIN_SUFFIXES`), in this order:

    1. each skin path stored in the model's header, relative to the model's folder;
    2. each stored name's basename (``players\\male\\weapon.pcx`` finds ``WEAPON.PCX``),
       then its stem with any image suffix (``weapon.png``);
    3. an image with the model's own stem (``sydney.bmp`` for ``sydney.md2``);
    4. a renamed copy: a stored skin's stem after a prefix and a separator
       (``q2_abm_WEAPON.pcx`` for ``weapon.pcx``), or the model's stem with a
       number (``faerie2.bmp`` for ``faerie.md2``).

    Any other image is *not* this model's skin (it may be a neighbour's), so
    None means "draw it untextured".
    """
    model_path = Path(model_path)
    folder = model_path.parent
    try:
        images = sorted(p for p in folder.iterdir() if p.suffix.lower() in SKIN_SUFFIXES and p.is_file())
    except OSError:
        return None
    stored = [s.replace("\\", "/").strip() for s in (model.skins if model is not None else [])]
    stored = [s for s in stored if s]
    for name in stored:
        direct = folder / name
        if direct.is_file() and direct.suffix.lower() in SKIN_SUFFIXES:
            return direct
    by_name = {p.name.lower(): p for p in images}
    by_stem: dict[str, list[Path]] = {}
    for p in images:
        by_stem.setdefault(p.stem.lower(), []).append(p)
    basenames = [name.rsplit("/", 1)[-1].lower() for name in stored]
    for base in basenames:
        if base in by_name:
            return by_name[base]
    skin_stems = [Path(base).stem for base in basenames if Path(base).stem]
    model_stem = model_path.stem.lower()
    for stem in [*skin_stems, model_stem]:
        if stem in by_stem:
            return _preferred(by_stem[stem])
    renamed = [p for p in images if _is_renamed_copy(p.stem.lower(), skin_stems, model_stem)]
    return _preferred(renamed) if renamed else None


def _is_renamed_copy(stem: str, skin_stems: list[str], model_stem: str) -> bool:
    """Whether an image stem names a renamed copy of a stored skin.

    That is a stored skin's stem behind a prefix (``q2_abm_weapon``), or the model's stem with a number.
    """
    for skin in skin_stems:
        if stem.endswith(skin) and len(stem) > len(skin) and stem[-len(skin) - 1] in "_-. ":
            return True
    rest = stem[len(model_stem):] if model_stem and stem.startswith(model_stem) else ""
    return rest.lstrip("_- ").isdigit()


def _preferred(paths: list[Path]) -> Path:
    """The first of ``paths`` by suffix preference (.pcx first), then by name."""
    return min(paths, key=lambda p: (SKIN_SUFFIXES.index(p.suffix.lower()), p.name))
