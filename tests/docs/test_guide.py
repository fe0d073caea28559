"""docs/guide.md runs as written: every block, in order, builds the guide's game in a fresh folder and tests it.

Blocks whose first line is ``# path/to/file`` are files to write; other python blocks run here (a
``text`` block right after one is its exact output, less the folder's path); bash blocks run in a
shell with ``popecs`` and ``python`` on the PATH; a toml block without a file line is a fragment,
merged into the game's world.toml and loaded; the one untagged block is the folder's layout, checked
against the folder.
Only blocks marked ``<!-- norun: why -->`` (a window that waits for a player) are skipped.
"""
from __future__ import annotations

import contextlib
import io
import json
import os
import re
import subprocess
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from popecs.config.loader import load_config

REPO = Path(__file__).resolve().parents[2]
GUIDE = REPO / "docs" / "guide.md"
FENCE = re.compile(r"(?:<!-- norun: (?P<why>[^>]+?) -->\n)?^```(?P<lang>\w*)\n(?P<body>.*?)^```", re.S | re.M)
FILE_LINE = re.compile(r"^# (?P<path>[\w./-]+\.(?:py|toml))\n")


@dataclass
class Block:
    """One fenced block of the guide."""

    lang: str
    body: str
    line: int
    norun: str | None

    @property
    def file(self) -> str | None:
        """The file this block is (its first line ``# chase/rules.py``), or None."""
        match = FILE_LINE.match(self.body)
        return match["path"] if match and self.lang in ("python", "toml") else None


def guide_blocks(text: str) -> list[Block]:
    """The fenced blocks of ``text`` in order."""
    return [Block(m["lang"], m["body"], text.count("\n", 0, m.start()) + 1, m["why"]) for m in FENCE.finditer(text)]


BLOCKS = guide_blocks(GUIDE.read_text())


def merge_toml(base: str, fragment: str) -> str:
    """``base`` with each ``key = value`` line of ``fragment``'s tables put in (replacing the same key)."""
    lines = base.splitlines()
    table = None
    for raw in fragment.splitlines():
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith("["):
            table = line
            if table not in (line.strip() for line in lines):
                lines += ["", table]
            continue
        key = line.split("=", 1)[0].strip()
        start = next(i for i, line in enumerate(lines) if line.strip() == table)
        end = next((i for i in range(start + 1, len(lines)) if lines[i].lstrip().startswith("[")), len(lines))
        section = [i for i in range(start + 1, end) if lines[i].split("=", 1)[0].strip() == key]
        if section:
            lines[section[0]] = raw
        else:
            lines.insert(end, raw)
    return "\n".join(lines) + "\n"


def shims(folder: Path) -> dict[str, str]:
    """An environment whose ``popecs`` and ``python`` are this interpreter with this checkout first."""
    bin_dir = folder / ".bin"
    bin_dir.mkdir()
    for name, args in (("popecs", "-m popecs"), ("python", "")):
        script = bin_dir / name
        script.write_text(f'#!/bin/sh\nexec "{sys.executable}" {args} "$@"\n')
        script.chmod(0o755)
    return dict(os.environ, PATH=f"{bin_dir}{os.pathsep}{os.environ['PATH']}",
                PYTHONPATH=f"{REPO}{os.pathsep}{folder}", PYTHONDONTWRITEBYTECODE="1")


def run_bash(body: str, cwd: Path, env: dict[str, str]) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "-e", "-c", body], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)


def test_the_guide_has_its_sections_and_starts_with_popecs_new():
    text = GUIDE.read_text()
    for heading in ("popecs new", "shape of a game folder", "world.toml", "collides_with",
                    "Rules and collision handlers", "InputState", "A System of your own", "pickup", "sound-free rule",
                    "camera", "Running and recording", "A test of your own"):
        assert re.search(rf"^#+ .*{re.escape(heading)}", text, re.M | re.I), f"guide has no section on {heading!r}"
    first = next(b for b in BLOCKS if b.lang == "bash")
    assert first.body.startswith("popecs new chase\n")
    assert "collisions.handlers" not in text and "game.collisions.on(" in text
    assert "from popecs.input import InputState" in text and "../../content" not in text.replace(
        "says `../../content/models/hopper.md2`", "")


def test_the_chaser_works_on_whole_columns():
    chaser = next(b.body for b in BLOCKS if b.file == "chase/chaser.py")
    process = chaser.split("def process(self, dt):", 1)[1]
    assert "for " not in process and "while " not in process  # no per-entity loop
    assert "prefab_rows" in process and "cols.acc[rows] =" in process


def test_only_a_few_blocks_are_not_run_and_each_says_why():
    skipped = [b for b in BLOCKS if b.norun is not None]
    assert len(skipped) <= 2 and all(len(b.norun) > 10 for b in skipped)
    assert {b.lang for b in BLOCKS} <= {"bash", "python", "toml", "text", ""}
    assert sum(1 for b in BLOCKS if b.lang == "") == 1  # the folder layout


def test_the_guide_runs_as_written(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in [m for m in sys.modules if m == "chase" or m.startswith("chase.")]:
        monkeypatch.delitem(sys.modules, name)
    env = shims(tmp_path)
    namespace: dict = {"__name__": "guide"}
    outputs: dict[int, str] = {}
    ran = {"bash": 0, "file": 0, "python": 0, "fragment": 0, "text": 0, "layout": 0}
    previous: Block | None = None
    for block in BLOCKS:
        where = f"docs/guide.md:{block.line}"
        if block.norun is not None:
            previous = block
            continue
        if block.lang == "bash":
            proc = run_bash(block.body, tmp_path, env)
            assert proc.returncode == 0, f"{where}: {block.body}\n{proc.stdout}\n{proc.stderr}"
            outputs[block.line] = proc.stdout
        elif block.file is not None:
            path = tmp_path / block.file
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(block.body)
            if block.lang == "toml":
                tomllib.loads(block.body)
            else:
                compile(block.body, where, "exec")
            ran["file"] += 1
            previous = block
            continue
        elif block.lang == "python":
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                exec(compile(block.body, where, "exec"), namespace)
            outputs[block.line] = out.getvalue()
        elif block.lang == "text":
            assert previous is not None and previous.lang == "python" and previous.file is None, \
                f"{where}: a text block must follow the python block whose output it is"
            printed = outputs[previous.line].replace(f"{tmp_path}{os.sep}", "")  # paths print in full
            assert printed.strip() == block.body.strip(), f"{where}: the output differs"
        elif block.lang == "toml":
            world = tmp_path / "chase" / "world.toml"
            merged = tmp_path / "fragment.toml"
            merged.write_text(merge_toml(world.read_text(), block.body))
            cfg = load_config(merged)
            for table, values in tomllib.loads(block.body).items():
                for key, value in values.items():
                    assert getattr(cfg, table)[key] == value, f"{where}: [{table}].{key} did not take"
        else:  # the folder layout
            names = re.findall(r"^\s+(\S+\.(?:py|toml))\s", block.body, re.M)
            assert names and all((tmp_path / "chase" / n).is_file() for n in names), names
        ran[{"": "layout", "toml": "fragment"}.get(block.lang, block.lang)] += 1
        previous = block
    assert ran["bash"] >= 4 and ran["file"] >= 4 and ran["python"] >= 2 and ran["text"] >= 1 and ran["fragment"] >= 1

    # what the blocks made is the game the guide describes
    run, replay = (json.loads((tmp_path / n).read_text()) for n in ("run.json", "replay.json"))
    assert run["game"] == "chase" and run["frames"] == 120 and {"score", "health", "gems"} <= set(run)
    assert replay["state_digest"] == run["state_digest"]
    assert (tmp_path / "chase.gif").stat().st_size > 0
    pixels = np.asarray(Image.open(tmp_path / "chase.png").convert("RGB")).astype(int)
    r, g, b = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    assert ((r > 150) & (g < 90) & (b < 100)).sum() > 100, "no enemy (red) on the screenshot"
    assert ((r > 200) & (g > 160) & (b < 110)).sum() > 50, "no gem (gold) on the screenshot"
    tests_out = next(out for line, out in outputs.items() if "passed" in out)
    assert "3 passed" in tests_out

    # the reader's own test notices when the chaser stops chasing
    world = tmp_path / "chase" / "world.toml"
    world.write_text(world.read_text().replace("chase_acceleration = 6.0", "chase_acceleration = 0.0"))
    broken = run_bash("python -m pytest chase -q -k chases", tmp_path, env)
    assert broken.returncode == 1 and "1 failed" in broken.stdout, broken.stdout


@pytest.mark.parametrize("fragment, expected", [
    ("[camera]\nzoom = 2.0\nlead = [1.0, 0.0]\n", {"zoom = 2.0", "lead = [1.0, 0.0]", "track = true"}),
    ("[backdrop]\nhills = 3\n", {"[backdrop]", "hills = 3"}),
])
def test_fragments_merge_key_by_key(fragment, expected):
    base = "[game]\nname = \"x\"\n\n[camera]\nzoom = 1.0\ntrack = true\n\n[hud]\nfields = []\n"
    merged = merge_toml(base, fragment)
    assert expected <= {line.strip() for line in merged.splitlines()}
    assert tomllib.loads(merged)["hud"] == {"fields": []}


# -- docs/keys.md ---------------------------------------------------------------------------------------
KEYS = (REPO / "docs" / "keys.md").read_text()


def key_table(section: str) -> dict[tuple[str, ...], tuple[set[str], set[str]]]:
    """The table under ``## section``: actions -> (key names, gamepad names)."""
    body = KEYS.split(f"## {section}\n", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for line in body.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 4 or not cells[0].startswith("`"):
            continue
        names = [set(re.findall(r"`(\w+)`", c)) for c in (cells[0], cells[2], cells[3])]
        rows[tuple(sorted(names[0]))] = (names[1], names[2])
    assert rows, f"docs/keys.md has no table under {section!r}"
    return rows


def bound(cfg, actions) -> tuple[set[str], set[str]]:
    keys = {k for a in actions for k in cfg.key_bindings.keys.get(a, ())}
    buttons = {b for a in actions for b in cfg.key_bindings.buttons.get(a, ())}
    return keys, buttons


@pytest.mark.parametrize("game, moves", [
    ("ballworld", {("left",), ("right",), ("hop", "up")}),
    ("arena", {("left",), ("right",), ("up",), ("down",)}),
    ("dambuilder", {("left",), ("right",), ("up",), ("down",), ("grab",), ("replicate",), ("remove",), ("rotate",)}),
    ("spacewar", {("left",), ("right",), ("up",), ("down",), ("fire",)}),
])
def test_the_keys_page_says_what_each_game_binds(game, moves):
    from popecs.input import COMMAND_ACTIONS
    cfg = load_config(REPO / "games" / game / "world.toml")
    table = key_table(game.title())
    assert set(table) == moves
    commands = key_table("Every game (the runner's keys)")
    assert {a for row in commands for a in row} == set(COMMAND_ACTIONS)
    for actions, listed in {**table, **commands}.items():
        assert listed == bound(cfg, actions), f"docs/keys.md {game} {actions}: {listed} != {bound(cfg, actions)}"
    listener = next(p["listener"] for p in cfg.prefabs.values() if p["listener"])
    if listener["type"] == "hopper":  # the actions the hopper reads are the rows
        read = {listener.get("left_action", "left"), listener.get("right_action", "right"),
                *listener.get("hop_actions", ("hop", "up"))}
        assert read == {a for row in table for a in row}
    else:
        assert listener["type"] in ("scooter", "car", "spaceship")
