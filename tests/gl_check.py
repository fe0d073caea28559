"""Whether this machine can make a headless OpenGL context: tests that need one skip, saying why, when it can't."""
from __future__ import annotations


def headless_gl_problem() -> str | None:
    """Why no headless (EGL) OpenGL context can be made here, or None when one can."""
    from popecs.render import RenderContextError, create_headless

    try:
        create_headless(8, 8).release()
    except RenderContextError as exc:
        return str(exc)
    return None
