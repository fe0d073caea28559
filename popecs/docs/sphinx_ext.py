"""A small Sphinx extension for popecs' site: the generated configuration reference.

A page with the line ``<!-- config-reference -->`` gets
:func:`popecs.config.reference.reference_markdown` in its place when Sphinx
reads it, and that page is rebuilt on every build, so the reference always
shows the schema the loader checks against.
"""
from __future__ import annotations

from typing import Any

#: the line a page writes where the generated reference goes
MARKER = "<!-- config-reference -->"


def _splice_reference(app: Any, docname: str, source: list[str]) -> None:
    if MARKER in source[0]:
        from popecs.config.reference import reference_markdown
        source[0] = source[0].replace(MARKER, reference_markdown(level=2))


def _always_reread(app: Any, env: Any, added: set[str], changed: set[str], removed: set[str]) -> list[str]:
    return [name for name in env.found_docs if name in app.config.popecs_generated_pages]


def setup(app: Any) -> dict[str, Any]:
    """Register the reference splice with Sphinx."""
    app.add_config_value("popecs_generated_pages", ["config"], "env")
    app.connect("source-read", _splice_reference)
    app.connect("env-get-outdated", _always_reread)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
