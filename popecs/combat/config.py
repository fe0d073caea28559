"""Shooting from a world configuration: ``armed = { ... }`` and ``team = ...`` on prefabs, checked and wired.

:func:`check_armed` is the loader's check (every weapon's keys, its bullet
prefab, its fire action, its target tag); :func:`combat_plugin` gives a
configured game its :class:`~popecs.combat.system.ArmedSystem`, called only
when some prefab is armed.
"""
from __future__ import annotations

import difflib
from typing import TYPE_CHECKING, Any

import numpy as np

from popecs.collisions.teams import TEAM
from popecs.combat.system import ARMED, ArmedSystem, Shot, add_combat_columns
from popecs.combat.weapons import MAX_WEAPONS, Armed, Weapon, weapon_problem
from popecs.config import model as m
from popecs.config.errors import ConfigError
from popecs.config.schema import check_table

if TYPE_CHECKING:
    from popecs.config.game import ConfiguredGame
    from popecs.config.loader import GameConfig


def _weapon_tables(raw: Any, file: str, where: str) -> list[tuple[str, Any]]:
    """(where, table) for each weapon of an ``armed`` value: one table, or an array of 1 to MAX_WEAPONS."""
    if isinstance(raw, dict):
        return [(where, raw)] if raw else []
    if isinstance(raw, list) and raw and all(isinstance(t, dict) for t in raw):
        if len(raw) > MAX_WEAPONS:
            raise ConfigError(file, where, f"has {len(raw)} weapons; a prefab carries at most {MAX_WEAPONS}")
        return [(f"{where}[{k}]", t) for k, t in enumerate(raw)]
    raise ConfigError(file, where, f"must be a table (armed = {{ bullet = \"shot\" }}) or an array of 1 to "
                      f"{MAX_WEAPONS} tables ([[prefabs.NAME.armed]]), got {raw!r}")


def _tagged(cfg: GameConfig, name: str) -> list[str]:
    return [p for p, table in cfg.prefabs.items() if name in table["tags"]]


def check_armed(cfg: GameConfig) -> None:
    """Check every prefab's ``armed`` weapons and ``team``; puts the checked tables in the prefab's ``weapons``.

    A ConfigError names the weapon's key: an unknown bullet prefab, an
    unknown fire action, a target tag no prefab has, a kind or aim that
    needs a target without one, a lifetime or range of 0.
    """
    file = cfg.file
    for name, p in cfg.prefabs.items():
        where = f"prefabs.{name}"
        weapons = []
        for w_where, raw in _weapon_tables(p["armed"], file, f"{where}.armed"):
            a = check_table(raw, m.ARMED, file, w_where)
            bullet = a["bullet"]
            if bullet not in cfg.prefabs:
                close = difflib.get_close_matches(bullet, list(cfg.prefabs), n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                raise ConfigError(file, f"{w_where}.bullet", f"unknown prefab {bullet!r}{hint}; known: "
                                  f"{', '.join(cfg.prefabs)}")
            if bullet == name:
                raise ConfigError(file, f"{w_where}.bullet", f"a prefab cannot fire itself ({name!r}); name a "
                                  "bullet prefab")
            if not a["auto"] and a["fire"] not in cfg.actions:
                close = difflib.get_close_matches(a["fire"], cfg.actions, n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                raise ConfigError(file, f"{w_where}.fire", f"unknown action {a['fire']!r}{hint}; known actions: "
                                  f"{', '.join(cfg.actions)} (or set auto = true)")
            problem = weapon_problem(a)
            if problem is not None:
                raise ConfigError(file, f"{w_where}.{problem[0]}", problem[1])
            if a["target"] and not _tagged(cfg, a["target"]):
                in_use = sorted({t for q in cfg.prefabs.values() for t in q["tags"]})
                raise ConfigError(file, f"{w_where}.target", f"no prefab has tag {a['target']!r}; tags in use: "
                                  f"{', '.join(in_use) or '(none)'}")
            weapons.append(a)
        p["weapons"] = weapons  # ``armed`` stays as written (the reference's default is the loader's)
        if p["team"] and not p["team"].strip():
            raise ConfigError(file, f"{where}.team", f"must be a team name, got {p['team']!r}")
    for name, p in cfg.prefabs.items():  # a shot that fires shots would multiply without end
        for k, a in enumerate(p["weapons"]):
            if cfg.prefabs[a["bullet"]]["weapons"]:
                key = f"prefabs.{name}.armed" + (f"[{k}]" if isinstance(p["armed"], list) else "")
                raise ConfigError(file, f"{key}.bullet", f"bullet prefab {a['bullet']!r} is armed itself; a "
                                  "bullet prefab cannot carry a gun")


def team_ids(cfg: GameConfig) -> dict[str, int]:
    """Team name -> team number (1, 2, ... in name order): named teams, and each armed prefab without one."""
    names = {p["team"] or (name if p["weapons"] else "") for name, p in cfg.prefabs.items()}
    names.discard("")
    return {team: k for k, team in enumerate(sorted(names), start=1)}


def combat_plugin(game: ConfiguredGame) -> ArmedSystem:
    """Give a configured game its ArmedSystem: team and loadout columns per prefab, shots made from prefabs."""
    cfg, world, prefabs = game.config, game.world, game.prefabs
    add_combat_columns(world)
    teams = team_ids(cfg)
    loadouts: list[Armed] = []
    for name, p in cfg.prefabs.items():  # bounded by the configured prefabs (start-up only)
        team = teams.get(p["team"] or (name if p["weapons"] else ""), 0)
        if team:
            prefabs.set_column(name, TEAM, team)
        if p["weapons"]:
            loadouts.append(Armed(tuple(Weapon(**w) for w in p["weapons"]), team))
            prefabs.set_column(name, ARMED, len(loadouts))

    def spawn(bullet: str, positions: np.ndarray, velocities: np.ndarray, columns: dict[str, np.ndarray]) -> None:
        prefabs.spawn_many(bullet, positions, velocities, columns=columns, components=lambda: (Shot(),))

    def radius(bullet: str) -> float:
        return float(cfg.prefabs[bullet]["radius"])

    return game.add_system(ArmedSystem(world, loadouts, spawn, radius, game.collisions))
