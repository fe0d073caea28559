"""Which game a sweep runs: a gallery entry, carried to worker processes as three strings."""
from __future__ import annotations

import importlib.metadata
import importlib.util
from dataclasses import dataclass
from pathlib import Path

from popecs.sweep.errors import SweepError


@dataclass(frozen=True)
class GameRef:
    """A game of the gallery by name, package and world configuration (picklable: it goes to every worker)."""

    name: str
    module: str
    config: str

    @classmethod
    def find(cls, name: str) -> GameRef:
        """The gallery's game ``name`` (see :mod:`popecs.gallery`); SweepError for an unknown or broken one.

        Only that game is imported when it is found directly (a package of
        ``games``, or an entry point of that name); the whole gallery is
        looked through only to suggest names for an unknown one.
        """
        from popecs.gallery import ENTRY_POINT_GROUP, GAMES_PACKAGE, UnknownGame, discover, find, inspect_game

        info = None
        if name.isidentifier():
            try:
                found = importlib.util.find_spec(f"{GAMES_PACKAGE}.{name}")
            except (ImportError, ValueError):
                found = None
            if found is not None and found.submodule_search_locations is not None:
                info = inspect_game(name, f"{GAMES_PACKAGE}.{name}")
        if info is None:
            points = sorted(ep.value for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP, name=name)
                            if ":" not in ep.value)
            if points:
                info = inspect_game(name, points[0], f"entry point {name} = {points[0]!r}")
        if info is None:
            try:
                info = find(name, discover())
            except UnknownGame as exc:
                raise SweepError(str(exc)) from None
        if not info.playable or info.config is None:
            raise SweepError(f"{info.name} ({info.module}) can't be run: {'; '.join(info.problems)}")
        return cls(info.name, info.module, str(Path(info.config).resolve()))
