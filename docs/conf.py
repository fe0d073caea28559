"""Sphinx configuration for popecs' documentation site (build it with ``python -m popecs.docs``).

The configuration reference is generated from the schema at build time
(:mod:`popecs.config.reference`, spliced into ``config.md`` where it says
``{config-reference}``), and the API pages are autodoc over the packages, so
neither can drift from the code.
"""
from __future__ import annotations

import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
REPO = DOCS.parent
sys.path.insert(0, str(REPO))

project = "popecs"
author = "popecs contributors"
copyright = "popecs contributors; MIT licence"
release = version = "0.1.0"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "popecs.docs.sphinx_ext",
]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "_readme_snippets", "Thumbs.db", ".DS_Store"]
myst_enable_extensions = ["colon_fence", "deflist"]
myst_heading_anchors = 3

html_theme = "furo"
html_title = "popecs"
html_static_path: list[str] = []  # no static files of our own (an empty folder would not survive a clone)
html_extra_path: list[str] = []
html_copy_source = False
html_show_sourcelink = False

autodoc_default_options = {"members": True, "show-inheritance": True, "ignore-module-all": True}
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_typehints_format = "short"
autodoc_mock_imports: list[str] = []
napoleon_google_docstring = False
napoleon_numpy_docstring = True
nitpicky = False
smartquotes = False  # "--seed" stays two hyphens
