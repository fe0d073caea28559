"""Textures: finding the image a surface's shader (or skin entry) names, and reading it as RGBA.

Quake III shader names are paths inside the game folder (the folder that
holds ``models/``), usually without the extension the image has; real
files also carry absolute Windows paths (``D:\\projects\\oamajor\\head``),
mixed case and Spearmint's ``$(dir)`` (the model's own folder). A name is
resolved like the engine does, case-insensitively and with backslashes as
slashes:

1. ``$(dir)/x`` is ``x`` in the model's folder;
2. otherwise, for each folder above the model, nearest first (one of them
   is the game folder): a script shader of that name in its
   ``scripts/*.shader`` (the image of its first stage, see
   :mod:`popecs.md3.shaders`), then the path relative to that folder;
3. then the name's last component in the model's own folder;

and at each place the name as written (when it has an image suffix), then
its stem with each of :data:`TEXTURE_SUFFIXES`. A shader that names nothing gives None, and
:func:`load_texture_or_fallback` then gives :func:`missing_texture`, a
checkerboard that is plainly not the model's texture.
"""
from __future__ import annotations

import os
from pathlib import Path, PurePosixPath
from typing import TYPE_CHECKING

import numpy as np

from popecs.md3.errors import TextureError, warn
from popecs.md3.shaders import shader_scripts

if TYPE_CHECKING:
    from popecs.md3.model import MD3Model
    from popecs.md3.player import MD3Player
    from popecs.md3.skins import Skin

#: Image suffixes a texture may have, in the engine's order of preference.
TEXTURE_SUFFIXES = (".tga", ".jpg", ".jpeg", ".png")

#: Refuse images with more pixels than this.
MAX_TEXTURE_PIXELS = 16384 * 16384

DIR_MACRO = "$(dir)"


def _child(folder: Path, name: str) -> Path | None:
    """``folder / name`` for one path component, matched case-insensitively (exact first)."""
    exact = folder / name
    if exact.exists():
        return exact
    lowered = name.lower()
    try:
        return next((p for p in folder.iterdir() if p.name.lower() == lowered), None)
    except OSError:
        return None


def _resolve(base: Path, parts: tuple[str, ...]) -> Path | None:
    """The image at ``base / parts...`` (case-insensitive), trying the image suffixes on the last part."""
    folder: Path | None = base
    for part in parts[:-1]:
        folder = _child(folder, part) if folder is not None else None
        if folder is None or not folder.is_dir():
            return None
    assert folder is not None
    last = parts[-1]
    stem, suffix = os.path.splitext(last)
    names = [last] if suffix.lower() in TEXTURE_SUFFIXES else []
    names += [(stem if suffix.lower() in TEXTURE_SUFFIXES else last) + s for s in TEXTURE_SUFFIXES]
    for name in names:
        found = _child(folder, name)
        if found is not None and found.is_file():
            return found
    return None


def _parts(path: str) -> tuple[str, ...]:
    return tuple(p for p in PurePosixPath(path.replace("\\", "/").lstrip("/")).parts if p not in ("", ".", ".."))


def find_texture(shader: str, model_path: str | os.PathLike[str]) -> Path | None:
    """The image file ``shader`` names for the model at ``model_path``, or None (see the module docstring)."""
    name = shader.replace("\\", "/").strip().strip('"')
    if not name:
        return None
    folder = Path(model_path).parent
    if name.startswith(DIR_MACRO):
        parts = tuple(p for p in PurePosixPath(name[len(DIR_MACRO):].lstrip("/")).parts if p not in ("", "."))
        return _resolve(folder, parts) if parts else None
    drive_less = name.split(":", 1)[1] if len(name) > 1 and name[1] == ":" else name
    parts = tuple(p for p in PurePosixPath(drive_less.lstrip("/")).parts if p not in ("", ".", ".."))
    if not parts:
        return None
    if drive_less == name and not name.startswith("/"):
        for base in (folder, *folder.parents):
            image = shader_scripts(base).get("/".join(parts).lower())
            scripted = _resolve(base, _parts(image)) if image else None
            found = scripted or _resolve(base, parts)
            if found is not None:
                return found
    return _resolve(folder, parts[-1:])


def surface_shaders(model: MD3Model, skin: Skin | None = None) -> list[str]:
    """The shader each surface wears: the skin's entry for its name, else its first shader ("" if none)."""
    out = []
    for surface in model.surfaces:
        chosen = skin.shader_for(surface.name) if skin is not None else None
        out.append(chosen or (surface.shaders[0] if surface.shaders else ""))
    return out


def surface_textures(model: MD3Model, model_path: str | os.PathLike[str],
                     skin: Skin | None = None) -> list[Path | None]:
    """The image file of each surface of ``model`` (None where its shader names no image)."""
    return [find_texture(s, model_path) for s in surface_shaders(model, skin)]


def player_textures(player: MD3Player) -> dict[str, list[Path | None]]:
    """Each part's surface images ("lower", "upper", "head" and "weapon"), the player's skin first."""
    out = {part: surface_textures(getattr(player, part), player.folder / f"{part}.md3", player.skins.get(part))
           for part in ("lower", "upper", "head")}
    if player.weapon is not None:
        where = player.weapon_path if player.weapon_path is not None else player.folder / "weapon.md3"
        out["weapon"] = surface_textures(player.weapon, where)
    return out


def load_texture(path: str | os.PathLike[str]) -> np.ndarray:
    """The image at ``path`` as an (h, w, 4) uint8 RGBA array, row 0 at the top; TextureError if unreadable."""
    from PIL import Image

    path = Path(path)
    try:
        with Image.open(path) as im:
            if im.width <= 0 or im.height <= 0 or im.width * im.height > MAX_TEXTURE_PIXELS:
                raise TextureError(f"texture {str(path)!r} is {im.width}x{im.height} pixels, "
                                   f"expected 1..{MAX_TEXTURE_PIXELS} pixels")
            return np.array(im.convert("RGBA"), dtype=np.uint8)
    except TextureError:
        raise
    except FileNotFoundError as exc:
        raise TextureError(f"texture {str(path)!r} does not exist") from exc
    except Exception as exc:  # Pillow raises many types for corrupt images
        raise TextureError(f"texture {str(path)!r} cannot be read as TGA, JPEG or PNG: {exc}") from exc


def missing_texture(size: int = 8) -> np.ndarray:
    """The fallback for a texture that cannot be found: a magenta and dark grey checkerboard, RGBA (size, size, 4)."""
    y, x = np.mgrid[0:size, 0:size]
    on = ((x // max(size // 4, 1)) + (y // max(size // 4, 1))) % 2 == 0
    out = np.empty((size, size, 4), np.uint8)
    out[on] = (255, 0, 255, 255)
    out[~on] = (40, 40, 40, 255)
    return out


def load_texture_or_fallback(path: Path | None, what: str, sink: list[str] | None = None) -> np.ndarray:
    """The image at ``path``; :func:`missing_texture` with a warning naming ``what`` when None or unreadable."""
    notes = sink if sink is not None else []
    if path is None:
        warn(notes, f"{what}: no texture found (drawn with the missing-texture checkerboard)")
        return missing_texture()
    try:
        return load_texture(path)
    except TextureError as exc:
        warn(notes, f"{what}: {exc} (drawn with the missing-texture checkerboard)")
        return missing_texture()
