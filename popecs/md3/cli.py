"""`popecs md3 ...`: the MD3 command group and its `info` command (what a model or a player folder holds).

The group is a table: :data:`EXTENSIONS` names the modules that add more
sub-commands (``view`` and ``render`` come from the renderer); each has a
``register(commands)`` function like :func:`register` here, and a module
that is not installed, or needs a package that is not, is skipped.
"""
from __future__ import annotations

from typing import Any

import argparse
import importlib
import json
import sys
from pathlib import Path

from popecs.md3.errors import MD3Error
from popecs.md3.model import MD3Model
from popecs.md3.player import PARTS, load_player
from popecs.md3.reader import load, read_bytes, read_header
from popecs.md3.animations import AnimationConfig, load_animation_cfg
from popecs.md3.skins import find_file, load_skin_file, skin_names
from popecs.md3.textures import surface_shaders, surface_textures

#: Modules that register further `popecs md3` sub-commands (``register(commands)``), in order.
EXTENSIONS: tuple[str, ...] = ("popecs.render.md3_viewer",)


def register_group(groups: argparse._SubParsersAction[argparse.ArgumentParser]) -> argparse.ArgumentParser:
    """Add the ``md3`` group to the top-level sub-parsers, with ``info`` and every extension's commands."""
    md3 = groups.add_parser("md3", help="inspect, view and render Quake III MD3 models and players")
    commands = md3.add_subparsers(dest="command", required=True)
    register(commands)
    for name in EXTENSIONS:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError:
            continue  # the extension, or a package it needs (the renderer's GL), is not installed: `info` still works
        module.register(commands)
    return md3


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``info`` sub-command to the ``popecs md3`` sub-parsers."""
    info = commands.add_parser("info", help="print what an .md3 file, a player folder, a .skin or animation.cfg holds")
    info.add_argument("path", help="an .md3 file, a player folder (lower/upper/head.md3, animation.cfg), "
                                   "a .skin or an animation.cfg")
    info.add_argument("--skin", default="default", help="the player skin to resolve textures with (default: default)")
    info.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    info.set_defaults(func=run_info)


def describe_model(model: MD3Model, path: Path | None, skin: Any = None) -> dict[str, Any]:
    """A JSON-ready summary of one model (textures resolved against ``path`` when given)."""
    lo, hi = model.bounding_box()
    shaders = surface_shaders(model, skin)
    textures = surface_textures(model, path, skin) if path is not None else [None] * len(model.surfaces)
    return {
        "name": model.name,
        "frames": model.num_frames,
        "frame_names": _name_range(model.frame_names),
        "tags": model.tag_names,
        "surfaces": [{"name": s.name, "vertices": s.num_vertices, "triangles": s.num_triangles,
                      "shaders": s.shaders, "wears": worn, "texture": str(tex) if tex else None}
                     for s, worn, tex in zip(model.surfaces, shaders, textures, strict=True)],
        "vertex_box": {"min": [float(x) for x in lo], "max": [float(x) for x in hi]},
        "frame0_box": {"min": model.frame_bounds[0, 0].tolist(), "max": model.frame_bounds[0, 1].tolist(),
                       "radius": float(model.frame_radii[0])},
        "warnings": list(model.warnings),
    }


def _name_range(names: list[str]) -> str:
    if not names:
        return ""
    if len(set(names)) == 1:
        return f"{names[0]!r} x{len(names)}" if len(names) > 1 else repr(names[0])
    return f"{names[0]!r} .. {names[-1]!r}"


def describe(path: str | Path, skin: str = "default") -> dict[str, Any]:
    """Everything `info` prints, as a JSON-ready dict; raises MD3Error for a bad file or player."""
    path = Path(path)
    if path.is_dir():
        return describe_folder(path, skin)
    if path.suffix.lower() == ".cfg":
        return {"animation_cfg": str(path), "animations": describe_animations(load_animation_cfg(path))}
    if path.suffix.lower() == ".skin":
        skin_file = load_skin_file(path)
        return {"skin_file": str(path), "surfaces": skin_file.surfaces, "tags": skin_file.tags,
                "warnings": skin_file.warnings}
    data = read_bytes(path)
    header = read_header(data)
    info = describe_model(load(data), path)
    return {"file": str(path), "bytes": len(data), "header": header, **info}


def describe_animations(cfg: AnimationConfig) -> dict[str, Any]:
    """A JSON-ready summary of an animation.cfg (legs frames already offset)."""
    return {
        "layout": cfg.layout, "sex": cfg.sex, "footsteps": cfg.footsteps, "headoffset": cfg.headoffset,
        "legs_skip": cfg.legs_skip, "missing": cfg.missing, "extra": cfg.extra, "keywords": cfg.keywords,
        "list": {a.name: {"part": a.part, "first": a.first, "last": a.last, "count": a.count,
                          "looping": a.looping, "fps": a.fps, "reversed": a.reversed,
                          "copied": a.name in cfg.copied} for a in cfg.animations.values()},
        "warnings": cfg.warnings,
    }


def describe_folder(path: Path, skin: str = "default") -> dict[str, Any]:
    """The summary of a player folder: each part present, animation.cfg, skins, and what is missing or wrong.

    A folder that is not a complete player (a part missing, a joining tag
    absent) is still described; ``problem`` then says why it cannot be
    loaded as a player.
    """
    notes: list[str] = []
    parts: dict[str, Any] = {}
    missing = []
    problem = None
    try:
        player = load_player(path, skin)
    except MD3Error as exc:
        problem = str(exc)
        for part in PARTS:
            found = find_file(path, f"{part}.md3")
            if found is None:
                missing.append(f"{part}.md3")
                continue
            skin_path = find_file(path, f"{part}_{skin}.skin")
            parts[part] = describe_model(load(found), found, load_skin_file(skin_path) if skin_path else None)
        cfg_path = find_file(path, "animation.cfg")
        cfg = load_animation_cfg(cfg_path) if cfg_path is not None else None
    else:
        parts = {part: describe_model(getattr(player, part), path / f"{part}.md3", player.skins[part])
                 for part in PARTS}
        cfg, notes = player.animations, player.warnings
    animations = describe_animations(cfg) if cfg is not None else None
    return {"player": str(path), "skin": skin, "skins": skin_names(path, "lower"), "parts": parts,
            "missing": missing, "problem": problem, "animations": animations, "warnings": notes}


def _print_model(info: dict[str, Any], indent: str = "") -> None:
    def fmt3(v: list[float]) -> str:
        return "(" + ", ".join(f"{x:.3g}" for x in v) + ")"

    print(f"{indent}frames: {info['frames']} ({info['frame_names']}), tags: {len(info['tags'])} {info['tags']}, "
          f"surfaces: {len(info['surfaces'])}")
    for s in info["surfaces"]:
        print(f"{indent}  {s['name']:16} {s['vertices']:5d} verts {s['triangles']:5d} tris  shaders {s['shaders']}"
              + (f"  wears {s['wears']!r}" if s["shaders"][:1] != [s["wears"]] else "")
              + f"  -> {s['texture'] or 'no texture found'}")
    box = info["vertex_box"]
    print(f"{indent}vertex box {fmt3(box['min'])} .. {fmt3(box['max'])}; frame 0 box "
          f"{fmt3(info['frame0_box']['min'])} .. {fmt3(info['frame0_box']['max'])}")
    for w in info["warnings"]:
        print(f"{indent}warning: {w}")


def _print_animations(cfg: dict[str, Any]) -> None:
    print(f"animation.cfg: {cfg['layout']}, sex {cfg['sex']}, footsteps {cfg['footsteps']}, headoffset "
          f"{cfg['headoffset']}, legs offset {cfg['legs_skip']}; {len(cfg['list'])} animations")
    for name, a in cfg["list"].items():
        extra = (" reversed" if a["reversed"] else "") + (" (copy of TORSO_GESTURE)" if a["copied"] else "")
        print(f"  {name:28} {a['part']:5} {a['first']:4d}-{a['last']:<4d} ({a['count']} frames, "
              f"{a['looping']} loop, {a['fps']:g} fps){extra}")
    if cfg["missing"]:
        print(f"  missing: {', '.join(cfg['missing'])}")
    if cfg["keywords"]:
        print(f"  other keywords: {cfg['keywords']}")


def run_info(args: argparse.Namespace) -> int:
    """Print the description of ``args.path``; exit code 2 (message on stderr) for a bad model or player."""
    try:
        info = describe(args.path, args.skin)
    except MD3Error as exc:
        print(f"popecs md3 info: {args.path}: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    if "file" in info:
        print(f"{info['file']}: {info['bytes']} bytes, name {info['name']!r}")
        _print_model(info)
        return 0
    if "skin_file" in info:
        print(f"{info['skin_file']}: {len(info['surfaces'])} surfaces, tags {info['tags']}")
        for surface, shader in info["surfaces"].items():
            print(f"  {surface:16} {shader}")
        for w in info["warnings"]:
            print(f"warning: {w}")
        return 0
    if "animation_cfg" in info:
        print(f"{info['animation_cfg']}:")
        _print_animations(info["animations"])
        for w in info["animations"]["warnings"]:
            print(f"warning: {w}")
        return 0
    print(f"player {info['player']} (skin {info['skin']!r}; skins: {', '.join(info['skins']) or 'none'})")
    if info["problem"]:
        print(f"not a complete player: {info['problem']}")
    for part, part_info in info["parts"].items():
        print(f"{part}.md3:")
        _print_model(part_info, "  ")
    if info["animations"] is None:
        print("animation.cfg: none")
    else:
        _print_animations(info["animations"])
    for w in info["warnings"]:
        print(f"warning: {w}")
    return 0
