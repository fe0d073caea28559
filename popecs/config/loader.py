"""Reading a world configuration: TOML in, a fully checked :class:`GameConfig` out (or one ConfigError)."""
from __future__ import annotations

import dataclasses
import difflib
import importlib
import importlib.resources
import importlib.util
import logging
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any
from collections.abc import Iterable, Mapping

from popecs.config import model as m
from popecs.config.errors import ConfigError
from popecs.config.schema import Field, check_table
from popecs.physics.forces import FORCE_TYPES

if TYPE_CHECKING:
    from popecs.collisions.handlers import Rule


@dataclass
class GameConfig:
    """A checked world configuration: every section with defaults filled and paths resolved."""

    path: Path
    game: dict[str, Any]
    world: dict[str, Any]
    camera: dict[str, Any]
    layers: list[str]
    forces: dict[str, dict[str, Any]]
    prefabs: dict[str, dict[str, Any]]
    spawn: list[dict[str, Any]]
    spawners: dict[str, dict[str, Any]]
    bindings: dict[str, Any]
    hud: dict[str, Any]
    rules: dict[str, Any]
    backdrop: dict[str, Any] = field(default_factory=dict)
    collision: dict[str, Any] = field(default_factory=dict)  # [collision] less its layers: the solver's options
    extra_actions: list[str] = field(default_factory=list)  # the game's own action names ([input].actions)
    events: dict[str, Any] = field(default_factory=dict)  # checked [events]: custom names, contact pairs
    sounds: dict[str, Any] = field(default_factory=dict)  # checked [sounds]: the mixer's settings and "play"
    env: dict[str, Any] = field(default_factory=dict)  # checked [env]: the game as a Gymnasium environment
    rules_module: ModuleType | None = None
    key_bindings: Any = None  # the checked popecs.input.Bindings made from ``bindings``

    @property
    def actions(self) -> tuple[str, ...]:
        """Every action name this game's bindings know (popecs' ACTIONS plus any extra ones)."""
        from popecs.input import ACTIONS
        return tuple(self.key_bindings.actions) if self.key_bindings is not None else ACTIONS

    @property
    def file(self) -> str:
        """The configuration's path as text, for messages."""
        return str(self.path)

    def layer_bits(self, names: list[str], where: str) -> int:
        """The bit mask of the named collision layers."""
        bits = 0
        for name in names:
            if name not in self.layers:
                raise ConfigError(self.file, where, f"unknown collision layer {name!r}; "
                                  f"declared in [collision].layers: {', '.join(self.layers) or '(none)'}")
            bits |= 1 << self.layers.index(name)
        return bits


def _dataclass_fields(cls: type, table: dict[str, Any], file: str, where: str, skip: tuple[str, ...]) -> dict[str, Any]:
    names = [f.name for f in dataclasses.fields(cls) if f.init and not f.name.startswith("_")]
    kwargs = {k: v for k, v in table.items() if k not in skip}
    for key in kwargs:
        if key not in names:
            raise ConfigError(file, f"{where}.{key}",
                              f"unknown key for {cls.__name__}; expected one of: {', '.join(names)}")
    return kwargs


def _force_key(where: str, cls: type, message: str) -> str:
    """The key path a force's error names: ``forces.NAME.KEY`` when the message is about ``Class.KEY``."""
    for key in (f.name for f in dataclasses.fields(cls)):
        if message.startswith(f"{cls.__name__}.{key} ") or message.startswith(f"{cls.__name__}.{key}."):
            return f"{where}.{key}"
    return where


def _check_edge(value: Any, file: str, where: str) -> Any:
    items = [value] if isinstance(value, str) else value
    if not isinstance(items, list) or len(items) not in (1, 2) or not all(isinstance(x, str) for x in items):
        raise ConfigError(file, where,
                          f"must be an edge name or an [x, y] pair of them ({', '.join(m.EDGES)}), got {value!r}")
    for item in items:
        if item not in m.EDGES:
            raise ConfigError(file, where, f"must be one of {', '.join(m.EDGES)}, got {item!r}")
    return value if isinstance(value, str) else tuple(items)


def _check_prefab(name: str, raw: Any, cfg: GameConfig) -> dict[str, Any]:
    file, where = cfg.file, f"prefabs.{name}"
    p = check_table(raw, m.PREFAB, file, where)
    p["edge"] = _check_edge(p["edge"], file, f"{where}.edge")
    for force in p["forces"]:
        if force not in cfg.forces:
            raise ConfigError(file, f"{where}.forces", f"unknown force {force!r}; [forces] declares: "
                              f"{', '.join(cfg.forces) or '(none)'}")
    if cfg.layers:  # declared layers: a prefab is on, and meets, exactly what it names (nothing by default)
        p["layer_bits"] = cfg.layer_bits(p["layer"], f"{where}.layer")
        p["mask_bits"] = cfg.layer_bits(p["collides_with"], f"{where}.collides_with")
    else:  # no layers declared: everything collides with everything
        for key in ("layer", "collides_with"):
            if p[key]:
                cfg.layer_bits(p[key], f"{where}.{key}")  # raises: no layers are declared
        p["layer_bits"], p["mask_bits"] = 1, 0xFFFFFFFF
    for tag_name in p["tags"]:
        if not tag_name.isidentifier():
            raise ConfigError(file, f"{where}.tags", f"tag names must be identifiers, got {tag_name!r}")
    if not p["mass"]:
        _check_mass(p["density"], p["radius"], file, f"{where}.radius")
    if p["health"]:
        p["health"] = h = check_table(p["health"], m.HEALTH, file, f"{where}.health")
        if h["value"] > h["maximum"]:
            raise ConfigError(file, f"{where}.health.value",
                              f"must be <= maximum ({h['maximum']!r}), got {h['value']!r}")
    if p["sprite"]:
        s = check_table(p["sprite"], m.SPRITE, file, f"{where}.sprite")
        for key in ("model", "skin", "image") if s["kind"] != "md3" else ("model", "image"):  # md3: a skin name
            if s[key]:
                s[key] = str(resolve_content(s[key], cfg.path.parent, file, f"{where}.sprite.{key}"))
        if s["kind"] == "md2" and not s["model"]:
            raise ConfigError(file, f"{where}.sprite.model", "is required for kind = \"md2\"")
        if s["kind"] == "md3":
            from popecs.config.md3_sprites import check_md3_sprite
            check_md3_sprite(s, cfg.path.parent, file, f"{where}.sprite")  # player folder, skin, weapon
        if s["kind"] == "polygon" and s["sides"] < 3:
            raise ConfigError(file, f"{where}.sprite.sides", f"must be >= 3 for a polygon, got {s['sides']}")
        from popecs.config.sprites import check_sprite
        p["sprite"] = check_sprite(s, file, f"{where}.sprite")  # composite parts, flipbook grid, rotate
    if p["listener"]:
        from popecs.ecs.validate import ComponentValueError
        from popecs.input.listeners import listener_from_config
        try:
            listener_from_config(p["listener"], "listener")  # checks the type and every setting
        except ComponentValueError as exc:
            raise ConfigError(file, f"{where}.listener", str(exc).removeprefix("listener: ")) from None
        _check_listener_actions(p["listener"], cfg.actions, file, f"{where}.listener")
    return p


#: ``package:path/inside/it`` (a dotted package name of two or more characters, so ``C:/...`` stays a path)
_PACKAGE_REF = re.compile(r"^(?P<package>[A-Za-z_]\w+(?:\.[A-Za-z_]\w*)*):(?P<path>[^:].*)$")


def _listing(folder: Any) -> str:
    """The names in a folder (a Path or an importlib Traversable), for error messages."""
    try:
        names = sorted(item.name + ("/" if item.is_dir() else "") for item in folder.iterdir()
                       if not item.name.startswith((".", "__")))
    except (OSError, AttributeError):
        return "(cannot list it)"
    if len(names) > 12:
        names = [*names[:12], f"... ({len(names) - 12} more)"]
    return ", ".join(names) or "(nothing)"


def resolve_content(ref: str, base: Path, file: str = "", where: str = "") -> Path:
    """The file a configuration's ``model`` / ``skin`` / ``image`` reference names; ConfigError if none.

    Two forms: ``"content:models/hopper.md2"`` is a file inside an importable
    package (here the ``content`` package popecs ships, found with
    :mod:`importlib.resources`, so the reference works from any folder, an
    editable install or site-packages); anything else is a path relative to
    the configuration's folder ``base`` (or absolute).
    """
    match = _PACKAGE_REF.match(ref)
    if match is None:
        path = (base / ref).resolve()
        if not path.is_file():
            parent = path.parent
            there = f"; {parent} has: {_listing(parent)}" if parent.is_dir() else f"; no folder {parent}"
            raise ConfigError(file, where, f"file not found: {path} (from {ref!r}, relative to {base}){there}; "
                              "bundled content is referenced as \"content:models/NAME\"")
        return path
    package, inner = match["package"], match["path"]
    try:
        spec = importlib.util.find_spec(package)
    except (ImportError, ValueError):
        spec = None
    if spec is None or spec.submodule_search_locations is None:
        raise ConfigError(file, where, f"{ref!r} names package {package!r}, which is not an importable package "
                          "(bundled models are \"content:models/NAME\")")
    root = importlib.resources.files(package)
    target = root.joinpath(*inner.split("/"))
    if not target.is_file():
        folder = root.joinpath(*inner.split("/")[:-1])
        there = f"{'/'.join(inner.split('/')[:-1]) or '.'} has: {_listing(folder)}" if folder.is_dir() else \
            f"the package has: {_listing(root)}"
        raise ConfigError(file, where, f"no file {inner!r} in package {package!r} (from {ref!r}); {there}")
    path = Path(str(target))
    if not path.is_file():
        raise ConfigError(file, where, f"{ref!r} is inside a zipped package; install {package!r} unzipped")
    return path.resolve()


def _check_mass(density: float, radius: float, file: str, where: str) -> float:
    """The mass ``density * radius**3``; ConfigError at ``where`` unless it is a finite number > 0."""
    try:
        mass = density * radius ** 3
    except OverflowError:
        mass = float("inf")
    if not (math.isfinite(mass) and mass > 0):
        raise ConfigError(file, where, f"radius {radius!r} with density {density!r} gives mass density * radius**3 = "
                          f"{mass!r}; expected a finite mass > 0 (use a smaller radius or density, or set mass)")
    return mass


def _base_bindings() -> Any:
    """Pop's bindings plus the cursor tools' actions (keys 1 to 5), so a game may rebind those too."""
    from popecs.tools.actions import with_tool_actions
    return with_tool_actions()


def _binding_key(mapping: dict[str, Any], extra: tuple[str, ...] = ()) -> str:
    """The dotted key of the first ``[input.bindings]`` entry that Bindings.from_config refuses."""
    from popecs.input import BindingError, Bindings
    for action, names in mapping.items():
        if action == "gamepad" and isinstance(names, dict):
            for pad_action, pad_names in names.items():
                try:
                    Bindings.from_config({"gamepad": {pad_action: pad_names}}, base=_base_bindings(),
                                         extra_actions=extra)
                except BindingError:
                    return f"input.bindings.gamepad.{pad_action}"
            continue
        try:
            Bindings.from_config({action: names}, base=_base_bindings(), extra_actions=extra)
        except BindingError:
            return f"input.bindings.{action}"
    return "input.bindings"


def _check_bindings(cfg: GameConfig) -> Any:
    """The game's :class:`~popecs.input.Bindings` from ``[input.bindings]``, or a ConfigError naming the entry."""
    from popecs.input import BindingError, Bindings
    extra = tuple(cfg.extra_actions)
    for name in extra:
        if not name.isidentifier():
            raise ConfigError(cfg.file, "input.actions", f"action names must be identifiers, got {name!r}")
    try:
        return Bindings.from_config(cfg.bindings, cfg.file, base=_base_bindings(), extra_actions=extra)
    except BindingError as exc:
        message = str(exc).removeprefix(f"{cfg.file}: ")
        raise ConfigError(cfg.file, _binding_key(cfg.bindings, extra), message) from None


def _check_listener_actions(listener: dict[str, Any], actions: tuple[str, ...], file: str, where: str) -> None:
    """Every ``*_action`` (one name) and ``*_actions`` (a name or a list of names) setting names a known action."""
    for key, value in listener.items():
        if key.endswith("_action"):
            names, single = [value], True
        elif key.endswith("_actions"):
            names, single = ([value] if isinstance(value, str) else value), False
        else:
            continue
        expected = "an action name" if single else "an action name or a list of them"
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            raise ConfigError(file, f"{where}.{key}", f"must be {expected}, got {value!r}; known actions: "
                              f"{', '.join(actions)}")
        for n in names:
            if n not in actions:
                close = difflib.get_close_matches(n, actions, n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                raise ConfigError(file, f"{where}.{key}", f"unknown action {n!r}{hint}; known actions: "
                                  f"{', '.join(actions)}")


def check_hud_fields(cfg: GameConfig, status: dict[str, Any]) -> None:
    """Check ``[hud].fields`` against the keys of a built game's ``status()``; ConfigError ``hud.fields`` otherwise.

    Call it with ``game.status()`` once the game is built (the rules module adds its own fields there).
    """
    for name in cfg.hud["fields"]:
        if name not in status:
            close = difflib.get_close_matches(name, list(status), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ConfigError(cfg.file, "hud.fields", f"unknown field {name!r}{hint}; available: "
                              f"{', '.join(sorted(status))}")


def _prefabs_with(cfg: GameConfig, kind: type) -> list[str] | None:
    """The prefabs whose entities get component type ``kind``, or None when the configuration can't tell.

    Tags (``tag("Coin")``, ``Player``) come from ``tags``; ``Health`` from
    ``health``; ``Score`` and ``Counters`` from ``score = true``. Any other
    component type is added by the rules' own code, which a configuration
    does not know.
    """
    from popecs.ecs.components import _TAGS, Counters, Health, Name, Player, Score
    name = kind.__name__
    if kind is Player or _TAGS.get(name) is kind:
        return [p for p, table in cfg.prefabs.items() if name in table["tags"]]
    if kind is Health:
        return [p for p, table in cfg.prefabs.items() if table["health"]]
    if kind in (Score, Counters):
        return [p for p, table in cfg.prefabs.items() if table["score"]]
    if kind is Name:
        return list(cfg.prefabs)
    return None


def prefabs_meet(cfg: GameConfig, a: str, b: str) -> bool:
    """Whether a prefab ``a`` entity and a prefab ``b`` entity can touch: each one's
    ``collides_with`` names a layer the other is on (the broadphase's ``layers_match``)."""
    pa, pb = cfg.prefabs[a], cfg.prefabs[b]
    return bool(pa["layer_bits"] & pb["mask_bits"]) and bool(pb["layer_bits"] & pa["mask_bits"])


def _what_to_add(cfg: GameConfig, a: str, b: str) -> tuple[str, str]:
    """How to make prefabs ``a`` and ``b`` meet: the first key to change, and every change in words."""
    fixes: list[tuple[str, str]] = []
    for x, y in ((a, b), (b, a)):
        px, py = cfg.prefabs[x], cfg.prefabs[y]
        if not py["layer_bits"] & px["mask_bits"]:
            if py["layer"]:
                fixes.append((f"prefabs.{x}.collides_with", f"add {py['layer'][0]!r} to [prefabs.{x}].collides_with"))
            else:
                fixes.append((f"prefabs.{y}.layer",
                              f"give [prefabs.{y}] a layer (it has none) and add it to [prefabs.{x}].collides_with"))
        if x == y:
            break
    return fixes[0][0], " and ".join(dict.fromkeys(text for _, text in fixes))


def check_collision_rules(cfg: GameConfig, rules: Iterable[Rule]) -> list[str]:
    """Check each collision rule's two kinds against the prefabs: can they ever touch?

    ``rules`` are :class:`~popecs.collisions.handlers.Rule` objects (a game's
    ``collisions.rules``). A rule whose two kinds both have prefabs but no
    prefab of the one meets a prefab of the other (neither ``collides_with``
    names the other's layer) would silently never fire: that is a
    ConfigError naming both kinds, the prefabs and what to add to
    ``collides_with``. A kind no prefab has (only the rules spawn it) can't be
    checked here: that gives a warning, returned as one line per rule.
    """
    warnings: list[str] = []
    seen: set[tuple[type, type]] = set()
    for rule in rules:
        pair = (rule.type_a, rule.type_b)
        if pair in seen:
            continue
        seen.add(pair)
        a_name, b_name = rule.type_a.__name__, rule.type_b.__name__
        handler = getattr(rule.handler, "__name__", repr(rule.handler))
        found_a, found_b = _prefabs_with(cfg, rule.type_a), _prefabs_with(cfg, rule.type_b)
        if found_a is None or found_b is None:
            continue  # a component the rules add themselves: nothing to check against
        missing = [n for n, found in ((a_name, found_a), (b_name, found_b)) if not found]
        if missing:
            warnings.append(f"{cfg.file}: collision rule {a_name} with {b_name} ({handler}): no prefab has "
                            f"{' or '.join(dict.fromkeys(missing))} (in its tags, health or score); it fires only "
                            "for entities the rules spawn themselves, on layers that collide")
            continue
        if any(prefabs_meet(cfg, pa, pb) for pa in found_a for pb in found_b):
            continue
        pa, pb = found_a[0], found_b[0]
        key, fix = _what_to_add(cfg, pa, pb)
        raise ConfigError(cfg.file, key,
                          f"collision rule {a_name} with {b_name} ({handler}) can never fire: no {a_name} prefab "
                          f"({', '.join(found_a)}) collides with a {b_name} prefab ({', '.join(found_b)}); {fix}")
    return warnings


def _load_rules(cfg: GameConfig, raw_rules: dict[str, Any]) -> None:
    module_name = cfg.game["rules"]
    if not module_name:
        if raw_rules:
            raise ConfigError(cfg.file, "rules", "has parameters but [game].rules names no rules module")
        return
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise ConfigError(cfg.file, "game.rules", f"cannot import rules module {module_name!r}: {exc}") from None
    schema: dict[str, Field] = getattr(module, "RULES_SCHEMA", {})
    cfg.rules = check_table(raw_rules, schema, cfg.file, "rules")
    cfg.rules_module = module



def _check_force_targets(cfg: GameConfig) -> list[str]:
    """Warn about a force whose target tag or entity name no prefab gives: a typo would make it do nothing.

    A warning, not an error: rules may give entities tags and names of their own while the game runs.
    Returns the warnings (also logged).
    """
    tags = {t for p in cfg.prefabs.values() for t in p["tags"]}
    warnings = []
    for name, f in cfg.forces.items():
        target = f.get("target", "nearest" if f["type"] == "evade" else "")
        if f["type"] == "evade" or target == "nearest":
            wanted = f.get("tag", "Bullet" if f["type"] == "evade" else "")
            if wanted not in tags:
                close = difflib.get_close_matches(wanted, sorted(tags), n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                warnings.append(f"{cfg.file}: [forces.{name}.tag] no prefab has tag {wanted!r}{hint} (the "
                                f"prefabs' tags: {', '.join(sorted(tags)) or '(none)'}); it acts only on bodies "
                                f"your rules tag so")
        if target == "entity" and f.get("name", "") not in cfg.prefabs:
            close = difflib.get_close_matches(f.get("name", ""), list(cfg.prefabs), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            warnings.append(f"{cfg.file}: [forces.{name}.name] no prefab is called {f.get('name', '')!r}{hint} "
                            f"(entities are named after their prefab: {', '.join(cfg.prefabs) or '(none)'})")
    for line in warnings:
        logging.getLogger("popecs.config").warning(line)
    return warnings


def load_config(path: str | Path, overrides: Mapping[str, Any] | None = None) -> GameConfig:
    """Read and check a world configuration file; raises ConfigError naming file, key and expectation.

    ``overrides`` (``{"rules.grace": 2.0, ...}``) replace keys of the file
    before it is checked (see :mod:`popecs.config.overrides`).
    """
    path = Path(path)
    file = str(path)
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(file, "", "configuration file not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(file, "", f"TOML syntax error: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(file, "", f"cannot read configuration: {exc}") from None
    if overrides:
        from popecs.config.overrides import apply_overrides
        raw = apply_overrides(raw, overrides, file)
    top = check_table(raw, m.TOP, file, "")
    input_table = check_table(top["input"], m.INPUT, file, "input")
    collision = check_table(top["collision"], m.COLLISION, file, "collision")  # layers, then the solver's options
    cfg = GameConfig(
        path=path.resolve(), game=check_table(top["game"], m.GAME, file, "game"),
        world=check_table(top["world"], m.WORLD, file, "world"),
        camera=check_table(top["camera"], m.CAMERA, file, "camera"),
        layers=collision.pop("layers"), collision=collision,
        forces={}, prefabs={}, spawn=[], spawners={},
        bindings=input_table["bindings"], extra_actions=list(input_table["actions"]),
        hud=check_table(top["hud"], m.HUD, file, "hud"), rules={},
        backdrop=check_table(top["backdrop"], m.BACKDROP, file, "backdrop"))
    cfg.key_bindings = _check_bindings(cfg)
    if cfg.backdrop["hills"] < 0 or cfg.backdrop["clouds"] < 0:
        raise ConfigError(file, "backdrop", "hills and clouds must be >= 0")
    if cfg.game["ground"] is not None:
        check_table({"ground": cfg.game["ground"]}, {"ground": Field("color")}, file, "game")
    if len(cfg.layers) > 32 or len(set(cfg.layers)) != len(cfg.layers):
        raise ConfigError(file, "collision.layers", "must be at most 32 distinct names")
    for name, table in top["forces"].items():
        where = f"forces.{name}"
        if not isinstance(table, dict):
            raise ConfigError(file, where, f"must be a table, got {table!r}")
        kind = check_table({"type": table.get("type")}, m.FORCE_COMMON, file, where)["type"]
        kwargs = _dataclass_fields(FORCE_TYPES[kind], table, file, where, skip=("type",))
        try:
            FORCE_TYPES[kind](**{k: tuple(v) if isinstance(v, list) else v for k, v in kwargs.items()})
        except (ValueError, TypeError) as exc:
            raise ConfigError(file, _force_key(where, FORCE_TYPES[kind], str(exc)), str(exc)) from None
        cfg.forces[name] = {"type": kind, **kwargs}
    for name, table in top["prefabs"].items():
        cfg.prefabs[name] = _check_prefab(name, table, cfg)
    from popecs.combat.config import check_armed
    check_armed(cfg)  # weapons name bullet prefabs, so after every prefab
    _check_force_targets(cfg)  # forces name tags and entities, which the prefabs declare
    spawn = top["spawn"]
    if not isinstance(spawn, list):
        raise ConfigError(file, "spawn", "must be an array of tables ([[spawn]] entries)")
    for i, entry in enumerate(spawn):
        s = check_table(entry, m.SPAWN, file, f"spawn[{i}]")
        if s["velocity"] is not None:
            check_table({"velocity": s["velocity"]}, {"velocity": Field("vec2")}, file, f"spawn[{i}]")
        if s["prefab"] not in cfg.prefabs:
            raise ConfigError(file, f"spawn[{i}].prefab",
                              f"unknown prefab {s['prefab']!r}; known: {', '.join(cfg.prefabs)}")
        cfg.spawn.append(s)
    for name, table in top["spawners"].items():
        s = check_table(table, m.SPAWNER, file, f"spawners.{name}")
        if s["prefab"] not in cfg.prefabs:
            raise ConfigError(file, f"spawners.{name}.prefab",
                              f"unknown prefab {s['prefab']!r}; known: {', '.join(cfg.prefabs)}")
        for key in ("x", "y", "vx", "vy"):
            lo, hi = s[key]
            if lo > hi:
                raise ConfigError(file, f"spawners.{name}.{key}", f"must be [min, max] with min <= max, got {s[key]!r}")
        lo, hi = s["radius"]
        if (lo, hi) != (0.0, 0.0):
            if not 0 < lo <= hi:
                raise ConfigError(file, f"spawners.{name}.radius",
                                  f"must be [min, max] with 0 < min <= max, got {s['radius']!r}")
            prefab = cfg.prefabs[s["prefab"]]
            if not prefab["mass"]:
                for r in (lo, hi):
                    _check_mass(prefab["density"], r, file, f"spawners.{name}.radius")
        colors = s["colors"]
        if not isinstance(colors, list):
            raise ConfigError(file, f"spawners.{name}.colors", f"must be a list of colours, got {colors!r}")
        for k, c in enumerate(colors):
            check_table({"color": c}, {"color": Field("color")}, file, f"spawners.{name}.colors[{k}]")
        cfg.spawners[name] = s
    from popecs.audio.config import check_events, check_sounds
    cfg.events = check_events(top["events"], cfg)
    cfg.sounds = check_sounds(top["sounds"], cfg) if top["sounds"] else {}
    _load_rules(cfg, top["rules"])
    from popecs.config.env_table import check_env_table
    cfg.env = check_env_table(top["env"], cfg)
    return cfg
