"""Quake III ``.skin`` files: which shader (texture) each surface of a model wears.

A skin is a list of ``surface,shader`` lines (``u_torso,models/players/major/torso.tga``);
``tag_*`` lines with an empty right side list the model's tags and are kept
apart. Surface names match case-insensitively, as in Quake III (which
lowercases both). A player's part ``lower`` in skin ``red`` reads
``lower_red.skin`` in the player's folder.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from popecs.md3.errors import MD3Error, warn


@dataclass
class Skin:
    """A parsed .skin: ``surfaces`` maps lowercased surface names to shader paths (as written)."""

    surfaces: dict[str, str] = field(default_factory=dict)
    tags: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    def shader_for(self, surface_name: str) -> str | None:
        """The shader this skin gives ``surface_name`` (case-insensitive), or None (empty right sides too)."""
        return self.surfaces.get(surface_name.lower()) or None


def parse_skin(text: str) -> Skin:
    """Parse .skin text: one ``surface,shader`` per line, ``//`` comments, blank lines, ``tag_`` lines."""
    skin = Skin()
    for number, line in enumerate(text.splitlines(), 1):
        line = line.split("//", 1)[0].strip()
        if not line:
            continue
        name, comma, shader = line.partition(",")
        name, shader = name.strip(), shader.strip().strip('"')
        if not name:
            warn(skin.warnings, f"line {number}: {line!r} has no surface name (ignored)")
            continue
        if name.lower().startswith("tag_"):
            skin.tags.append(name)
            continue
        if not comma or not shader:
            warn(skin.warnings, f"line {number}: surface {name!r} has no shader (ignored)")
            continue
        skin.surfaces[name.lower()] = shader
    return skin


def load_skin_file(path: str | os.PathLike[str]) -> Skin:
    """Read the .skin at ``path``; MD3Error when it cannot be read."""
    try:
        text = Path(path).read_bytes().decode("latin-1")
    except OSError as exc:
        raise MD3Error(f"cannot read skin {os.fspath(path)!r}: {exc.strerror or exc}") from exc
    return parse_skin(text)


def find_file(folder: Path, name: str) -> Path | None:
    """``folder / name`` matched case-insensitively (the exact name first), or None."""
    exact = folder / name
    if exact.is_file():
        return exact
    lowered = name.lower()
    try:
        return next((p for p in sorted(folder.iterdir()) if p.name.lower() == lowered and p.is_file()), None)
    except OSError:
        return None


def skin_names(folder: str | os.PathLike[str], part: str = "lower") -> list[str]:
    """The skin names a player folder offers for ``part`` (``lower_red.skin`` gives "red"), sorted."""
    prefix = part.lower() + "_"
    try:
        files = [p.name for p in Path(folder).iterdir() if p.suffix.lower() == ".skin"]
    except OSError:
        return []
    return sorted(f[len(prefix):-5] for f in files if f.lower().startswith(prefix))
