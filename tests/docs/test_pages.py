"""Every code block on the site's pages runs as written (docs/guide.md has its own test, test_guide.py).

Per page, in a fresh folder with ``content`` linked in: python blocks run in
order in one namespace; toml blocks are loaded with ``load_config`` (a block
without ``[game]`` is a fragment, added to a minimal game and loaded, and each
of its keys must take); bash blocks run in a shell whose ``popecs`` and
``python`` are this interpreter with this checkout first. Only blocks marked
``<!-- norun: why -->`` (a window that waits for a player) are skipped.
"""
from __future__ import annotations

import contextlib
import io
import os
import re
import subprocess
import sys
import tomllib
import types
from pathlib import Path

import pytest

from popecs.config.loader import load_config
from popecs.config.reference import toml_value

REPO = Path(__file__).resolve().parents[2]
DOCS = REPO / "docs"
#: pages whose blocks run elsewhere (the guide: tests/docs/test_guide.py; rl.md: tests/envs/test_rl_guide.py)
ELSEWHERE = {"guide.md", "rl.md"}
FENCE = re.compile(r"(?:<!-- norun: (?P<why>[^>]+?) -->\n)?^ *```(?P<lang>[\w{}-]*)(?: [^\n]*)?\n(?P<body>.*?)^ *```",
                   re.S | re.M)
MINIMAL = '[game]\nname = "page"\n\n[world]\nwidth = 40.0\nheight = 20.0\n'
PAGES = sorted(p.relative_to(DOCS).as_posix() for p in DOCS.rglob("*.md")
               if "_build" not in p.parts and "_readme_snippets" not in p.parts and p.name not in ELSEWHERE)


def blocks(page: str) -> list[tuple[str, str, int, str | None]]:
    """(language, body, line, why-not-run) of each fenced block of ``page``, in order."""
    text = (DOCS / page).read_text()
    found = []
    for match in FENCE.finditer(text):
        body = re.sub(r"^ {0,4}", "", match["body"], flags=re.M) if match.group(0).startswith(" ") else match["body"]
        found.append((match["lang"], body, text.count("\n", 0, match.start()) + 1, match["why"]))
    return found


def shell_env(folder: Path) -> dict[str, str]:
    bin_dir = folder / ".bin"
    bin_dir.mkdir()
    for name, args in (("popecs", "-m popecs"), ("python", "")):
        script = bin_dir / name
        script.write_text(f'#!/bin/sh\nexec "{sys.executable}" {args} "$@"\n')
        script.chmod(0o755)
    return dict(os.environ, PATH=f"{bin_dir}{os.pathsep}{os.environ['PATH']}", PYTHONPATH=str(REPO),
                PYTHONDONTWRITEBYTECODE="1")


def check_toml(body: str, folder: Path, where: str) -> None:
    data = tomllib.loads(body)
    whole = "game" in data
    path = folder / "page.toml"
    if whole:
        path.write_text(body)
    else:  # the fragment's tables, merged key by key into a minimal game
        merged = tomllib.loads(MINIMAL)
        for table, values in data.items():
            merged.setdefault(table, {}).update(values)
        path.write_text("".join(f"{key} = {toml_value(value)}\n" for key, value in merged.items()))
    cfg = load_config(path)
    if whole:
        return
    for table, values in data.items():
        if table == "prefabs":
            for name, keys in values.items():
                for key, value in keys.items():
                    got = cfg.prefabs[name][key]
                    if isinstance(value, dict):
                        assert value.items() <= got.items() or key == "sprite", f"{where}: prefabs.{name}.{key}"
                    elif key not in ("edge",):
                        assert got == value, f"{where}: prefabs.{name}.{key} = {got!r}, not {value!r}"
        elif table == "input":
            assert set(values.get("actions", [])) <= set(cfg.actions), where
        elif table in ("camera", "world", "hud", "backdrop"):
            for key, value in values.items():
                assert getattr(cfg, table)[key] == value, f"{where}: [{table}].{key} did not take"


def test_the_pages_have_code_and_few_blocks_are_skipped():
    assert {"systems.md", "collisions.md", "world.md", "saving.md"} <= set(PAGES)
    every = [b for page in PAGES for b in blocks(page)]
    assert sum(1 for b in every if b[0] == "python") >= 10
    skipped = [b for b in every if b[3] is not None]
    assert len(skipped) <= 2 and all(len(b[3]) > 10 for b in skipped)
    langs = {b[0] for b in every}
    assert langs <= {"python", "toml", "bash", "{toctree}", "{include}", "{eval-rst}", "text"}, langs


@pytest.mark.parametrize("page", [p for p in PAGES if any(b[0] in ("python", "toml", "bash") for b in blocks(p))])
def test_the_page_runs_as_written(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "content").symlink_to(REPO / "content")
    env = shell_env(tmp_path)
    module = types.ModuleType("docs_page")  # a real module, so dataclasses defined on a page work
    monkeypatch.setitem(sys.modules, module.__name__, module)
    namespace = module.__dict__
    ran = 0
    for lang, body, line, why in blocks(page):
        where = f"docs/{page}:{line}"
        if why is not None or lang not in ("python", "toml", "bash"):
            continue
        if lang == "python":
            with contextlib.redirect_stdout(io.StringIO()):
                exec(compile(body, where, "exec"), namespace)
        elif lang == "toml":
            check_toml(body, tmp_path, where)
        else:
            proc = subprocess.run(["bash", "-e", "-c", body], cwd=tmp_path, env=env, capture_output=True, text=True,
                                  timeout=300)
            assert proc.returncode == 0, f"{where}: {body}\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}"
        ran += 1
    assert ran
