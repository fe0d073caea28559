"""popecs.md2: a complete, fast, strict-but-forgiving Quake II MD2 model library.

Independent of any GL code. The main entry points::

    model = popecs.md2.load("tris.md2")        # MD2Model, MD2Error on bad input
    positions, normals = model.interpolate(0, 1, 0.25)
    mesh = model.unwelded()                     # render arrays
    popecs.md2.save(model, "copy.md2")
    skin = popecs.md2.load_skin(popecs.md2.find_skin("tris.md2", model))
"""
from __future__ import annotations

from popecs.md2.animations import DEFAULT_FPS, STANDARD_ANIMATIONS, animation_fps, derive_animations
from popecs.md2.builder import build_model
from popecs.md2.errors import MD2Error, SkinError
from popecs.md2.glcmds import build_glcmds
from popecs.md2.model import GLCommand, GLCommandList, MD2Model, UnweldedMesh
from popecs.md2.normals import NORMALS
from popecs.md2.reader import load, parse
from popecs.md2.skins import find_skin, load_skin
from popecs.md2.writer import save, to_bytes

__all__ = [
    "DEFAULT_FPS", "STANDARD_ANIMATIONS", "animation_fps", "derive_animations", "build_model",
    "MD2Error", "SkinError", "build_glcmds", "GLCommand", "GLCommandList", "MD2Model", "UnweldedMesh", "NORMALS",
    "load", "parse", "find_skin", "load_skin", "save", "to_bytes",
]
