"""`python -m docs.pictures`: the README's pictures, made from the games and tools themselves.

    python -m docs.pictures                       # docs/images/{ballworld,arena,toolkit,md2-hopper}.png at 960x540
    python -m docs.pictures --out /tmp/pics --size 480x270 --seconds 1

Each game runs headless through its own command line (its own world
configuration, camera and renderer) for a few seconds of game time and
saves its last frame: Ballworld with its autopilot, Arena with a scripted
pilot that thrusts and turns (Arena has no bot of its own). The MD2 picture
is `popecs md2 render` of the project's own player model, in its run pose.
Rerun it after anything that changes how the games look, and commit the
images. The PNGs are saved optimised, a few tens of kilobytes each.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import sys
from pathlib import Path
from collections.abc import Callable

#: the repository root (this file is docs/pictures.py)
REPO = Path(__file__).resolve().parent.parent
#: where the pictures go by default
IMAGES = REPO / "docs" / "images"
#: the project's own MD2 model shown (shipped content; the real Quake II models may not be shipped)
MD2_MODEL = REPO / "content" / "models" / "hopper.md2"


def parse_size(text: str) -> tuple[int, int]:
    """'WxH' -> (W, H) for sizes from 64x64 up; ValueError otherwise."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ValueError(f"--size must look like 960x540, got {text!r}") from None
    if w < 64 or h < 64:
        raise ValueError(f"--size must be at least 64x64, got {text!r}")
    return w, h


def _quietly(fn: Callable[[], int]) -> tuple[int, str]:
    """Run ``fn`` with its stdout and stderr kept; returns (exit code, what it printed)."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        code = fn()
    return code, out.getvalue()


def game_picture(name: str, path: Path, size: tuple[int, int], seconds: float) -> Path:
    """A headless run of game ``name`` (ballworld, arena or toolkit) for ``seconds`` of game time; its last frame."""
    from popecs.loop.cli import game_main

    frames = max(1, round(seconds * 60))
    argv = ["--headless", "--autopilot", "--frames", str(frames), "--size", f"{size[0]}x{size[1]}",
            "--screenshot", str(path)]
    if name == "ballworld":
        from games.ballworld import CONFIG
        from games.ballworld.autopilot import autopilot
    elif name == "arena":
        from games.arena import CONFIG
        from games.arena.autopilot import autopilot
    elif name == "toolkit":
        from games.toolkit import CONFIG
        from games.toolkit.autopilot import autopilot
    else:
        raise ValueError(f"no game {name!r}; games: ballworld, arena, toolkit")
    code, printed = _quietly(lambda: game_main(CONFIG, argv, autopilot=autopilot, prog=name))
    if code != 0 or not path.is_file():
        raise RuntimeError(f"{name} run for its picture failed (exit {code}): {printed.strip()}")
    return path


def md2_picture(path: Path, size: tuple[int, int], model: Path = MD2_MODEL, anim: str = "run") -> Path:
    """`popecs md2 render` of ``model`` (first frame of ``anim``) into ``path``."""
    from popecs.cli import main

    side = min(size)
    argv = ["md2", "render", str(model), "-o", str(path), "--size", f"{side}x{side}", "--anim", anim]
    code, printed = _quietly(lambda: main(argv))
    if code != 0 or not path.is_file():
        raise RuntimeError(f"popecs md2 render {model} failed (exit {code}): {printed.strip()}")
    return path


def optimise(path: Path) -> Path:
    """Re-save the PNG at ``path`` as RGB with Pillow's optimiser (smaller, same pixels)."""
    from PIL import Image

    with Image.open(path) as img:
        rgb = img.convert("RGB")
    rgb.save(path, optimize=True)
    return path


def make_pictures(out: Path = IMAGES, size: tuple[int, int] = (960, 540), seconds: float = 4.0) -> list[Path]:
    """Every README picture into ``out``; returns their paths (ballworld, arena, toolkit, md2-hopper)."""
    out.mkdir(parents=True, exist_ok=True)
    made = [game_picture("ballworld", out / "ballworld.png", size, seconds),
            game_picture("arena", out / "arena.png", size, seconds),
            game_picture("toolkit", out / "toolkit.png", size, 3 * seconds),
            md2_picture(out / "md2-hopper.png", size)]
    return [optimise(p) for p in made]


def main(argv: list[str] | None = None) -> int:
    """The command line; 0 when every picture was written, 2 for a bad argument, 1 when a picture failed."""
    p = argparse.ArgumentParser(prog="python -m docs.pictures", description=__doc__.splitlines()[0])
    p.add_argument("--out", default=str(IMAGES), help=f"folder for the PNGs (default {IMAGES.relative_to(REPO)})")
    p.add_argument("--size", default="960x540", help="picture size WxH (default 960x540; the MD2 one is square)")
    p.add_argument("--seconds", type=float, default=4.0, help="game time before each game's picture (default 4)")
    args = p.parse_args(argv)
    try:
        size = parse_size(args.size)
        if not 0 < args.seconds <= 600:
            raise ValueError(f"--seconds must be in (0, 600], got {args.seconds:g}")
    except ValueError as exc:
        print(f"python -m docs.pictures: {exc}", file=sys.stderr)
        return 2
    try:
        for path in make_pictures(Path(args.out), size, args.seconds):
            print(f"wrote {path} ({path.stat().st_size // 1024} KiB)")
    except RuntimeError as exc:
        print(f"python -m docs.pictures: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
