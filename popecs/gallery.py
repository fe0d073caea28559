"""The game gallery: every installed game, found by its contract, with no list to edit.

A game joins the gallery in one of two ways:

- it is a package ``games/NAME`` of the ``games`` package (the games popecs
  ships, and any game dropped in beside them);
- its distribution names the game's package in the ``popecs.games``
  entry-point group (``[project.entry-points."popecs.games"] NAME = "pkg"``
  in its pyproject.toml), so a game installed with pip joins too.

Either way the package keeps the contract: its ``__init__.py`` defines
``CONFIG`` (the world.toml's path), ``SUMMARY`` and ``CONTROLS`` (one line
each) and a docstring; its ``__main__.py`` defines ``main(argv) -> int``.
:func:`discover` checks each game against the contract and reports what is
missing in :attr:`GameInfo.problems` instead of raising, so one broken game
never hides the others. ``popecs play`` (:func:`register`) lists the games
and starts one, passing the rest of its command line to the game's ``main``.
"""
from __future__ import annotations

import argparse
import difflib
import importlib
import importlib.metadata
import importlib.util
import pkgutil
import shutil
import sys
import textwrap
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import cast

#: the entry-point group through which an installed distribution adds its games
ENTRY_POINT_GROUP = "popecs.games"
#: the package whose sub-packages are games
GAMES_PACKAGE = "games"

GameMain = Callable[[list[str] | None], int]


class GameContractError(Exception):
    """A game that can't be started: it does not keep the contract (the message says what is missing)."""


@dataclass(frozen=True)
class GameInfo:
    """One game of the gallery, as its package describes it, with whatever it lacks of the contract.

    ``module`` is the game's package (``games.ballworld``); ``origin`` says
    where it was found (``games/`` or the distribution of an entry point).
    ``problems`` is empty for a game that keeps the contract.
    """

    name: str
    module: str
    summary: str = ""
    controls: str = ""
    config: Path | None = None
    origin: str = GAMES_PACKAGE
    problems: tuple[str, ...] = field(default=())

    @property
    def playable(self) -> bool:
        """Whether the game keeps the whole contract."""
        return not self.problems

    def main(self) -> GameMain:
        """The game's ``main(argv)`` (from ``MODULE.__main__``); GameContractError when it can't be started."""
        if self.problems:
            raise GameContractError(f"{self.name} ({self.module}) can't be started: {'; '.join(self.problems)}")
        entry, problem = _main_of(self.module)
        if entry is None:
            raise GameContractError(f"{self.name} ({self.module}) can't be started: {problem}")
        return entry


class UnknownGame(LookupError):
    """No game of that name; ``suggestions`` are the close names (``did you mean``)."""

    def __init__(self, name: str, known: Iterable[str]) -> None:
        self.name = name
        self.known = sorted(known)
        self.suggestions = suggest(name, self.known)
        hint = f"; did you mean {' or '.join(repr(s) for s in self.suggestions)}?" if self.suggestions else ""
        listing = ", ".join(self.known) if self.known else "none are installed"
        super().__init__(f"no game named {name!r}{hint} (the games: {listing})")


def suggest(name: str, known: Iterable[str]) -> list[str]:
    """The known names ``name`` most likely meant: close spellings, then names it begins or is part of."""
    known = list(known)
    lowered = name.lower()
    close = difflib.get_close_matches(lowered, known, n=3, cutoff=0.6)
    partial = [k for k in known if lowered and (k.startswith(lowered) or lowered in k)]
    return list(dict.fromkeys(close + partial))[:3]


def _one_line(module: ModuleType, attr: str, what: str) -> tuple[str, str | None]:
    """(the value, None) of a one-line text attribute, or ("", why it doesn't keep the contract)."""
    where = f"{module.__name__}.{attr}"
    if not hasattr(module, attr):
        return "", f"no {attr} (a one-line str: {what}) in {module.__name__}/__init__.py"
    value = getattr(module, attr)
    if not isinstance(value, str) or not value.strip():
        return "", f"{where} must be a non-empty str ({what}), got {value!r}"
    if "\n" in value.strip():
        return value.strip().splitlines()[0], f"{where} must be one line ({what}), it has {len(value.splitlines())}"
    return value.strip(), None


def _config_of(module: ModuleType) -> tuple[Path | None, str | None]:
    """(CONFIG as a Path, None), or (None/the path, why it doesn't keep the contract)."""
    if not hasattr(module, "CONFIG"):
        return None, f"no CONFIG (the Path of its world.toml) in {module.__name__}/__init__.py"
    value = module.CONFIG
    if not isinstance(value, str | Path):
        return None, f"{module.__name__}.CONFIG must be a Path to its world.toml, got {type(value).__name__}"
    path = Path(value)
    if not path.is_file():
        return path, f"{module.__name__}.CONFIG names {path}, which is not a file"
    return path, None


def _main_of(module: str) -> tuple[GameMain | None, str]:
    """(``MODULE.__main__.main``, "") or (None, why there is none)."""
    name = f"{module}.__main__"
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError) as exc:
        return None, f"{name} cannot be found: {exc}"
    if spec is None:
        return None, f"no __main__.py (with main(argv) -> int) in the package {module}"
    try:
        main_module = importlib.import_module(name)
    except Exception as exc:  # noqa: BLE001 - a broken game is reported, never a crash of the gallery
        return None, f"{name} cannot be imported: {type(exc).__name__}: {exc}"
    entry = getattr(main_module, "main", None)
    if not callable(entry):
        return None, f"no main(argv: list[str] | None = None) -> int in {name}"
    return cast(GameMain, entry), ""


def inspect_game(name: str, module: str, origin: str = GAMES_PACKAGE) -> GameInfo:
    """Check the package ``module`` against the contract: a GameInfo with its fields and its problems."""
    try:
        package = importlib.import_module(module)
    except Exception as exc:  # noqa: BLE001 - a broken game is reported, never a crash of the gallery
        return GameInfo(name, module, origin=origin, problems=(f"{module} cannot be imported: "
                                                               f"{type(exc).__name__}: {exc}",))
    problems: list[str] = []
    if not (package.__doc__ or "").strip():
        problems.append(f"{module}/__init__.py has no docstring (say what the game is)")
    config, problem = _config_of(package)
    if problem:
        problems.append(problem)
    summary, problem = _one_line(package, "SUMMARY", "what the game is")
    if problem:
        problems.append(problem)
    controls, problem = _one_line(package, "CONTROLS", "its keys and mouse")
    if problem:
        problems.append(problem)
    entry, problem = _main_of(module)
    if entry is None:
        problems.append(problem)
    return GameInfo(name, module, summary, controls, config, origin, tuple(problems))


def _package_games(package: str) -> list[tuple[str, str]]:
    """(name, module) of every sub-package of ``package`` (none when it can't be imported)."""
    try:
        pkg = importlib.import_module(package)
    except ImportError:
        return []
    paths = getattr(pkg, "__path__", None)
    if paths is None:
        return []
    found = {m.name for m in pkgutil.iter_modules(list(paths)) if m.ispkg and not m.name.startswith("_")}
    return [(name, f"{package}.{name}") for name in sorted(found)]


def _entry_point_games(group: str) -> list[tuple[str, str, str]]:
    """(name, module, origin) of every entry point of ``group`` in the installed distributions."""
    out = []
    for ep in importlib.metadata.entry_points(group=group):
        dist = ep.dist.name if ep.dist is not None else "an installed distribution"
        out.append((ep.name, ep.value, f"entry point {ep.name} = {ep.value!r} of {dist}"))
    return sorted(out)


def discover(package: str | None = GAMES_PACKAGE, group: str | None = ENTRY_POINT_GROUP) -> list[GameInfo]:
    """Every game of ``package``'s sub-packages and of the entry points of ``group``, by name.

    A game found both ways (its distribution names ``games.NAME`` too) is
    listed once. An entry point whose name a ``games/`` package already has
    is listed with that problem; so is one that names ``pkg:attr`` instead
    of a package.
    """
    games: dict[str, GameInfo] = {}
    for name, module in _package_games(package) if package else []:
        games[name] = inspect_game(name, module)
    extra: list[GameInfo] = []
    for name, value, origin in _entry_point_games(group) if group else []:
        taken = games.get(name)
        if taken is not None and taken.module == value:
            continue
        if ":" in value:
            extra.append(GameInfo(name, value, origin=origin, problems=(
                f"{origin}: the value must name the game's package (like 'mygame'), not an object",)))
        elif taken is not None:
            extra.append(GameInfo(name, value, origin=origin, problems=(
                f"{origin}: the name {name!r} is already {taken.module}'s",)))
        else:
            games[name] = inspect_game(name, value, origin)
    return sorted(games.values(), key=lambda g: g.name) + extra


def find(name: str, games: Iterable[GameInfo]) -> GameInfo:
    """The game called ``name`` (its first entry), or UnknownGame with suggestions."""
    games = list(games)
    for game in games:
        if game.name == name:
            return game
    raise UnknownGame(name, {g.name for g in games})


def format_list(games: Iterable[GameInfo], width: int = 100) -> str:
    """The gallery as text: each game's name, its line, its controls; what a broken one lacks."""
    games = list(games)
    if not games:
        return (f"no games found (a game is a package under {GAMES_PACKAGE}/ or an entry point of "
                f"{ENTRY_POINT_GROUP!r}; see docs/games/gallery.md)")
    pad = max(len(g.name) for g in games) + 2
    indent = " " * (2 + pad)

    def wrapped(text: str, first: str) -> list[str]:
        return textwrap.wrap(text, width=width, initial_indent=first, subsequent_indent=indent) or [first]

    lines = ["popecs games (popecs play NAME to start one; popecs play NAME --help for its options):", ""]
    for g in games:
        head = f"  {g.name.ljust(pad)}"
        if g.playable:
            lines += wrapped(g.summary, head)
            lines += wrapped(f"controls: {g.controls}", indent)
            if g.origin != GAMES_PACKAGE:
                lines += wrapped(f"from: {g.origin}", indent)
        else:
            lines += wrapped(f"NOT PLAYABLE: it does not keep the game contract ({g.origin}):", head)
            for problem in g.problems:
                lines += wrapped(f"- {problem}", indent)
    return "\n".join(lines)


# -- popecs play -------------------------------------------------------------------------------------------------
def register(groups: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``popecs play`` to the command line."""
    play = groups.add_parser("play", help="list the installed games, or start one",
                             description="With no game (or --list): list every installed game, its line and its "
                                         "controls. With a game: start it; the rest of the command line goes to the "
                                         "game (e.g. popecs play ballworld --headless --autopilot --frames 60 --json).")
    play.add_argument("--list", action="store_true", help="list the games (as with no game named)")
    play.add_argument("game", nargs="?", help="the game to start (its name in the list)")
    play.add_argument("args", nargs=argparse.REMAINDER, help="the game's own options (see popecs play GAME --help)")
    play.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    games = discover()
    if args.list or args.game is None:
        print(format_list(games, width=max(60, min(120, shutil.get_terminal_size((100, 24)).columns))))
        return 0
    try:
        game = find(args.game, games)
        entry = game.main()
    except (UnknownGame, GameContractError) as exc:
        print(f"popecs play: {exc}", file=sys.stderr)
        return 2
    return int(entry(list(args.args)) or 0)
