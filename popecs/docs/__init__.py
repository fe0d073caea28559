"""Build popecs' documentation site: ``python -m popecs.docs [--out DIR]``.

Runs Sphinx on ``docs/`` with warnings as errors (``-W --keep-going``) into
static HTML that opens from disk, and prints the index's path.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

#: the folder with conf.py and the pages
DOCS_DIR = Path(__file__).resolve().parents[2] / "docs"
#: where the site goes unless --out says otherwise
DEFAULT_OUT = DOCS_DIR / "_build" / "html"


def build(out: Path = DEFAULT_OUT, *, quiet: bool = True) -> Path:
    """Build the HTML site into ``out``; returns the index path. Raises :class:`DocsBuildError` on any warning.

    Every page is read afresh each time (``-E``): the API pages come from the
    modules' docstrings, which Sphinx does not watch, so an incremental build
    could show yesterday's API.
    """
    try:
        from sphinx.cmd.build import build_main
    except ImportError:
        raise DocsBuildError("Sphinx is not installed; install the docs extra: pip install -e \".[docs]\"") from None
    if not (DOCS_DIR / "conf.py").is_file():
        raise DocsBuildError(f"no docs/conf.py at {DOCS_DIR}; run from a popecs checkout")
    out = Path(out)
    args = ["-W", "--keep-going", "-E", "-b", "html", "-d", str(out.parent / ".doctrees" / out.name)]
    if quiet:
        args.append("-q")
    status = build_main([*args, str(DOCS_DIR), str(out)])
    if status != 0:
        raise DocsBuildError(f"sphinx-build failed (exit {status}): see the warnings above")
    return out / "index.html"


class DocsBuildError(RuntimeError):
    """The documentation did not build (Sphinx missing, or a warning under -W)."""


def main(argv: list[str] | None = None) -> int:
    """The command line: build the site and print where its index is; exit 1 if the build warned, 2 if it can't run."""
    parser = argparse.ArgumentParser(prog="python -m popecs.docs", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"output folder (default: {DEFAULT_OUT})")
    parser.add_argument("--verbose", action="store_true", help="show Sphinx's progress")
    args = parser.parse_args(argv)
    try:
        index = build(args.out, quiet=not args.verbose)
    except DocsBuildError as exc:
        print(f"popecs.docs: {exc}", file=sys.stderr)
        return 2 if "not installed" in str(exc) or "no docs/conf.py" in str(exc) else 1
    print(index)
    return 0
