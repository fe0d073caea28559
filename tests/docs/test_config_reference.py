"""The configuration reference agrees with the loader, both ways.

The reference is the Markdown that :mod:`popecs.config.reference` makes and
the site shows. These tests read it back as a reader would (table headings
and rows), then: every key the loader knows (walked from the schema here,
not from the generator) has a row with a meaning; and every documented row
is accepted by :func:`popecs.config.loader.load_config` (its default or an
example, and each allowed value), while a key no row documents is refused.
"""
from __future__ import annotations

import copy
import dataclasses
import re
import tempfile
import tomllib
from pathlib import Path
from typing import Any

import pytest

from popecs.config import model as m
from popecs.config.errors import ConfigError
from popecs.config.loader import load_config
from popecs.config.reference import BUNDLED_RULES, reference_markdown, toml_value
from popecs.render.md3_shapes import write_box_player

#: a complete MD3 player folder made from numbers (kind = "md3" needs one; no third-party files)
BOXMAN = write_box_player(Path(tempfile.mkdtemp(prefix="popecs-boxman-")) / "boxman")

HEADING = re.compile(r"^## `(?P<table>.+)`$", re.M)


def parse_reference(text: str) -> dict[str, dict[str, dict[str, str]]]:
    """heading -> key -> {type, default, allowed, meaning}, read from the Markdown tables."""
    tables: dict[str, dict[str, dict[str, str]]] = {}
    sections = HEADING.split(text)
    for heading, body in zip(sections[1::2], sections[2::2], strict=True):
        rows: dict[str, dict[str, str]] = {}
        for line in body.splitlines():
            if not line.startswith("| `"):
                continue
            cells = [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
            assert len(cells) == 5, f"{heading}: a row without 5 cells: {line}"
            key = cells[0].strip("`")
            rows[key] = dict(zip(("type", "default", "allowed", "meaning"), cells[1:], strict=True))
        assert rows, f"the reference's table {heading!r} has no rows"
        tables[heading] = rows
    return tables


def variant(path: str, key: str, value: str) -> str:
    return f"[{path}] {key} = {toml_value(value)}"


def schema_keys() -> dict[str, set[str]]:
    """What the loader knows, walked from the schema and the types it passes settings to: heading -> keys."""
    from popecs.input import ACTIONS, LISTENER_TYPES
    from popecs.tools.actions import TOOL_KEYS
    from popecs.input.listeners import _RUNNING_STATE
    from popecs.physics.forces import FORCE_TYPES
    import importlib
    known = {
        "top level": set(m.TOP), "[game]": set(m.GAME), "[world]": set(m.WORLD), "[camera]": set(m.CAMERA),
        "[collision]": set(m.COLLISION), "[forces.NAME]": set(m.FORCE_COMMON), "[prefabs.NAME]": set(m.PREFAB),
        "[prefabs.NAME.health]": set(m.HEALTH), "[prefabs.NAME.sprite]": set(m.SPRITE), "[[spawn]]": set(m.SPAWN),
        "[[prefabs.NAME.sprite.parts]]": set(m.SPRITE_PART),
        "[prefabs.NAME.armed]": set(m.ARMED),
        "[spawners.NAME]": set(m.SPAWNER), "[input]": set(m.INPUT), "[hud]": set(m.HUD),
        "[backdrop]": set(m.BACKDROP), "[input.bindings]": set(ACTIONS) | set(TOOL_KEYS),
        "[input.bindings.gamepad]": set(ACTIONS) | set(TOOL_KEYS),
        "[events]": set(m.EVENTS), "[sounds]": set(m.SOUNDS), "[sounds.EVENT]": set(m.SOUND),
        "[env]": set(m.ENV),
    }
    for kind, cls in FORCE_TYPES.items():
        known[variant("forces.NAME", "type", kind)] = {"type"} | {
            f.name for f in dataclasses.fields(cls) if f.init and not f.name.startswith("_")}
    for kind, cls in LISTENER_TYPES.items():
        known[variant("prefabs.NAME.listener", "type", kind)] = {"type"} | {
            f.name for f in dataclasses.fields(cls) if f.name not in _RUNNING_STATE}
    for module in BUNDLED_RULES:
        known[variant("rules", "game.rules", module)] = set(importlib.import_module(module).RULES_SCHEMA)
    return known


def undocumented(tables: dict[str, dict[str, dict[str, str]]]) -> list[str]:
    """Every schema key with no row, or a row without a meaning, as ``heading key``."""
    missing = []
    for heading, keys in schema_keys().items():
        rows = tables.get(heading, {})
        for key in sorted(keys):
            if key not in rows:
                missing.append(f"{heading} {key}: no row")
            elif rows[key]["meaning"] in ("", "(undocumented)"):
                missing.append(f"{heading} {key}: no meaning")
    return missing


REFERENCE = parse_reference(reference_markdown())


def test_every_key_the_loader_knows_is_documented_with_a_meaning():
    problems = undocumented(REFERENCE)
    assert not problems, problems


def test_every_documented_table_is_one_the_loader_knows():
    assert set(REFERENCE) == set(schema_keys())
    for heading, rows in REFERENCE.items():
        assert set(rows) == schema_keys()[heading], heading


def test_a_key_added_without_docs_is_caught(monkeypatch):
    monkeypatch.setitem(m.PREFAB, "glow", m.Field("unit", 0.5))
    monkeypatch.setitem(m.LISTENER_SETTINGS_DOC, "arrow", {k: v for k, v in m.LISTENER_SETTINGS_DOC["arrow"].items()
                                                           if k != "face"})
    problems = undocumented(parse_reference(reference_markdown()))
    assert "[prefabs.NAME] glow: no meaning" in problems
    assert '[prefabs.NAME.listener] type = "arrow" face: no meaning' in problems


def test_every_table_field_has_its_own_section():
    """A key whose value is a table (prefab ``sprite``, ``[input].bindings``) is documented as a table too."""
    paths = {h.split("]")[0].strip("[") for h in REFERENCE if h != "top level"}
    tables = {"": m.TOP, "prefabs.NAME": m.PREFAB, "input": m.INPUT}
    for path, schema in tables.items():
        for key, field in schema.items():
            if field.kind == "table" or key == "spawn":
                sub = f"{path}.{key}" if path else key
                assert {sub, f"{sub}.NAME", f"[{sub}"} & paths, f"no section for the table {sub}"


# -- every documented row is accepted ------------------------------------------------------------------

#: values for rows whose default is "required" or "absent" (a new required key needs an example here)
EXAMPLES: dict[tuple[str, str], Any] = {
    ("top level", "game"): {"name": "ref"},
    ("top level", "world"): {"width": 10.0, "height": 8.0},
    ("[game]", "name"): "ref",
    ("[game]", "ground"): [0.2, 0.3, 0.2],
    ("[world]", "width"): 10.0,
    ("[world]", "height"): 8.0,
    ("[forces.NAME]", "type"): "gravity",
    ("[prefabs.NAME]", "mass"): 2.0,
    ("[[spawn]]", "prefab"): "p",
    ("[[spawn]]", "velocity"): [1.0, 0.0],
    ("[spawners.NAME]", "prefab"): "p",
    ('[prefabs.NAME.listener] type = "hopper"', "ground"): 0.0,
    ("[sounds.EVENT]", "sound"): "content:sounds/hop.wav",
    ("[prefabs.NAME.sprite]", "rotate"): True,
    ("[prefabs.NAME.sprite]", "parts"): [],
    ("[[prefabs.NAME.sprite.parts]]", "shape"): "circle",
    ("[[prefabs.NAME.sprite.parts]]", "color"): [1.0, 0.5, 0.0],
    ("[prefabs.NAME.armed]", "bullet"): "shot",
}
#: what else a value needs to be valid: (heading, key, value) -> other keys of the same table
COMPANIONS: dict[tuple[str, str, Any], dict[str, Any]] = {
    ("[prefabs.NAME.sprite]", "kind", "md2"): {"model": "content:models/hopper.md2"},
    ("[prefabs.NAME.sprite]", "kind", "md3"): {"player": str(BOXMAN)},
    ("[prefabs.NAME.sprite]", "kind", "polygon"): {"sides": 5},
    ("[prefabs.NAME.sprite]", "kind", "texture"): {"image": "content:models/hopper.pcx"},
    **{(f'[forces.NAME] type = "{kind}"', "target", "nearest"): {"tag": "Rock"}
       for kind in ("seek", "spring", "object_gravity")},
    **{(f'[forces.NAME] type = "{kind}"', "target", "entity"): {"name": "sun"}
       for kind in ("seek", "spring", "object_gravity")},
    ("[prefabs.NAME.sprite]", "kind", "composite"): {"parts": [{"shape": "circle"}]},
    ("[prefabs.NAME.sprite]", "kind", "image"): {"image": "content:models/coin_sheet.png", "frame": [32, 32]},
    ("[prefabs.NAME.armed]", "kind", "missile"): {"target": "Target"},
    ("[prefabs.NAME.armed]", "aim", "nearest"): {"target": "Target"},
}


def place(heading: str, key: str, value: Any, companions: dict[str, Any] | None = None) -> dict[str, Any]:
    """A whole configuration with ``key = value`` in the table ``heading`` names (and nothing else unusual)."""
    cfg: dict[str, Any] = {"game": {"name": "ref"}, "world": {"width": 10.0, "height": 8.0}}
    extra = dict(companions or {})
    match = re.match(r"^\[(?P<path>[^\]]+)\] (?P<sel>[\w.]+) = \"(?P<val>[^\"]+)\"$", heading)
    if heading == "top level":
        if key not in cfg:
            cfg[key] = value
        return cfg
    if match:  # a variant table: its selecting key goes with it
        path, sel, val = match["path"], match["sel"], match["val"]
        if sel == "game.rules":
            cfg["game"]["rules"] = val
        else:
            extra[sel] = val
    else:
        path = heading.strip("[]")
    table = {**extra, key: value}
    if path == "prefabs.NAME.sprite.parts":  # one part of a composite sprite (a shape unless the row is the shape)
        cfg["prefabs"] = {"p": {"sprite": {"kind": "composite", "parts": [{"shape": "ring", **table}]}}}
    elif path == "spawn":
        cfg["prefabs"] = {"p": {}}
        cfg["spawn"] = [{"prefab": "p", **table}]
    elif path.startswith("prefabs.NAME"):
        sub = path.removeprefix("prefabs.NAME").lstrip(".")
        cfg["prefabs"] = {"p": {sub: table} if sub else table}
        if sub == "armed":  # a weapon names its bullet prefab (and maybe a target tag): give it both
            cfg["prefabs"] = {"p": {"armed": {"bullet": "shot", **table}}, "shot": {"tags": ["Target"]}}
    elif path == "spawners.NAME":
        cfg["prefabs"] = {"p": {}}
        cfg["spawners"] = {"s": {"prefab": "p", **table}}
    elif path == "forces.NAME":
        cfg["forces"] = {"f": {"type": "gravity", **table}}
    elif path == "sounds.EVENT":
        cfg["sounds"] = {"hop": {"sound": "content:sounds/hop.wav", **table}}
    elif path.startswith("input.bindings"):
        cfg["input"] = {"bindings": {"gamepad": table} if path.endswith("gamepad") else table}
    elif path in ("game", "world"):
        cfg[path].update(table)
    else:
        cfg[path] = table
    return cfg


def toml_document(cfg: dict[str, Any]) -> str:
    return "".join(f"{key} = {toml_value(value)}\n" for key, value in cfg.items())


def load(tmp_path: Path, cfg: dict[str, Any]):
    path = tmp_path / "world.toml"
    path.write_text(toml_document(cfg))
    return load_config(path)


def documented_value(heading: str, key: str, row: dict[str, str]) -> Any:
    """The row's default when it is a value (in backticks), else its one allowed value, else its example."""
    default = row["default"]
    if default.startswith("`") and default.endswith("`"):
        return tomllib.loads(f"v = {default.strip('`')}")["v"]
    allowed = allowed_values(row)
    if len(allowed) == 1:
        return allowed[0]
    assert (heading, key) in EXAMPLES, f"{heading} {key} has no value as default ({default}): add one to EXAMPLES"
    return EXAMPLES[(heading, key)]


def allowed_values(row: dict[str, str]) -> list[Any]:
    return [tomllib.loads(f"v = {a}")["v"] for a in re.findall(r"`([^`]+)`", row["allowed"])]


ROWS = [(heading, key, row) for heading, rows in REFERENCE.items() for key, row in rows.items()]


@pytest.mark.parametrize("heading, key, row", ROWS, ids=[f"{h} {k}" for h, k, _ in ROWS])
def test_each_documented_key_is_accepted(tmp_path, heading, key, row):
    value = documented_value(heading, key, row)
    load(tmp_path, place(heading, key, value))
    for choice in allowed_values(row):
        load(tmp_path, place(heading, key, choice, COMPANIONS.get((heading, key, choice))))
    if allowed_values(row) and heading != "[input.bindings]":
        with pytest.raises(ConfigError):
            load(tmp_path, place(heading, key, "surely-not-allowed"))


@pytest.mark.parametrize("heading", sorted(REFERENCE))
def test_a_key_no_row_documents_is_refused(tmp_path, heading):
    cfg = place(heading, "not_a_documented_key", 1)
    with pytest.raises(ConfigError, match="not_a_documented_key"):
        load(tmp_path, cfg)


def test_the_example_values_are_taken(tmp_path):
    """A few rows, checked to land where the reference says (not merely to load)."""
    cfg = load(tmp_path, place("[prefabs.NAME.sprite]", "kind", "polygon", {"sides": 5}))
    assert cfg.prefabs["p"]["sprite"] == {**cfg.prefabs["p"]["sprite"], "kind": "polygon", "sides": 5}
    cfg = load(tmp_path, place('[prefabs.NAME.listener] type = "arrow"', "mode", "accelerate"))
    assert cfg.prefabs["p"]["listener"] == {"type": "arrow", "mode": "accelerate"}
    cfg = load(tmp_path, place("[input.bindings]", "left", ["J"]))
    assert cfg.key_bindings.keys["left"] == ("J",)
    cfg = load(tmp_path, place('[forces.NAME] type = "drag"', "wind", [1.0, 0.0]))
    assert cfg.forces["f"] == {"type": "drag", "wind": [1.0, 0.0]}
    cfg = load(tmp_path, place('[rules] game.rules = "games.arena.rules"', "gem_score", 3))
    assert cfg.rules["gem_score"] == 3


def test_defaults_in_the_reference_are_the_loaders(tmp_path):
    cfg = load(tmp_path, place("[prefabs.NAME]", "radius", 0.5))
    prefab = cfg.prefabs["p"]
    for key, row in REFERENCE["[prefabs.NAME]"].items():
        if key == "mass":
            assert prefab["mass"] == 0.0  # the loader's "work it out": density * radius**3
            continue
        assert copy.deepcopy(prefab[key]) == documented_value("[prefabs.NAME]", key, row), key
