"""Where frames are drawn: a glfw window or an offscreen EGL framebuffer.

Both kinds are a :class:`Surface`: they expose the moderngl context
(``surface.ctx``), the framebuffer to draw into (``surface.fbo``), its size,
and read the pixels back top row first. A renderer written against a Surface
draws into either, so tests, benchmarks and screenshots use the same code as
the game window.

When neither can be made, :class:`RenderContextError` says which piece is
missing (no display, no EGL library, glfw failing to initialise ...).
"""
from __future__ import annotations

import logging
import os
import sys
from pathlib import Path
from collections.abc import Callable
from typing import Any

import moderngl
import numpy as np

log = logging.getLogger(__name__)

#: OpenGL version every shader in popecs.render is written against.
GL_VERSION = 330


class RenderContextError(RuntimeError):
    """No OpenGL context could be made; the message names the missing piece."""


class SurfaceSizeError(RenderContextError):
    """A surface bigger than this OpenGL can make; ``largest`` is the (width, height) it allows."""

    def __init__(self, size: tuple[int, int], largest: tuple[int, int]) -> None:
        self.size, self.largest = tuple(size), tuple(largest)
        super().__init__(f"size {size[0]}x{size[1]} is larger than this OpenGL allows "
                         f"(at most {largest[0]}x{largest[1]})")


def max_surface_size(ctx: moderngl.Context) -> tuple[int, int]:
    """The largest (width, height) a framebuffer on ``ctx`` can have.

    The smallest of GL_MAX_RENDERBUFFER_SIZE, GL_MAX_TEXTURE_SIZE and
    GL_MAX_VIEWPORT_DIMS (per axis), as the driver reports them.
    """
    info = ctx.info
    limits = [int(info[k]) for k in ("GL_MAX_RENDERBUFFER_SIZE", "GL_MAX_TEXTURE_SIZE") if info.get(k)]
    side = min(limits) if limits else 16384
    dims = info.get("GL_MAX_VIEWPORT_DIMS") or (side, side)
    return min(side, int(dims[0])), min(side, int(dims[1]))


def check_surface_size(ctx: moderngl.Context, width: int, height: int) -> None:
    """Raise SurfaceSizeError when ``width`` x ``height`` is beyond what ``ctx`` allows."""
    largest = max_surface_size(ctx)
    if width > largest[0] or height > largest[1]:
        raise SurfaceSizeError((width, height), largest)


class Surface:
    """Something to draw into: a moderngl context plus a framebuffer of a size.

    Subclasses set ``ctx`` and ``fbo``. :meth:`use` binds the framebuffer and
    sets the viewport to the whole of it; renderers then draw into whatever
    is bound.
    """

    ctx: moderngl.Context
    fbo: moderngl.Framebuffer

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in pixels of the framebuffer drawn into."""
        return tuple(self.fbo.size)  # type: ignore[return-value]

    def use(self) -> None:
        """Bind this surface's framebuffer and set the viewport to all of it."""
        self.fbo.use()
        w, h = self.size
        self.ctx.viewport = (0, 0, w, h)

    def clear(self, color: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)) -> None:
        """Bind the framebuffer and clear colour and depth."""
        self.use()
        self.fbo.clear(*color, depth=1.0)

    def read_pixels(self) -> np.ndarray:
        """The framebuffer's pixels as an (h, w, 4) uint8 array, top row first."""
        w, h = self.size
        data = self.fbo.read(viewport=(0, 0, w, h), components=4, alignment=1)
        return np.frombuffer(data, dtype=np.uint8).reshape(h, w, 4)[::-1].copy()

    def save_image(self, path: str | os.PathLike[str]) -> Path:
        """Write the framebuffer to ``path`` (.png, .jpg/.jpeg as RGB, .webp) and return the path."""
        from popecs.render.capture import save_image

        return save_image(self.read_pixels(), path)

    save_png = save_image  # the older name: it writes whatever format the extension names

    def release(self) -> None:
        """Free the GL objects this surface owns."""


class RenderTarget(Surface):
    """An offscreen framebuffer (RGBA8 colour + depth) on a headless context."""

    def __init__(self, ctx: moderngl.Context, width: int, height: int, *, owns_context: bool = False) -> None:
        if width <= 0 or height <= 0:
            raise ValueError(f"render target size must be positive, got {width}x{height}")
        self.ctx = ctx
        self._owns_context = owns_context
        check_surface_size(ctx, width, height)
        self._color = ctx.renderbuffer((width, height), components=4)
        self._depth = ctx.depth_renderbuffer((width, height))
        self.fbo = ctx.framebuffer(color_attachments=[self._color], depth_attachment=self._depth)

    def resize(self, width: int, height: int) -> None:
        """Reallocate the framebuffer at a new size (contents are lost)."""
        check_surface_size(self.ctx, width, height)
        self._release_buffers()
        self._color = self.ctx.renderbuffer((width, height), components=4)
        self._depth = self.ctx.depth_renderbuffer((width, height))
        self.fbo = self.ctx.framebuffer(color_attachments=[self._color], depth_attachment=self._depth)

    def _release_buffers(self) -> None:
        self.fbo.release()
        self._color.release()
        self._depth.release()

    def release(self) -> None:
        """Free the framebuffer, and the context when this target made it."""
        self._release_buffers()
        if self._owns_context:
            self.ctx.release()


def create_headless(width: int = 1280, height: int = 720) -> RenderTarget:
    """A headless EGL context with an offscreen framebuffer of the given size.

    Raises RenderContextError when EGL (libEGL, a Mesa driver) is missing,
    and SurfaceSizeError (naming the largest allowed) when the size is too big.
    """
    try:
        ctx = moderngl.create_standalone_context(require=GL_VERSION, backend="egl")  # type: ignore[arg-type]  # moderngl-stubs: **settings: dict
    except Exception as exc:  # moderngl/glcontext raise plain Exceptions here
        raise RenderContextError(
            "could not create a headless OpenGL context through EGL "
            f"(is libEGL with a Mesa driver installed? "
            f"needs OpenGL {GL_VERSION // 100}.{GL_VERSION % 100 // 10}): {exc}"
        ) from exc
    try:
        return RenderTarget(ctx, width, height, owns_context=True)
    except Exception:
        ctx.release()
        raise


def display_available() -> bool:
    """True when a window system is reachable (X11 DISPLAY or Wayland, or not Linux)."""
    if not sys.platform.startswith("linux"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


KeyCallback = Callable[[int, int, int, int], None]


class GlfwWindow(Surface):
    """A glfw window with an OpenGL 3.3 core context, drawn into like any Surface.

    ``key_callback(key, scancode, action, mods)`` receives glfw key events,
    ``mouse_button_callback(button, action, mods)`` mouse buttons and
    ``scroll_callback(dx, dy)`` the wheel (see :class:`popecs.input.GlfwMouse`);
    :meth:`toggle_fullscreen` switches between windowed and the primary
    monitor's video mode. Call :meth:`poll` and :meth:`swap` once a frame.
    """

    def __init__(self, width: int = 1280, height: int = 720, title: str = "popecs", *,
                 vsync: bool = True, resizable: bool = True, visible: bool = True) -> None:
        if not display_available():
            raise RenderContextError("cannot open a window: no display (DISPLAY and WAYLAND_DISPLAY are unset)")
        try:
            import glfw
        except ImportError as exc:
            raise RenderContextError(f"cannot open a window: the glfw package is not installed ({exc})") from exc
        self._glfw = glfw
        if not glfw.init():
            raise RenderContextError(f"cannot open a window: glfw failed to initialise ({_glfw_error(glfw)})")
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
        glfw.window_hint(glfw.RESIZABLE, bool(resizable))
        glfw.window_hint(glfw.VISIBLE, bool(visible))
        self.window = glfw.create_window(int(width), int(height), title, None, None)
        if not self.window:
            msg = _glfw_error(glfw)
            glfw.terminate()
            raise RenderContextError(f"cannot open a {width}x{height} OpenGL 3.3 window: {msg}")
        glfw.make_context_current(self.window)
        glfw.swap_interval(1 if vsync else 0)
        try:
            self.ctx = moderngl.create_context(require=GL_VERSION)
        except Exception as exc:
            glfw.destroy_window(self.window)
            glfw.terminate()
            raise RenderContextError(f"the window's OpenGL context is unusable: {exc}") from exc
        try:
            check_surface_size(self.ctx, int(width), int(height))
        except SurfaceSizeError:
            self.ctx.release()
            glfw.destroy_window(self.window)
            glfw.terminate()
            raise
        self.fbo = self.ctx.detect_framebuffer()
        self.key_callback: KeyCallback | None = None
        self.mouse_button_callback: Callable[[int, int, int], None] | None = None
        self.scroll_callback: Callable[[float, float], None] | None = None
        self._windowed_geometry = (0, 0, int(width), int(height))
        glfw.set_key_callback(self.window, self._on_key)
        glfw.set_mouse_button_callback(self.window, self._on_mouse_button)
        glfw.set_scroll_callback(self.window, self._on_scroll)

    # -- per frame -----------------------------------------------------------
    @property
    def size(self) -> tuple[int, int]:
        """The framebuffer size in pixels (may differ from the window size on HiDPI)."""
        w, h = self._glfw.get_framebuffer_size(self.window)
        return int(w), int(h)

    @property
    def should_close(self) -> bool:
        """True once the user asked to close the window (or :meth:`close` ran)."""
        return bool(self._glfw.window_should_close(self.window))

    def close(self) -> None:
        """Ask the window to close at the end of this frame."""
        self._glfw.set_window_should_close(self.window, True)

    def poll(self) -> None:
        """Process pending window events (keys, resize, close)."""
        self._glfw.poll_events()

    def swap(self) -> None:
        """Show the frame just drawn."""
        self._glfw.swap_buffers(self.window)

    def set_title(self, title: str) -> None:
        """Change the window title (e.g. to show FPS)."""
        self._glfw.set_window_title(self.window, title)

    # -- input and modes -----------------------------------------------------
    def _on_key(self, window: Any, key: int, scancode: int, action: int, mods: int) -> None:
        if self.key_callback is not None:
            self.key_callback(key, scancode, action, mods)

    def _on_mouse_button(self, window: Any, button: int, action: int, mods: int) -> None:
        if self.mouse_button_callback is not None:
            self.mouse_button_callback(button, action, mods)

    def _on_scroll(self, window: Any, dx: float, dy: float) -> None:
        if self.scroll_callback is not None:
            self.scroll_callback(float(dx), float(dy))

    @property
    def fullscreen(self) -> bool:
        """Whether the window currently covers a monitor."""
        return self._glfw.get_window_monitor(self.window) is not None

    def toggle_fullscreen(self) -> None:
        """Switch between windowed and fullscreen on the primary monitor."""
        glfw = self._glfw
        if self.fullscreen:
            x, y, w, h = self._windowed_geometry
            glfw.set_window_monitor(self.window, None, x, y, w, h, 0)
            return
        monitor = glfw.get_primary_monitor()
        if not monitor:
            log.warning("fullscreen unavailable: glfw reports no monitor")
            return
        x, y = glfw.get_window_pos(self.window)
        w, h = glfw.get_window_size(self.window)
        self._windowed_geometry = (x, y, w, h)
        mode = glfw.get_video_mode(monitor)
        glfw.set_window_monitor(self.window, monitor, 0, 0, mode.size.width, mode.size.height, mode.refresh_rate)

    def release(self) -> None:
        """Destroy the window and shut glfw down."""
        if getattr(self, "window", None):
            self.ctx.release()
            self._glfw.destroy_window(self.window)
            self.window = None  # type: ignore[assignment]  # released: the window handle is gone
            self._glfw.terminate()


def _glfw_error(glfw: Any) -> str:
    try:
        code, desc = glfw.get_error()
    except Exception:
        return "no error description"
    if not code:
        return "no error description"
    return desc.decode() if isinstance(desc, bytes) else str(desc)


def create_context(headless: bool | None = None, width: int = 1280, height: int = 720,
                   title: str = "popecs", **window_options: Any) -> Surface:
    """A Surface: a window when ``headless`` is False, offscreen when True.

    With ``headless=None`` a window is opened when a display exists, otherwise
    (or when the window fails) a headless target is made. Raises
    RenderContextError naming what was missing when nothing can be made.
    """
    if headless is True:
        return create_headless(width, height)
    if headless is False:
        return GlfwWindow(width, height, title, **window_options)
    window_error: RenderContextError | None = None
    if display_available():
        try:
            return GlfwWindow(width, height, title, **window_options)
        except RenderContextError as exc:
            window_error = exc
            log.warning("%s; falling back to headless rendering", exc)
    try:
        return create_headless(width, height)
    except RenderContextError as exc:
        why_no_window = str(window_error) if window_error else "no display (DISPLAY and WAYLAND_DISPLAY are unset)"
        raise RenderContextError(f"no OpenGL context at all: window: {why_no_window}; headless: {exc}") from exc
