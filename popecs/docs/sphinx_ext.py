"""A small Sphinx extension for popecs' site: text generated from the code and the README at build time.

A page with the line ``<!-- config-reference -->`` gets
:func:`popecs.config.reference.reference_markdown` in its place, and one with
``<!-- readme-start-commands -->`` gets the README's first two ``bash``
blocks (the two start-here commands), when Sphinx reads it. Those pages are
rebuilt on every build, so they always show the schema the loader checks
against and the commands the README gives. An API page's line
``<!-- api-modules: popecs.ecs -->`` becomes an ``automodule`` section for
every module of that package, so a new module is documented without anyone
remembering to list it.
"""
from __future__ import annotations

from typing import Any

import re
from pathlib import Path

#: the line a page writes where the generated reference goes
MARKER = "<!-- config-reference -->"
#: the line a page writes where the README's two start-here commands go
README_MARKER = "<!-- readme-start-commands -->"
README = Path(__file__).resolve().parents[2] / "README.md"
#: ``<!-- api-modules: popecs.PACKAGE -->``
API_MARKER = re.compile(r"^<!-- api-modules: (?P<package>popecs(?:\.\w+)*) -->$", re.M)


def package_modules(package: str) -> list[str]:
    """The dotted names of ``package``'s modules (its own .py files, ``__main__`` and ``__init__`` left out)."""
    folder = Path(__file__).resolve().parents[1].joinpath(*package.split(".")[1:])
    if not folder.is_dir():
        raise ValueError(f"api-modules: {package} is not a package of popecs (no folder {folder})")
    return [f"{package}.{p.stem}" for p in sorted(folder.glob("*.py")) if p.stem not in ("__init__", "__main__")]


def api_sections(package: str) -> str:
    """Markdown with a heading and an ``automodule`` block for each module of ``package``."""
    return "\n".join(f"## `{name}`\n\n```{{eval-rst}}\n.. automodule:: {name}\n```\n"
                     for name in package_modules(package))


def readme_start_commands(readme: Path = README) -> list[str]:
    """The README's first two ``bash`` blocks (play, then run the tests), stripped."""
    found = re.findall(r"^```bash\n(.*?)^```", readme.read_text(encoding="utf-8"), re.S | re.M)[:2]
    if len(found) != 2:
        raise ValueError(f"{readme}: expected two ```bash blocks (the start-here commands), found {len(found)}")
    return [body.strip() for body in found]


def _splice_reference(app: Any, docname: str, source: list[str]) -> None:
    if MARKER in source[0]:
        from popecs.config.reference import reference_markdown
        source[0] = source[0].replace(MARKER, reference_markdown(level=2))
    source[0] = API_MARKER.sub(lambda m: api_sections(m["package"]), source[0])
    if README_MARKER in source[0]:
        play, test = readme_start_commands()
        text = f"Play Ballworld:\n\n```bash\n{play}\n```\n\nRun the whole test suite:\n\n```bash\n{test}\n```\n"
        source[0] = source[0].replace(README_MARKER, text)


def _always_reread(app: Any, env: Any, added: set[str], changed: set[str], removed: set[str]) -> list[str]:
    return [name for name in env.found_docs if name in app.config.popecs_generated_pages]


def setup(app: Any) -> dict[str, Any]:
    """Register the reference splice with Sphinx."""
    app.add_config_value("popecs_generated_pages", ["config", "getting-started"], "env")  # -E rereads all anyway
    app.connect("source-read", _splice_reference)
    app.connect("env-get-outdated", _always_reread)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
