"""The configuration reference, generated from the schema the loader checks against.

:func:`reference_tables` walks every table a world configuration may have
(the :class:`~popecs.config.schema.Field` tables of :mod:`popecs.config.model`,
each force type's and listener type's settings, the input actions, and the
``[rules]`` schemas of the bundled games) and :func:`reference_markdown`
renders them as Markdown tables: key, type, default, allowed values and
meaning. The documentation site splices that text into its configuration
page at build time, so the reference cannot disagree with the loader.
"""
from __future__ import annotations

import dataclasses
import importlib
import json
import math
import re
from dataclasses import dataclass
from typing import Any

from popecs.config import model as m
from popecs.config.schema import _CHECKS, Field

#: the type of ``"any"`` keys, which the loader checks by hand (table path, key) -> words
ANY_TYPES: dict[tuple[str, str], str] = {
    ("", "spawn"): "an array of tables ([[spawn]] entries)",
    ("game", "ground"): "a colour [r, g, b] or [r, g, b, a], or absent",
    ("prefabs.NAME", "edge"): "an edge name, or an [x, y] pair of them",
    ("spawn", "velocity"): "a pair of numbers like [1.0, 2.0], or absent",
    ("spawners.NAME", "colors"): "a list of colours",
    ("prefabs.NAME.sprite", "parts"): "an array of part tables",
    ("prefabs.NAME.sprite", "rotate"): "true or false, or absent",
    ("prefabs.NAME.sprite.parts", "color"): "a colour [r, g, b] or [r, g, b, a], or absent",
}

#: tables written as arrays of tables (``[[spawn]]``, a composite sprite's parts)
ARRAY_TABLES: tuple[str, ...] = ("spawn", "prefabs.NAME.sprite.parts")

#: allowed values of ``"any"`` keys whose values come from a fixed set
ANY_CHOICES: dict[tuple[str, str], tuple[str, ...]] = {("prefabs.NAME", "edge"): m.EDGES}

#: defaults that are not a value the key accepts but stand for one worked out from others: (table path, key) -> words
DERIVED_DEFAULTS: dict[tuple[str, str], str] = {("prefabs.NAME", "mass"): "density * radius**3"}

#: bundled games whose [rules] schemas the reference lists
BUNDLED_RULES: tuple[str, ...] = ("games.ballworld.rules", "games.arena.rules", "games.picknpop.rules",
                                  "games.dambuilder.rules", "games.spacewar.rules", "games.worms.rules",
                                  "games.toolkit.rules", "games.airhockey.rules")


@dataclass(frozen=True)
class KeyDoc:
    """One documented key: its name, type in words, default (a TOML value, or words), allowed values, meaning."""

    key: str
    type: str
    default: str
    allowed: tuple[str, ...]
    meaning: str
    required: bool = False

    @property
    def is_words(self) -> bool:
        """Whether ``default`` is words (required, absent, worked out from other keys) rather than a TOML value."""
        return self.required or self.default == "absent" or self.default in DERIVED_DEFAULTS.values()


@dataclass(frozen=True)
class TableDoc:
    """One table of the configuration: its path (``prefabs.NAME.sprite``), the variant it applies to, its keys."""

    path: str
    intro: str
    keys: tuple[KeyDoc, ...]
    #: for tables whose keys depend on a type: the selecting key and value, such as ``("type", "gravity")``
    variant: tuple[str, str] | None = None

    @property
    def heading(self) -> str:
        """The table as a TOML header, with its variant: ``[forces.NAME] type = "drag"``."""
        if self.path in ARRAY_TABLES:
            head = f"[[{self.path}]]"
        elif self.path == "":
            head = "top level"
        else:
            head = f"[{self.path}]"
        if self.variant is not None:
            head += f" {self.variant[0]} = {toml_value(self.variant[1])}"
        return head

    @property
    def anchor(self) -> str:
        """A stable HTML id for the table's section."""
        name = self.path or "top"
        if self.variant is not None:
            name += f"-{self.variant[1]}"
        return "cfg-" + name.replace(".", "-").replace("_", "-").lower()


def toml_value(value: Any) -> str:
    """``value`` written as TOML (strings quoted, ``inf``, lists and inline tables)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, float):
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(f"toml_value: cannot write {type(value).__name__} {value!r} as TOML")


#: the type in words of a number kind when it has bounds of its own (the bounds then say the rest)
_BOUNDED_NOUNS = {"number": "a number", "positive": "a number", "nonneg": "a number", "nonneg_inf": "a number",
                  "unit": "a number", "int": "an integer", "vec2": "a pair of numbers, each"}


def _number(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else f"{x:g}"


def _type_words(field: Field) -> str:
    """The type in words: the checker's own phrase, or with bounds ``an integer from 0 to 1000000``."""
    if (field.low is None and field.high is None) or field.kind not in _BOUNDED_NOUNS:
        return _CHECKS[field.kind][1]
    noun = _BOUNDED_NOUNS[field.kind]
    if field.low is not None and field.high is not None:
        return f"{noun} from {_number(field.low)} to {_number(field.high)}"
    if field.low is not None:
        return f"{noun} >= {_number(field.low)}"
    assert field.high is not None  # the first test returned when both are None
    return f"{noun} <= {_number(field.high)}"


def field_doc(table: str, key: str, field: Field) -> KeyDoc:
    """The documentation of one schema Field of ``table``."""
    kind = ANY_TYPES.get((table, key), "anything (see its meaning)") if field.kind == "any" else _type_words(field)
    if field.required:
        default = "required"
    elif (table, key) in DERIVED_DEFAULTS:
        default = DERIVED_DEFAULTS[(table, key)]
    elif field.default is None:
        default = "absent"
    elif field.kind == "table" and field.default == {}:
        default = "{}"
    else:
        default = toml_value(field.default)
    allowed = field.choices or ANY_CHOICES.get((table, key), ())
    return KeyDoc(key, kind, default, tuple(allowed), field.doc, field.required)


def _fields_table(path: str, schema: dict[str, Field], intro: str, variant: tuple[str, str] | None = None) -> TableDoc:
    return TableDoc(path, intro, tuple(field_doc(path, k, f) for k, f in schema.items()), variant)


def _dataclass_type(default: Any) -> str:
    """The type in words of a force or listener setting, from its default."""
    if isinstance(default, bool):
        return "true or false"
    if isinstance(default, (int, float)):
        return "a number"
    if isinstance(default, str):
        return "a string"
    if isinstance(default, tuple) and default and all(isinstance(x, str) for x in default):
        return "a string or a list of strings"
    if isinstance(default, tuple) and len(default) == 2:
        return "a pair of numbers like [1.0, 2.0]"
    return type(default).__name__


def _settings_table(path: str, variant: str, cls: type, docs: dict[str, str], skip: set[str],
                    choices: dict[str, tuple[str, ...]], intro: str) -> TableDoc:
    keys = []
    for f in dataclasses.fields(cls):
        if not f.init or f.name.startswith("_") or f.name in skip:
            continue
        if f.default is not dataclasses.MISSING:
            default = f.default
        elif f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        else:  # a setting with no default is required: the listener/force constructors refuse it missing
            raise TypeError(f"{cls.__name__}.{f.name} has no default: document it as required")
        if default is None:  # an optional setting that is off unless given (e.g. the hopper's ground)
            kind, shown = ("a number" if "float" in str(f.type) else "a value"), "absent"
        else:
            kind, shown = _dataclass_type(default), toml_value(default)
        keys.append(KeyDoc(f.name, kind, shown, choices.get(f.name, ()), docs.get(f.name, "")))
    type_key = KeyDoc("type", "a string", "required", (variant,), "the listener type" if "listener" in path
                      else "the force type", True)
    return TableDoc(path, intro, (type_key, *keys), ("type", variant))


def _bindings_table(gamepad: bool) -> TableDoc:
    from popecs.input import ACTIONS, DEFAULT_BUTTONS, DEFAULT_KEYS
    from popecs.tools.actions import TOOL_KEYS
    defaults = DEFAULT_BUTTONS if gamepad else {**DEFAULT_KEYS, **TOOL_KEYS}
    what = "gamepad button" if gamepad else "key"
    keys = tuple(KeyDoc(action, f"a {what} name or a list of them", toml_value(list(defaults.get(action, ()))), (),
                        m.ACTION_DOC.get(action, "")) for action in (*ACTIONS, *TOOL_KEYS))
    if gamepad:
        intro = ("Gamepad buttons per action (`A`, `B`, `X`, `Y`, `START`, `BACK`, `DPAD_LEFT`, "
                 "`LEFT_STICK_LEFT`, ...). Each action listed replaces its default buttons; `[]` unbinds it.")
        return TableDoc("input.bindings.gamepad", intro, keys)
    intro = ("Keys per action: `left = [\"LEFT\", \"A\"]`. Each action listed replaces its default keys; `[]` "
             "unbinds it. Key names are GLFW's without `KEY_` (`SPACE`, `ENTER`, `F12`, `KP_ADD`), "
             "case-insensitive, with a few aliases (`ESC`, `RETURN`, `+`, `-`), and the mouse buttons `mouse_left`, "
             "`mouse_right`, `mouse_middle` (`fire = [\"SPACE\", \"mouse_left\"]`). The game's own actions "
             "(`[input].actions`) may be bound here too. The [keys page](keys.md) lists what each game binds.")
    return TableDoc("input.bindings", intro, keys)


def _rules_tables() -> list[TableDoc]:
    tables = []
    for module_name in BUNDLED_RULES:
        module = importlib.import_module(module_name)
        schema: dict[str, Field] = getattr(module, "RULES_SCHEMA", {})
        tables.append(_fields_table("rules", schema, f"The parameters `{module_name}` reads (its `RULES_SCHEMA`).",
                                    ("game.rules", module_name)))
    return tables


def reference_tables() -> list[TableDoc]:
    """Every table of a world configuration the loader knows, in the order a configuration file has them."""
    from popecs.input.listeners import _RUNNING_STATE, LISTENER_TYPES
    from popecs.physics.forces import FORCE_TYPES
    tables = [
        _fields_table("", m.TOP, "The tables of a configuration file; `[game]` and `[world]` are required."),
        _fields_table("game", m.GAME, "The game as a whole."),
        _fields_table("world", m.WORLD, "The world's border: bodies meet it with their `edge` strategy."),
        _fields_table("camera", m.CAMERA, "Pop's viewer."),
        _fields_table("collision", m.COLLISION, "Collision layers. Without them everything collides with "
                      "everything; with them, two bodies meet only when each one's `collides_with` names a "
                      "layer the other is on."),
        _fields_table("forces.NAME", m.FORCE_COMMON, "A named force; prefabs list the forces that act on them. "
                      "The other keys depend on the type (below)."),
    ]
    for kind, cls in FORCE_TYPES.items():
        choices = {k: v for (t, k), v in m.FORCE_CHOICES.items() if t == kind}
        tables.append(_settings_table("forces.NAME", kind, cls, m.FORCE_SETTINGS_DOC.get(kind, {}), set(), choices,
                                      f"The settings of a `{kind}` force ({cls.__name__})."))
    tables += [
        _fields_table("prefabs.NAME", m.PREFAB, "A kind of entity: its body, tags, components, listener and sprite."),
        _fields_table("prefabs.NAME.health", m.HEALTH, "A Health component (Pop's health with its safe-wait)."),
        _fields_table("prefabs.NAME.sprite", m.SPRITE, "How the prefab is drawn."),
        _fields_table("prefabs.NAME.sprite.parts", m.SPRITE_PART, "One part of a `kind = \"composite\"` sprite, "
                      "in units of the drawn radius (radius times scale), at heading 0 (+x forward); the parts "
                      "turn with the heading, and every composite of a frame is one draw call."),
        _fields_table("prefabs.NAME.armed", m.ARMED, "A weapon (Pop's cCritterArmed): `armed = { bullet = "
                      "\"shot\" }`, or an array of up to 4 such tables."),
    ]
    for kind, cls in LISTENER_TYPES.items():
        choices = {k: v for (t, k), v in m.LISTENER_CHOICES.items() if t == kind}
        tables.append(_settings_table("prefabs.NAME.listener", kind, cls, m.LISTENER_SETTINGS_DOC.get(kind, {}),
                                      set(_RUNNING_STATE), choices,
                                      f"A {kind} listener ({cls.__name__}): input moves the body."))
    tables += [
        _fields_table("spawn", m.SPAWN, "One entry per group of entities made at start."),
        _fields_table("spawners.NAME", m.SPAWNER, "Makes entities while the game runs, at random places "
                      "within its ranges, with the world's seeded RNG."),
        _fields_table("input", m.INPUT, "Input: bindings and the game's own actions."),
        _bindings_table(gamepad=False),
        _bindings_table(gamepad=True),
        _fields_table("hud", m.HUD, "The heads-up display."),
        _fields_table("backdrop", m.BACKDROP, "Scenery (view only: it never changes the simulation)."),
        _fields_table("events", m.EVENTS, "Events: named happenings of a step that sounds, a HUD or statistics "
                      "listen to. popecs raises its own (hop, jump, score, hit, bump, pickup, fire, explode, "
                      "game_over, restart); here a game declares its own and the contacts that raise events."),
        _fields_table("sounds", m.SOUNDS, "The mixer. Every other key is an event: `EVENT = \"file\"` or a "
                      "[sounds.EVENT] table; M (the `mute` action) and `--mute` turn sound off; without an audio "
                      "device sound is off with one notice; `--record-audio OUT.wav` writes the mix."),
        _fields_table("sounds.EVENT", m.SOUND, "What one event plays (an event popecs raises, a custom one or "
                      "a contact event). Many events of one name in one step play it once."),
        _fields_table("env", m.ENV, "The game as a Gymnasium environment (`popecs.envs.make`, "
                      "`popecs/NAME-v0`): what the agent sees, which actions it presses and what it is rewarded "
                      "for; see the [RL guide](rl.md)."),
    ]
    tables += _rules_tables()
    return tables


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _code(text: str) -> str:
    return f"`{text}`" if text else ""


def _linked(meaning: str, anchors: dict[str, str]) -> str:
    """``meaning`` with each ``[table.path]`` it names made a link to that table's section."""
    def link(match: re.Match[str]) -> str:
        anchor = anchors.get(match[1])
        return f"{{ref}}`{match[0]} <{anchor}>`" if anchor else match[0]
    return re.sub(r"\[\[?([a-z_.A-Z]+)\]\]?", link, meaning)


def reference_markdown(level: int = 2) -> str:
    """The whole reference as Markdown: one section (heading ``level``) and table per configuration table."""
    out = []
    tables = reference_tables()
    anchors: dict[str, str] = {}
    for table in tables:
        anchors.setdefault(table.path, table.anchor)
    for table in tables:
        out.append(f"({table.anchor})=")
        out.append(f"{'#' * level} `{table.heading}`")
        out.append("")
        out.append(table.intro)
        out.append("")
        out.append("| key | type | default | allowed values | meaning |")
        out.append("|---|---|---|---|---|")
        for key in table.keys:
            allowed = ", ".join(_code(toml_value(a)) for a in key.allowed)
            default = key.default if key.is_words else _code(key.default)
            out.append(f"| `{key.key}` | {_cell(key.type)} | {_cell(default)} | {_cell(allowed)} | "
                       f"{_cell(_linked(key.meaning, anchors)) or '(undocumented)'} |")
        out.append("")
    return "\n".join(out)
