"""A sweep's settings: ``--set KEY=V1,V2`` options, their cartesian product, each checked against the game.

``KEY`` is a dotted path into the game's world configuration
(``rules.grace``, ``spawners.balls.rate``, ``forces.gravity.intensity``);
each value is written as in TOML (``0.5``, ``true``, ``[1.0, 2.0]``; a
bare word is a string), values separated by commas outside brackets and
quotes. Every setting of the product is loaded with the game's loader
before anything runs (:func:`check_settings`), so a key the game does not
know, or a value of the wrong type, stops the sweep with the loader's
message (which names the keys that table knows, or what it expected).
"""
from __future__ import annotations

import itertools
from typing import Any
from collections.abc import Sequence

from popecs.config.errors import ConfigError
from popecs.config.overrides import format_value, parse_value
from popecs.sweep.errors import SweepError
from popecs.sweep.games import GameRef

#: keys a sweep sets itself (the seed comes from --seeds)
RESERVED = {"game.seed": "the seeds come from --seeds (and --seed-start)"}


def split_values(text: str) -> list[str]:
    """``text`` split at the commas that are outside brackets, braces and quotes."""
    parts, depth, quote, start = [], 0, "", 0
    for i, ch in enumerate(text):  # bounded by the option's characters
        if quote:
            if ch == quote and text[i - 1] != "\\":
                quote = ""
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return [p.strip() for p in parts]


def parse_set(option: str) -> tuple[str, list[Any]]:
    """``(key, values)`` of one ``--set KEY=V1,V2,...`` option (SweepError saying what is wrong)."""
    key, sep, values_text = option.partition("=")
    key = key.strip()
    if not sep or not key:
        raise SweepError(f"--set {option!r}: expected KEY=V1,V2,... (like rules.grace=2,4 or "
                         "spawners.balls.rate=0.3,0.5)")
    parts = key.split(".")
    if len(parts) < 2 or any(not p for p in parts):
        raise SweepError(f"--set {option!r}: the key must be a dotted path into the world configuration, "
                         "like rules.KEY or spawners.NAME.KEY")
    if key in RESERVED:
        raise SweepError(f"--set {key}: not a sweep setting: {RESERVED[key]}")
    texts = split_values(values_text)
    if any(not t for t in texts):
        raise SweepError(f"--set {option!r}: an empty value; expected KEY=V1,V2,... with a value between commas")
    values = [parse_value(t) for t in texts]
    seen: list[Any] = []
    for v in values:
        if v in seen:
            raise SweepError(f"--set {key}: the value {format_value(v)} is given twice")
        seen.append(v)
    return key, values


def settings_product(options: Sequence[str]) -> list[dict[str, Any]]:
    """Every setting the ``--set`` options make (their cartesian product, in the order given); [{}] for none."""
    keys: list[str] = []
    value_lists: list[list[Any]] = []
    for option in options:
        key, values = parse_set(option)
        if key in keys:
            raise SweepError(f"--set {key} is given twice; give all its values in one option: {key}=V1,V2,...")
        keys.append(key)
        value_lists.append(values)
    return [dict(zip(keys, combo, strict=True)) for combo in itertools.product(*value_lists)]


def label(setting: dict[str, Any]) -> str:
    """A setting as text, for plots and messages: ``rules.grace=2, spawners.balls.rate=0.5`` (``default``)."""
    return ", ".join(f"{k}={format_value(v)}" for k, v in setting.items()) or "default"


def check_settings(game: GameRef, settings: Sequence[dict[str, Any]]) -> None:
    """Load and build ``game`` with each setting; SweepError with the reason for the first one refused.

    The loader's ConfigError names the file, the key and what it expected;
    a game's rules may refuse a setting only when the game is built (a
    value that fits the schema but not the rest of the configuration).
    """
    from popecs.ecs.validate import ComponentValueError
    from popecs.sweep.runs import SweepGame, setting_config

    for setting in settings:  # bounded by the settings (the product of the --set lists)
        try:
            SweepGame(setting_config(game, setting), seed=0)
        except (ConfigError, ComponentValueError, ValueError) as exc:
            raise SweepError(f"--set {label(setting)}: {exc}") from None
