"""Checking a ``sprite = { kind = "md3", player = "...", skin = "...", weapon = "..." }`` table.

MD3 players are large third-party files a repository does not ship, so their
references have a form of their own beside paths: ``md3:PATH`` is PATH inside
the first folder of the MD3 search path that has it: the folders listed in
the ``POPECS_MD3_PATH`` environment variable (separated like PATH), else
``../shared/md3`` beside the checkout. A missing player says where it looked
and how to point the search path at a folder.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from popecs.config.errors import ConfigError

ENV = "POPECS_MD3_PATH"
PREFIX = "md3:"
PARTS_REQUIRED = ("lower.md3", "upper.md3")


class MD3ContentMissing(ConfigError):
    """A player or weapon the configuration names is not on disk (third-party files a checkout may lack)."""


def search_path() -> list[Path]:
    """The folders ``md3:`` references are looked up in: ``$POPECS_MD3_PATH``, else ../shared/md3 of the checkout."""
    env = os.environ.get(ENV, "")
    if env.strip():
        return [Path(p).expanduser() for p in env.split(os.pathsep) if p.strip()]
    checkout = Path(__file__).resolve().parents[2]
    return [checkout.parent / "shared" / "md3"]


def resolve_md3_ref(ref: str, base: Path, file: str, where: str, *, folder: bool) -> Path:
    """The folder (``folder``) or file a player / weapon reference names; ConfigError saying where it looked."""
    what = "player folder" if folder else "file"
    if ref.startswith(PREFIX):
        inner = ref[len(PREFIX):].lstrip("/")
        roots = search_path()
        candidates = [r / inner for r in roots]
        source = f"from ${ENV}" if os.environ.get(ENV, "").strip() else "the default: ../shared/md3 beside the checkout"
        how = (f"the MD3 search path is {os.pathsep.join(str(r) for r in roots)} ({source}); set {ENV} to the "
               f"folder that holds {inner.split('/')[0]!r}, e.g. export {ENV}=/path/to/shared/md3")
    else:
        candidates = [(base / ref).resolve()]
        how = f"(a path relative to {base}, absolute, or md3:PATH inside the MD3 search path ${ENV})"
    for c in candidates:
        if (c.is_dir() if folder else c.is_file()):
            return c.resolve()
    looked = ", ".join(str(c) for c in candidates)
    raise MD3ContentMissing(file, where, f"MD3 {what} not found: {ref!r} (looked for {looked}); {how}")


def check_md3_sprite(s: dict[str, Any], base: Path, file: str, where: str) -> dict[str, Any]:
    """Resolve and check a schema-checked md3 sprite table ``s`` in place: player folder, skin name, weapon file."""
    if not s["player"]:
        raise ConfigError(file, f"{where}.player", "is required for kind = \"md3\": the player's folder, e.g. "
                          "player = \"md3:q3shafe+trepidation/game-media/pak0-gpl2data/models/players/major\"")
    folder = resolve_md3_ref(s["player"], base, file, f"{where}.player", folder=True)
    missing = [p for p in PARTS_REQUIRED if not (folder / p).is_file()]
    if missing:
        raise ConfigError(file, f"{where}.player", f"{folder} is not a complete MD3 player: it lacks "
                          f"{', '.join(missing)} (expected lower.md3, upper.md3 and head.md3 with animation.cfg)")
    if not (folder / "animation.cfg").is_file():
        raise ConfigError(file, f"{where}.player", f"{folder} has no animation.cfg (a player's animation table)")
    skin = s["skin"] or "default"
    if not skin.replace("_", "").replace("-", "").isalnum():
        raise ConfigError(file, f"{where}.skin", f"must be a skin name such as \"default\" or \"red\", got {skin!r}")
    if not (folder / f"lower_{skin}.skin").is_file():
        have = sorted(p.name[len("lower_"):-len(".skin")] for p in folder.glob("lower_*.skin"))
        raise ConfigError(file, f"{where}.skin", f"{folder} has no skin {skin!r} (no lower_{skin}.skin); its skins: "
                          f"{', '.join(have) or '(none)'}")
    s["player"], s["skin"] = str(folder), skin
    if s["weapon"]:
        weapon = resolve_md3_ref(s["weapon"], base, file, f"{where}.weapon", folder=False)
        if weapon.suffix.lower() != ".md3":
            raise ConfigError(file, f"{where}.weapon", f"must be an .md3 model, got {weapon.name!r}")
        s["weapon"] = str(weapon)
    return s
