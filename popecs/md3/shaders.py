"""Quake III shader scripts (``scripts/*.shader``): which image a named script shader draws.

A script shader is a name and a block of stages; each stage may name an
image (``map``, ``clampMap`` or ``animMap <fps> <images...>``). Only the
first image of the first stage that has one is read here, which is what a
renderer without Quake III's shader language can draw; the blending,
``rgbGen`` and ``tcMod`` lines are ignored. Special images (``$lightmap``,
``$whiteimage``) are skipped.
"""
from __future__ import annotations

import os
import re
from functools import lru_cache
from pathlib import Path

_COMMENTS = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
_TOKENS = re.compile(r"[{}]|[^\s{}]+")


def parse_shader_script(text: str) -> dict[str, str]:
    """Lowercased shader name -> the first image path its stages name ("" when none does)."""
    tokens = _TOKENS.findall(_COMMENTS.sub(" ", text))
    out: dict[str, str] = {}
    i, n = 0, len(tokens)
    while i < n:
        name = tokens[i]
        if name in "{}" or i + 1 >= n or tokens[i + 1] != "{":
            i += 1
            continue
        depth, i, image = 0, i + 1, ""
        while i < n:
            tok = tokens[i]
            if tok == "{":
                depth += 1
            elif tok == "}":
                depth -= 1
                if depth == 0:
                    i += 1
                    break
            elif depth >= 2 and not image:
                lowered = tok.lower()
                if lowered in ("map", "clampmap") and i + 1 < n and not tokens[i + 1].startswith("$"):
                    image = tokens[i + 1]
                elif lowered == "animmap" and i + 2 < n and tokens[i + 2] not in "{}":
                    image = tokens[i + 2]
            i += 1
        out.setdefault(name.lower().replace("\\", "/"), image)
    return out


@lru_cache(maxsize=64)
def _scripts_in(folder: str, stamp: tuple[tuple[str, float], ...]) -> dict[str, str]:
    shaders: dict[str, str] = {}
    for path, _mtime in stamp:
        try:
            text = Path(path).read_bytes().decode("latin-1")
        except OSError:
            continue
        for name, image in parse_shader_script(text).items():
            shaders.setdefault(name, image)
    return shaders


def shader_scripts(game_folder: str | os.PathLike[str]) -> dict[str, str]:
    """Every script shader in ``game_folder/scripts/*.shader`` (first definition wins; cached until a file changes)."""
    scripts = Path(game_folder) / "scripts"
    try:
        files = sorted(p for p in scripts.iterdir() if p.suffix.lower() == ".shader" and p.is_file())
    except OSError:
        return {}
    stamp = tuple((str(p), p.stat().st_mtime) for p in files)
    return _scripts_in(str(scripts), stamp)
