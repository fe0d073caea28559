"""Compiling GLSL programs with errors that name the shader and show the GL log.

Shader sources live beside this module in ``glsl/<name>.vert.glsl`` and
``glsl/<name>.frag.glsl``; :func:`load_program` reads and compiles a pair,
:func:`compile_program` compiles sources given as strings. A source line
``#include "file.glsl"`` is replaced by that file of ``glsl/`` (shared code).
"""
from __future__ import annotations

from functools import cache
from importlib import resources

import moderngl

GLSL_PACKAGE = "popecs.render"
GLSL_FOLDER = "glsl"


class ShaderError(RuntimeError):
    """A shader failed to compile or link; the message names it and holds the GL log."""

    def __init__(self, name: str, log: str) -> None:
        super().__init__(f"shader program {name!r} failed to compile or link:\n{log.strip()}")
        self.name = name
        self.log = log


def uniform(program: moderngl.Program, name: str) -> moderngl.Uniform:
    """The uniform ``name`` of ``program`` (a TypeError if that member is an attribute or a block instead)."""
    member = program[name]
    if not isinstance(member, moderngl.Uniform):
        raise TypeError(f"shader member {name!r} is a {type(member).__name__}, not a uniform")
    return member


def compile_program(ctx: moderngl.Context, name: str, vertex: str, fragment: str,
                    geometry: str | None = None) -> moderngl.Program:
    """Compile and link a program; on failure raise ShaderError naming ``name``."""
    try:
        return ctx.program(vertex_shader=vertex, fragment_shader=fragment, geometry_shader=geometry)
    except moderngl.Error as exc:
        raise ShaderError(name, str(exc)) from exc


@cache
def shader_source(filename: str) -> str:
    """The text of ``glsl/<filename>`` shipped with the package, its includes expanded."""
    try:
        text = resources.files(GLSL_PACKAGE).joinpath(GLSL_FOLDER, filename).read_text(encoding="utf-8")
    except FileNotFoundError as exc:
        raise ShaderError(filename,
                          f"shader source file {GLSL_FOLDER}/{filename} is missing from {GLSL_PACKAGE}") from exc
    lines = []
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("#include"):
            lines.append(shader_source(stripped.split(None, 1)[1].strip().strip('"')))
        else:
            lines.append(line)
    return "\n".join(lines) + "\n"


def load_program(ctx: moderngl.Context, name: str) -> moderngl.Program:
    """Compile ``glsl/<name>.vert.glsl`` + ``glsl/<name>.frag.glsl`` into a program."""
    return compile_program(ctx, name, shader_source(f"{name}.vert.glsl"), shader_source(f"{name}.frag.glsl"))
