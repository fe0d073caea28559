"""`popecs md2 view` (a window playing a model's animations) and `popecs md2 render` (one image, headless).

Both load the model first, so a bad file prints its MD2Error message and
exits with code 2 before any window opens. The model is shown centred,
scaled to unit size, from an orbiting perspective camera.

Viewer keys: Space / N next animation, P previous, 1-9 pick one, Left/Right
and Up/Down orbit (or drag with the mouse), +/- or the wheel zoom, F
fullscreen, F12 screenshot, Esc quit.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from popecs.md2.model import MD2Model
    from popecs.render.md2_renderer import MD2Mesh, MD2Renderer

PROG = "popecs md2"


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``view`` and ``render`` to the ``popecs md2`` sub-parsers."""
    view = commands.add_parser("view", help="open a window that plays an MD2 model's animations")
    view.add_argument("file", help="the .md2 file")
    view.add_argument("--skin", help="skin image (default: the one found beside the model)")
    view.add_argument("--anim", help="animation to start with (default: the first)")
    view.add_argument("--size", default="960x720", help="window size WxH (default 960x720)")
    view.add_argument("--max-frames", type=int, default=0, help=argparse.SUPPRESS)
    view.add_argument("--screenshot", help=argparse.SUPPRESS)
    view.set_defaults(func=run_view)

    render = commands.add_parser("render", help="render one frame of an MD2 model to an image, headless")
    render.add_argument("file", help="the .md2 file")
    render.add_argument("-o", "--output", required=True, help="the image to write: .png, .jpg or .webp")
    render.add_argument("--frame", type=int, default=0, help="frame index (default 0)")
    render.add_argument("--anim", help="render the first frame of this animation instead of --frame")
    render.add_argument("--skin", help="skin image (default: the one found beside the model)")
    render.add_argument("--size", default="512x512", help="image size WxH (default 512x512)")
    render.add_argument("--yaw", type=float, default=30.0, help="orbit angle in degrees (default 30)")
    render.set_defaults(func=run_render)


# -- shared -------------------------------------------------------------------
def parse_size(text: str) -> tuple[int, int]:
    """'WxH' -> (W, H); argparse-style error text otherwise."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ValueError(f"size must look like 640x480, got {text!r}") from None
    if w <= 0 or h <= 0:
        raise ValueError(f"size must be positive, got {text!r}")
    return w, h


def orbit_matrix(yaw: float, pitch: float, distance: float, aspect: float, fov: float = math.pi / 4) -> np.ndarray:
    """Perspective view-projection of a camera orbiting the origin (y up), row-major float32."""
    eye = distance * np.array([math.sin(yaw) * math.cos(pitch), math.sin(pitch), math.cos(yaw) * math.cos(pitch)])
    f = -eye / np.linalg.norm(eye)
    s = np.cross(f, [0.0, 1.0, 0.0])
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = s, u, -f
    view[:3, 3] = -view[:3, :3] @ eye
    near, far = distance * 0.05, distance * 10
    t = 1.0 / math.tan(fov / 2)
    proj = np.zeros((4, 4))
    proj[0, 0], proj[1, 1] = t / aspect, t
    proj[2, 2], proj[2, 3], proj[3, 2] = (far + near) / (near - far), 2 * far * near / (near - far), -1.0
    return (proj @ view).astype(np.float32)


def _load(path: str, command: str) -> MD2Model | None:
    import popecs.md2 as md2

    try:
        return md2.load(path)
    except md2.MD2Error as exc:
        print(f"{PROG} {command}: {path}: {exc}", file=sys.stderr)
        return None


#: the flat light grey an untextured model is drawn in (the lighting still shows its shape)
UNTEXTURED_RGBA = (190, 190, 190, 255)


def pick_skin(skin: str | None, model: MD2Model, model_path: str, command: str) -> str | Path | np.ndarray:
    """The skin to draw with: ``--skin``, else the one popecs.md2.find_skin finds, else an untextured grey.

    When no image beside the model is its skin, one line on stderr says the
    model is drawn untextured (an unrelated image in the folder is never used).
    """
    if skin is not None:
        return skin
    from popecs.md2 import find_skin

    found = find_skin(model_path, model)
    if found is not None:
        return found
    names = ", ".join(model.skins) or "none"
    print(f"{PROG} {command}: {model_path}: no skin found (header names: {names}; nor an image named after "
          f"the model); drawing it untextured", file=sys.stderr)
    return np.full((1, 1, 4), UNTEXTURED_RGBA, dtype=np.uint8)


def skin_arg_problem(skin: str | None, command: str) -> bool:
    """Say on stderr (one line) and return True when the ``--skin`` the user named can't be read.

    A skin found beside the model that turns out broken only warns (the
    model is drawn with a checker); a file named on the command line is an
    error, like every other bad argument.
    """
    if skin is None:
        return False
    from popecs.render.skins import skin_problem

    problem = skin_problem(skin)
    if problem is None:
        return False
    print(f"{PROG} {command}: --skin {skin}: {problem}", file=sys.stderr)
    return True


def _draw_model(renderer: MD2Renderer, mesh: MD2Mesh, matrix: np.ndarray, scale: float, frame_a: npt.ArrayLike,
                frame_b: npt.ArrayLike, blend: npt.ArrayLike) -> None:
    renderer.draw(mesh, matrix, np.zeros((1, 3)), 0.0, scale, frame_a, frame_b, blend)


# -- render --------------------------------------------------------------------
def run_render(args: argparse.Namespace) -> int:
    """Render one frame to ``args.output``; 2 for a bad model, frame, format or size, 1 when no GL context."""
    from popecs.render.animation import AnimationSet
    from popecs.render.capture import screenshot_problem
    from popecs.render.context import RenderContextError, SurfaceSizeError, create_headless
    from popecs.render.md2_renderer import MD2Renderer

    problem = screenshot_problem(args.output)
    if problem:
        print(f"{PROG} render: -o {args.output}: {problem}", file=sys.stderr)
        return 2
    folder = Path(args.output).resolve().parent
    if not folder.is_dir():
        print(f"{PROG} render: -o {args.output}: folder {folder} does not exist", file=sys.stderr)
        return 2
    model = _load(args.file, "render")
    if model is None or skin_arg_problem(args.skin, "render"):
        return 2
    try:
        width, height = parse_size(args.size)
    except ValueError as exc:
        print(f"{PROG} render: {exc}", file=sys.stderr)
        return 2
    frame = args.frame
    if args.anim:
        anims = AnimationSet.for_model(model)
        if args.anim not in anims:
            print(f"{PROG} render: no animation {args.anim!r}; {args.file} has {', '.join(anims.names)}",
                  file=sys.stderr)
            return 2
        frame = anims[args.anim].first
    if not 0 <= frame < model.num_frames:
        print(f"{PROG} render: frame {frame} is out of range: {args.file} has frames 0..{model.num_frames - 1}",
              file=sys.stderr)
        return 2
    try:
        target = create_headless(width, height)
    except SurfaceSizeError as exc:
        print(f"{PROG} render: --size {args.size} is too large: this OpenGL allows at most "
              f"{exc.largest[0]}x{exc.largest[1]}", file=sys.stderr)
        return 2
    except RenderContextError as exc:
        print(f"{PROG} render: {exc}", file=sys.stderr)
        return 1
    renderer = MD2Renderer(target.ctx)
    mesh = renderer.upload(model, skin=pick_skin(args.skin, model, args.file, "render"), model_path=args.file)
    target.clear((0.15, 0.15, 0.2, 1.0))
    scale = 1.0 / max(model.mean_radius(), 1e-6)
    _draw_model(renderer, mesh, orbit_matrix(math.radians(args.yaw), 0.15, 3.0, width / height), scale,
                frame, frame, 0.0)
    out = target.save_image(args.output)
    target.release()
    print(f"wrote {out} ({width}x{height}, frame {frame} '{model.frame_names[frame]}')")
    return 0


# -- view ----------------------------------------------------------------------
class _ViewerState:
    """What the viewer's keys and mouse change: animation, orbit, zoom."""

    def __init__(self, names: list[str], start: int) -> None:
        self.names = names
        self.current = start
        self.elapsed = 0.0
        self.yaw, self.pitch, self.distance = 0.5, 0.15, 3.0
        self.dragging: tuple[float, float] | None = None

    def pick(self, index: int) -> None:
        self.current = index % len(self.names)
        self.elapsed = 0.0


def run_view(args: argparse.Namespace) -> int:
    """Open the viewer window; 2 for a bad model, 1 when no window can be opened."""
    import glfw

    from popecs.render.animation import AnimationSet
    from popecs.render.capture import screenshot, screenshot_problem
    from popecs.render.context import GlfwWindow, RenderContextError, SurfaceSizeError
    from popecs.render.hud import Hud
    from popecs.render.md2_renderer import MD2Renderer

    model = _load(args.file, "view")
    if model is None or skin_arg_problem(args.skin, "view"):
        return 2
    anims = AnimationSet.for_model(model)
    start = 0
    if args.anim:
        if args.anim not in anims:
            print(f"{PROG} view: no animation {args.anim!r}; {args.file} has {', '.join(anims.names)}", file=sys.stderr)
            return 2
        start = anims.index(args.anim)
    if args.screenshot and screenshot_problem(args.screenshot):
        print(f"{PROG} view: --screenshot {args.screenshot}: {screenshot_problem(args.screenshot)}", file=sys.stderr)
        return 2
    try:
        width, height = parse_size(args.size)
        window = GlfwWindow(width, height, f"popecs md2 view: {Path(args.file).name}")
    except SurfaceSizeError as exc:
        print(f"{PROG} view: --size {args.size} is too large: this OpenGL allows at most "
              f"{exc.largest[0]}x{exc.largest[1]}", file=sys.stderr)
        return 2
    except (ValueError, RenderContextError) as exc:
        print(f"{PROG} view: {exc}", file=sys.stderr)
        return 1
    renderer = MD2Renderer(window.ctx)
    mesh = renderer.upload(model, skin=pick_skin(args.skin, model, args.file, "view"), model_path=args.file)
    hud = Hud(window.ctx, renderer.stats, font_size=18)
    state = _ViewerState(anims.names, start)
    scale = 1.0 / max(model.mean_radius(), 1e-6)

    def on_key(key: int, scancode: int, action: int, mods: int) -> None:
        if action not in (glfw.PRESS, glfw.REPEAT):
            return
        step = 0.1
        actions: dict[int, Callable[[], object]] = {
            glfw.KEY_ESCAPE: window.close, glfw.KEY_SPACE: lambda: state.pick(state.current + 1),
            glfw.KEY_N: lambda: state.pick(state.current + 1), glfw.KEY_P: lambda: state.pick(state.current - 1),
            glfw.KEY_F: window.toggle_fullscreen, glfw.KEY_F12: lambda: print(f"saved {screenshot(window)}"),
        }
        if key in actions:
            actions[key]()
        elif glfw.KEY_1 <= key <= glfw.KEY_9:
            state.pick(key - glfw.KEY_1)
        elif key == glfw.KEY_LEFT:
            state.yaw -= step
        elif key == glfw.KEY_RIGHT:
            state.yaw += step
        elif key == glfw.KEY_UP:
            state.pitch = min(state.pitch + step, 1.4)
        elif key == glfw.KEY_DOWN:
            state.pitch = max(state.pitch - step, -1.4)
        elif key in (glfw.KEY_EQUAL, glfw.KEY_KP_ADD):
            state.distance /= 1.1
        elif key in (glfw.KEY_MINUS, glfw.KEY_KP_SUBTRACT):
            state.distance *= 1.1

    window.key_callback = on_key
    attach_orbit_mouse(window, state)

    frames, last = 0, time.perf_counter()
    try:
        while not window.should_close:
            now = time.perf_counter()
            state.elapsed += min(now - last, 0.1)
            last = now
            fa, fb, blend = anims.frames([state.current], [state.elapsed])
            w, h = window.size
            window.clear((0.15, 0.15, 0.2, 1.0))
            renderer.stats.begin_frame()
            matrix = orbit_matrix(state.yaw, state.pitch, state.distance, w / max(h, 1))
            _draw_model(renderer, mesh, matrix, scale, fa, fb, blend)
            anim = anims.animations[state.current]
            hud.set_text("anim", f"{anim.name} ({anim.first}-{anim.last} @ {anim.fps:g} fps)  frame {int(fa[0])}")
            hud.set_text("keys", "Space/N/P/1-9 animation  arrows/drag orbit  +/- zoom  F fullscreen  F12 shot",
                         (10, h - 10), anchor="lb", size=14)
            hud.draw((w, h))
            frames += 1
            if args.max_frames and frames >= args.max_frames:
                if args.screenshot:
                    screenshot(window, args.screenshot)
                window.close()
            window.swap()
            window.poll()
    finally:
        window.release()
    return 0


def attach_orbit_mouse(window: Any, state: Any) -> None:
    """The viewers' mouse: drag to orbit (``state.yaw``/``pitch``), the wheel to move in or out (``distance``).

    ``state`` holds ``dragging`` (the press point, or None), ``yaw``, ``pitch`` and ``distance``; both the
    MD2 and the MD3 viewer use it.
    """
    import glfw

    def on_button(win: Any, button: int, action: int, mods: int) -> None:
        state.dragging = glfw.get_cursor_pos(win) if action == glfw.PRESS else None

    def on_cursor(win: Any, x: float, y: float) -> None:
        if state.dragging is not None:
            px, py = state.dragging
            state.yaw += (x - px) * 0.01
            state.pitch = float(np.clip(state.pitch + (y - py) * 0.01, -1.4, 1.4))
            state.dragging = (x, y)

    def on_scroll(win: Any, dx: float, dy: float) -> None:
        state.distance *= 1.1 ** (-dy)

    glfw.set_mouse_button_callback(window.window, on_button)
    glfw.set_cursor_pos_callback(window.window, on_cursor)
    glfw.set_scroll_callback(window.window, on_scroll)
