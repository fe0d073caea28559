"""Rendering: contexts (window or headless), sprite and MD2 batches, HUD, capture.

Everything here is array-driven: renderers take numpy columns (positions,
radii, colours, frame pairs ...) and issue one instanced draw call per batch
kind, so the ECS render system only has to hand its columns over.
"""
from popecs.render.context import (
    GlfwWindow,
    RenderContextError,
    RenderTarget,
    Surface,
    create_context,
    create_headless,
)
from popecs.render.stats import RenderStats

__all__ = [
    "GlfwWindow",
    "RenderContextError",
    "RenderTarget",
    "RenderStats",
    "Surface",
    "create_context",
    "create_headless",
]
