"""`popecs md2 info`: print what an MD2 file holds (header, skins, frames, animations, bounds)."""
from __future__ import annotations

from typing import Any

import argparse
import json
import sys
from pathlib import Path

from popecs.md2.animations import animation_fps
from popecs.md2.errors import MD2Error
from popecs.md2.reader import parse, read_header
from popecs.md2.skins import find_skin


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``info`` sub-command to the ``popecs md2`` sub-parsers."""
    info = commands.add_parser("info", help="print an MD2 file's header, skins, animations and bounds")
    info.add_argument("file", help="the .md2 file")
    info.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    info.set_defaults(func=run_info)


def describe(path: str | Path) -> dict[str, Any]:
    """Everything `info` prints, as a JSON-ready dict; raises MD2Error for a bad file."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise MD2Error(f"cannot read MD2 file {str(path)!r}: {exc.strerror or exc}") from exc
    header = read_header(data)
    model = parse(data)
    lo, hi = model.bounding_box()
    skin = find_skin(path, model)
    return {
        "file": str(path),
        "bytes": len(data),
        "trailing_bytes": len(data) - header["ofs_end"],
        "header": header,
        "skins": model.skins,
        "skin_found": str(skin) if skin is not None else None,
        "frames": model.num_frames,
        "vertices": model.num_vertices,
        "triangles": len(model.triangles),
        "glcmds": {"strips": sum(c.kind == "strip" for c in model.glcmds),
                   "fans": sum(c.kind == "fan" for c in model.glcmds)},
        "animations": {name: {"first": a, "last": b, "frames": b - a + 1, "fps": animation_fps(name)}
                       for name, (a, b) in (model.animations or {}).items()},
        "bounding_box": {"min": [float(x) for x in lo], "max": [float(x) for x in hi]},
        "mean_radius": model.mean_radius(),
    }


def run_info(args: argparse.Namespace) -> int:
    """Print the description of ``args.file``; exit code 2 (message on stderr) for a bad model."""
    try:
        info = describe(args.file)
    except MD2Error as exc:
        print(f"popecs md2 info: {args.file}: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    h = info["header"]
    print(f"{info['file']}: {info['bytes']} bytes ({info['trailing_bytes']} after ofs_end)")
    print("header:")
    for name, value in h.items():
        print(f"  {name:12} {value}")
    print(f"skins: {len(info['skins'])}" + "".join(f"\n  {s}" for s in info["skins"]))
    print(f"skin found beside the model: {info['skin_found'] or 'none (render and view draw it untextured)'}")
    print(f"frames: {info['frames']}, vertices: {info['vertices']}, triangles: {info['triangles']}, "
          f"glcmds: {info['glcmds']['strips']} strips, {info['glcmds']['fans']} fans")
    print(f"animations: {len(info['animations'])}")
    for name, a in info["animations"].items():
        print(f"  {name:20} {a['first']:4d}-{a['last']:<4d} ({a['frames']} frames @ {a['fps']:g} fps)")
    bb = info["bounding_box"]

    def fmt3(v: list[float]) -> str:
        return "(" + ", ".join(f"{x:.3f}" for x in v) + ")"

    print(f"bounding box: min {fmt3(bb['min'])} max {fmt3(bb['max'])}, mean radius {info['mean_radius']:.3f}")
    return 0
