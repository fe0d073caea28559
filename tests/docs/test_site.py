"""The documentation site builds with warnings as errors, has no broken links, and answers a new user.

The site is built once per session (``python -m popecs.docs``'s own
``build``) into a temporary folder; the tests read its HTML with
html.parser.
"""
from __future__ import annotations

import html
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

from popecs.docs import DocsBuildError, build

REPO = Path(__file__).resolve().parents[2]


class Page(HTMLParser):
    """The links, ids and text of one HTML file."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.links: list[tuple[str, str]] = []  # (attribute, value)
        self.ids: set[str] = set()
        self.text: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for name, value in attrs:
            if value is None:
                continue
            if name == "id":
                self.ids.add(value)
            elif name in ("href", "src") and tag in ("a", "link", "script", "img", "source", "iframe"):
                self.links.append((f"{tag}.{name}", value))

    def handle_data(self, data: str) -> None:
        self.text.append(data)


def read_page(path: Path) -> Page:
    page = Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


@pytest.fixture(scope="session")
def site(tmp_path_factory) -> Path:
    """The built site's folder: ``python -m popecs.docs --out DIR`` once (-W: any warning fails it)."""
    out = tmp_path_factory.mktemp("site") / "html"
    proc = subprocess.run([sys.executable, "-m", "popecs.docs", "--out", str(out)], cwd=REPO,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f"the docs build failed:\n{proc.stderr[-4000:]}"
    assert proc.stdout.strip() == str(out / "index.html"), "python -m popecs.docs prints the index's path"
    assert (out / "index.html").is_file()
    return out


@pytest.fixture(scope="session")
def pages(site) -> dict[Path, Page]:
    return {path: read_page(path) for path in site.rglob("*.html")}


def page_text(site: Path, name: str) -> str:
    return html.unescape(re.sub(r"\s+", " ", "".join(read_page(site / name).text)))


def test_the_index_and_a_page_per_concern_exist(site):
    for name in ("index", "getting-started", "guide", "keys", "world", "systems", "physics", "collisions",
                 "input", "camera", "rendering", "md2", "benchmarks", "saving", "games/ballworld", "games/arena",
                 "config", "api/index", "api/ecs", "api/config"):
        assert (site / f"{name}.html").is_file(), f"the site has no {name}.html"


def test_every_local_link_resolves(site, pages):
    """Every local href/src names a file of the site, and every #anchor an id on that page."""
    broken = []
    for path, page in pages.items():
        for attribute, link in page.links:
            parts = urlsplit(link)
            if parts.scheme in ("http", "https", "mailto") or link.startswith("//"):
                continue
            assert not parts.scheme, f"{path.name}: {attribute} {link!r} has an unexpected scheme"
            target = (path.parent / unquote(parts.path)).resolve() if parts.path else path
            if not target.is_file():
                broken.append(f"{path.relative_to(site)}: {attribute} {link!r}: no file {target}")
                continue
            if parts.fragment and target.suffix == ".html":
                ids = pages[target].ids if target in pages else read_page(target).ids
                if unquote(parts.fragment) not in ids:
                    broken.append(f"{path.relative_to(site)}: {link!r}: no id {parts.fragment!r} on {target.name}")
    assert not broken, "\n".join(broken[:40])
    assert sum(len(p.links) for p in pages.values()) > 500  # the checker saw the site's links


def test_every_cross_reference_on_the_written_pages_resolves(site, pages):
    """A {py:class} or {ref} role that finds no target renders as bare code; on the hand-written pages none may.

    (The API pages are left out: their type hints name numpy and esper types, documented elsewhere.)
    """
    xref = re.compile(r'(<a class="reference internal"[^>]*>)?<code class="xref [^"]*"[^>]*>(.*?)</code>', re.S)
    dangling = [(path.name, re.sub(r"<[^>]+>", "", m[2])) for path in pages
                if path.parent == site or path.parent.name == "games"
                for m in xref.finditer(path.read_text()) if not m[1]]
    assert not dangling, dangling


def test_every_code_block_on_the_site_is_one_the_tests_run(site):
    """Each written page shows exactly the code blocks its source has (which test_pages / test_guide run).

    So an included file (the benchmark results) brings no block that no test runs. Getting started also
    shows the README's two start commands, which .ci/run runs.
    """
    sys.path.insert(0, str(Path(__file__).parent))
    from test_pages import blocks
    for source in sorted((REPO / "docs").rglob("*.md")):
        name = source.relative_to(REPO / "docs").as_posix()
        if "_build" in name or name.startswith(("_readme_snippets", "api/")):
            continue
        shown = (site / name).with_suffix(".html").read_text().count('<div class="highlight-')
        expected = sum(1 for lang, *_ in blocks(name) if lang in ("python", "toml", "bash", "text", ""))
        expected += 2 if name == "getting-started.md" else 0
        assert shown == expected, f"{name}: the site shows {shown} code blocks, the source has {expected}"


def test_the_site_opens_from_disk_without_a_network(pages):
    """Scripts, styles and images are local files: nothing loads from a CDN."""
    remote = [(path.name, link) for path, page in pages.items() for attribute, link in page.links
              if attribute != "a.href" and (urlsplit(link).scheme or link.startswith("//"))]
    assert not remote, remote[:10]


def test_how_do_i_write_a_system(site):
    text = page_text(site, "systems.html")
    assert "How do I write a System?" in text
    assert re.search(r"class \w+\(System\):", text) and "def process(self, dt):" in text
    assert re.search(r"priority = priorities\.\w+", text) and "super().__init__(world)" in text
    assert "game.add_system(" in text
    for constant in ("INPUT", "LISTENERS", "FORCES", "INTEGRATE", "COLLISIONS", "RULES", "LIFECYCLE"):
        assert constant in text
    index = page_text(site, "index.html")
    assert "How do I write a System?" in index


def test_which_keys_does_a_prefab_take(site):
    page = read_page(site / "config.html")
    assert "cfg-prefabs-name" in page.ids
    text = page_text(site, "config.html")
    raw = (site / "config.html").read_text()
    start = raw.index('id="cfg-prefabs-name"')
    section = html.unescape(re.sub(r"<[^>]+>", " ", raw[start:raw.index('id="cfg-', start + 10)]))
    assert "[prefabs.NAME]" in section
    from popecs.config.model import PREFAB
    for key in PREFAB:
        assert re.search(rf"\b{key}\b", section), f"the prefab table lacks {key}"
    assert "density * radius**3" in section and "bounciness" in section
    for table in ("[prefabs.NAME.sprite]", "[prefabs.NAME.health]", '[prefabs.NAME.listener] type = "hopper"',
                  "[game]", "[world]", "[spawners.NAME]", "[[spawn]]", "[input.bindings]"):
        assert table in text, f"the configuration reference has no {table}"
    assert "config.html#cfg-prefabs-name" in (site / "index.html").read_text()


def test_how_do_i_register_a_rule_for_two_kinds(site):
    text = page_text(site, "collisions.html")
    assert "How do I register a rule for two kinds?" in text
    assert re.search(r"collisions\.on\(Player, Coin, pick_up\)", text)
    assert "entity_a" in text and "entity_b" in text and "collides_with" in text
    assert "collisions.handlers" not in text  # the one spelling


def test_getting_started_shows_the_readmes_two_commands(site):
    readme = (REPO / "README.md").read_text()
    first, second = [body.strip() for body in re.findall(r"```bash\n(.*?)```", readme, re.S)[:2]]
    assert first.endswith("&& ballworld") and second.endswith("python -m pytest")
    text = page_text(site, "getting-started.html")
    assert first in text and second in text


def test_the_benchmark_table_and_plot_are_on_the_site(site):
    text = page_text(site, "benchmarks.html")
    results = (REPO / "benchmarks" / "RESULTS.md").read_text()
    first_row = next(line for line in results.splitlines() if line.startswith("| #"))
    cells = [c.strip() for c in first_row.strip("|").split("|")]
    assert all(cell in text for cell in cells), cells
    images = [src for attribute, src in read_page(site / "benchmarks.html").links if attribute == "img.src"]
    plot = next(src for src in images if src.endswith("results.png"))
    assert (site / plot).read_bytes() == (REPO / "benchmarks" / "results.png").read_bytes()


def test_each_game_page_has_a_picture_controls_and_rules(site):
    for game in ("ballworld", "arena"):
        page = read_page(site / "games" / f"{game}.html")
        text = html.unescape("".join(page.text))
        assert "Controls" in text and "Rules" in text
        images = [src for attribute, src in page.links if attribute == "img.src"]
        picture = next(src for src in images if src.endswith(f"{game}.png"))
        committed = (REPO / "docs" / "images" / f"{game}.png").read_bytes()
        assert (site / "games" / picture).resolve().read_bytes() == committed


def test_the_api_reference_covers_every_module(site):
    modules = sorted(".".join(p.relative_to(REPO).with_suffix("").parts) for p in (REPO / "popecs").rglob("*.py")
                     if p.stem != "__main__")
    modules = [m.removesuffix(".__init__") for m in modules]
    ids = set().union(*(read_page(path).ids for path in (site / "api").glob("*.html")))
    missing = [m for m in modules if f"module-{m}" not in ids]
    assert not missing, f"modules without an API page entry (add them to docs/api/): {missing}"
    text = page_text(site, "api/ecs.html")
    assert "popecs.ecs.system.System" in "".join(read_page(site / "api" / "ecs.html").ids) and "process" in text


def test_without_sphinx_the_command_says_what_to_install(monkeypatch, capsys):
    from popecs import docs
    monkeypatch.setitem(sys.modules, "sphinx.cmd.build", None)  # import fails as if Sphinx were absent
    assert docs.main(["--out", "unused"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and 'pip install -e ".[docs]"' in err


def test_a_warning_fails_the_build(tmp_path, monkeypatch):
    from popecs import docs
    broken = tmp_path / "docs"
    broken.mkdir()
    (broken / "conf.py").write_text((REPO / "docs" / "conf.py").read_text().replace(
        "REPO = DOCS.parent", f"REPO = __import__('pathlib').Path({str(REPO)!r})"))
    (broken / "index.md").write_text("# x\n\nA link to {doc}`nowhere`.\n")
    (broken / "_static").mkdir()
    monkeypatch.setattr(docs, "DOCS_DIR", broken)
    with pytest.raises(DocsBuildError, match="sphinx-build failed"):
        build(tmp_path / "out", quiet=True)
