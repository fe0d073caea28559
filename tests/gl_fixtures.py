"""The headless-OpenGL fixtures the render test folders share: one EGL context, cleared render targets.

A folder's conftest.py takes them with ``from tests.gl_fixtures import gl_context`` and
``make_target = make_target_fixture(width, height)`` (its default target size).
"""
from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

import pytest

BACKGROUND = (0.0, 0.0, 0.0, 1.0)


@pytest.fixture(scope="session")
def gl_context() -> Iterator[Any]:
    """One headless moderngl context for the session (skips when EGL is unavailable)."""
    from popecs.render import RenderContextError, create_headless

    try:
        target = create_headless(8, 8)
    except RenderContextError as exc:
        pytest.skip(f"no headless OpenGL: {exc}")
    yield target.ctx
    target.release()


def make_target_fixture(default_width: int, default_height: int) -> Any:
    """A fixture: a factory of cleared offscreen RenderTargets on the shared context, released after the test."""

    @pytest.fixture
    def make_target(gl_context: Any) -> Iterator[Callable[..., Any]]:
        from popecs.render import RenderTarget

        made: list[Any] = []

        def make(width: int = default_width, height: int = default_height) -> Any:
            target = RenderTarget(gl_context, width, height)
            target.clear(BACKGROUND)
            made.append(target)
            return target

        yield make
        for t in made:
            t.release()

    return make_target
