"""Skin images for MD2 models: load the skin, or fall back to a visible checker.

For the MD2 tools (``popecs md2 view/render``) a missing or unreadable skin
does not stop the model being shown: it is drawn with a magenta/black
checker and one warning names the file (once per file, however many models
use it). A game configuration is stricter: the game's command line checks
every skin it names with :func:`skin_problem` at start-up and stops there.
"""
from __future__ import annotations

import logging
import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from popecs.md2.model import MD2Model

log = logging.getLogger(__name__)

CHECKER_COLORS = ((255, 0, 255, 255), (24, 24, 24, 255))
_warned: set[str] = set()


def checker_image(size: int = 64, cells: int = 8) -> np.ndarray:
    """An (size, size, 4) uint8 magenta/black checkerboard of ``cells`` x ``cells`` squares."""
    idx = (np.arange(size) * cells // size)
    parity = (idx[:, None] + idx[None, :]) % 2
    image: np.ndarray = np.asarray(CHECKER_COLORS, dtype=np.uint8)[parity]
    return image


def _warn_once(key: str, message: str) -> None:
    if key not in _warned:
        _warned.add(key)
        log.warning(message)


def skin_problem(path: str | os.PathLike[str]) -> str | None:
    """Why the skin image at ``path`` can't be used (missing, corrupt, too big), or None when it loads."""
    import popecs.md2 as md2

    try:
        md2.load_skin(path)
    except Exception as exc:  # SkinError names the file; anything else Pillow raises means the same
        return str(exc)
    return None


def resolve_skin(skin: str | os.PathLike[str] | np.ndarray | None, model: MD2Model | None = None,
                 model_path: str | os.PathLike[str] | None = None) -> tuple[np.ndarray, bool]:
    """The skin to draw a model with: (rgba (h, w, 4) uint8, is_checker).

    ``skin`` may be an image array, a path, or None (then the skin beside
    ``model_path`` is looked up with popecs.md2.find_skin). Anything that
    fails gives the checker and one logged warning naming the file.
    """
    if isinstance(skin, np.ndarray):
        return np.ascontiguousarray(skin, dtype=np.uint8), False
    import popecs.md2 as md2

    path: Path | None = Path(skin) if skin is not None else None
    if path is None and model_path is not None and model is not None:
        try:
            path = md2.find_skin(model_path, model)
        except Exception as exc:  # a broken skin name must not stop the model
            _warn_once(f"find:{model_path}", f"looking up the skin of {model_path} failed ({exc}); drawing a checker")
            return checker_image(), True
        if path is None:
            _warn_once(f"none:{model_path}", f"no skin found beside {model_path}; drawing a checker texture")
            return checker_image(), True
    if path is None:
        return checker_image(), True
    try:
        rgba = md2.load_skin(path)
    except Exception as exc:  # MD2Error/SkinError/OSError: all mean "no usable skin"
        _warn_once(str(path), f"skin {path} could not be loaded ({exc}); drawing a checker texture")
        return checker_image(), True
    return np.ascontiguousarray(rgba, dtype=np.uint8), False
