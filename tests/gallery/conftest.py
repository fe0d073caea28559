"""The gallery tests' temporary games: a folder that is part of the ``games`` package for one test."""
from __future__ import annotations

import sys

import pytest

import games


@pytest.fixture
def extra_games(tmp_path, monkeypatch):
    """A temporary folder that is part of the ``games`` package, as if its games were dropped into games/."""
    folder = tmp_path / "games"
    folder.mkdir()
    (folder / "__init__.py").write_text("")
    monkeypatch.setattr(games, "__path__", [*games.__path__, str(folder)])
    before = set(sys.modules)
    yield folder
    for name in set(sys.modules) - before:  # the temporary games' modules go with their folder (only those)
        if str(getattr(sys.modules[name], "__file__", None) or "").startswith(str(folder)):
            del sys.modules[name]
