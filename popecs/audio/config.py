"""Checking a configuration's ``[events]`` and ``[sounds]`` tables (called by the loader).

``[events]`` declares the game's own events (``custom``) and the kind
pairs whose contacts raise an event (``contacts``). ``[sounds]`` holds the
mixer's settings and one entry per event: a file name, or a table with the
file and its gain, pitch, variation and cooldown. An event a ``[sounds]``
entry names must be one the game knows: popecs' own
(:data:`popecs.events.GAME_EVENTS`), a custom one, or a contact event.
"""
from __future__ import annotations

import difflib
from typing import Any

from popecs.config import model as m
from popecs.config.errors import ConfigError
from popecs.config.schema import check_table


def _kinds(value: Any) -> list[list[str]] | None:
    """A contact value as a list of [kind, kind] pairs, or None when it is neither a pair nor a list of pairs."""
    def pair(v: Any) -> bool:
        return isinstance(v, list) and len(v) == 2 and all(isinstance(x, str) for x in v)
    if pair(value):
        return [value]
    if isinstance(value, list) and value and all(pair(v) for v in value):
        return list(value)
    return None


def check_events(raw: Any, cfg: Any) -> dict[str, Any]:
    """The checked ``[events]`` table: ``custom`` names and ``contacts`` as event -> [(kind, kind), ...] names."""
    from popecs.config.loader import _prefabs_with, _what_to_add, prefabs_meet
    from popecs.ecs.components import Player, tag
    from popecs.events import GAME_EVENTS

    file = cfg.file
    table = check_table(raw, m.EVENTS, file, "events")
    for name in table["custom"]:
        if not name.isidentifier():
            raise ConfigError(file, "events.custom", f"event names must be identifiers, got {name!r}")
        if name in GAME_EVENTS:
            raise ConfigError(file, "events.custom", f"{name!r} is one of popecs' own events "
                              f"({', '.join(GAME_EVENTS)}): map it in [sounds] without declaring it")
    contacts: dict[str, list[tuple[str, str]]] = {}
    for name, value in table["contacts"].items():
        where = f"events.contacts.{name}"
        if not name.isidentifier():
            raise ConfigError(file, where, "event names must be identifiers")
        pairs = _kinds(value)
        if pairs is None:
            raise ConfigError(file, where, f"must be a pair of kind names like [\"Player\", \"Gem\"] or a list of "
                              f"such pairs, got {value!r}")
        tags = sorted({t for p in cfg.prefabs.values() for t in p["tags"]})
        for a, b in pairs:
            for kind in (a, b):
                if kind not in tags:
                    close = difflib.get_close_matches(kind, tags, n=1)
                    hint = f" (did you mean {close[0]!r}?)" if close else ""
                    raise ConfigError(file, where, f"no prefab has the tag {kind!r}{hint}; tags of the prefabs: "
                                      f"{', '.join(tags) or '(none)'}")
            type_a = Player if a == "Player" else tag(a)
            type_b = Player if b == "Player" else tag(b)
            found_a, found_b = _prefabs_with(cfg, type_a) or [], _prefabs_with(cfg, type_b) or []
            if not any(prefabs_meet(cfg, pa, pb) for pa in found_a for pb in found_b):
                _, fix = _what_to_add(cfg, found_a[0], found_b[0])
                raise ConfigError(file, where, f"{a} with {b} can never touch: no {a} prefab ({', '.join(found_a)}) "
                                  f"collides with a {b} prefab ({', '.join(found_b)}); {fix}")
        contacts[name] = [(a, b) for a, b in pairs]
    return {"custom": list(table["custom"]), "contacts": contacts}


def known_events(events: dict[str, Any]) -> list[str]:
    """Every event name a game with these checked ``[events]`` knows: popecs' own, custom, contact events."""
    from popecs.events import GAME_EVENTS
    return list(dict.fromkeys([*GAME_EVENTS, *events.get("custom", []), *events.get("contacts", {})]))


def check_sounds(raw: Any, cfg: Any) -> dict[str, Any]:
    """The checked ``[sounds]`` table: the mixer's settings plus ``play``: event -> its checked entry."""
    from popecs.audio.sounds import SUPPORTED
    from popecs.config.loader import resolve_content

    file = cfg.file
    if not isinstance(raw, dict):
        raise ConfigError(file, "sounds", f"must be a table, got {type(raw).__name__} {raw!r}")
    settings = check_table({k: v for k, v in raw.items() if k in m.SOUNDS}, m.SOUNDS, file, "sounds")
    known = known_events(cfg.events)
    play: dict[str, dict[str, Any]] = {}
    for name, entry in raw.items():
        if name in m.SOUNDS:
            continue
        where = f"sounds.{name}"
        if name not in known:
            close = difflib.get_close_matches(name, [*known, *m.SOUNDS], n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ConfigError(file, where, f"unknown event {name!r}{hint}; known events: {', '.join(known)}; the "
                              f"mixer's settings: {', '.join(m.SOUNDS)}; declare the game's own events in "
                              "[events].custom")
        if isinstance(entry, str):
            entry = {"sound": entry}
        elif not isinstance(entry, dict):
            raise ConfigError(file, where, f"must be a sound file name or a table with 'sound', got {entry!r}")
        s = check_table(entry, m.SOUND, file, where)
        path = resolve_content(s["sound"], cfg.path.parent, file, f"{where}.sound")
        if path.suffix.lower() not in SUPPORTED:
            raise ConfigError(file, f"{where}.sound", f"{path.name}: unsupported sound type {path.suffix!r}; "
                              f"expected one of {', '.join(SUPPORTED)}")
        s["sound"] = str(path)
        play[name] = s
    return {**settings, "play": play}
