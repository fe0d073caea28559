"""``sprite = { kind = "md3", ... }``: the player folder, skin and weapon are checked with precise ConfigErrors."""
from __future__ import annotations

from pathlib import Path

import pytest

from popecs.config.errors import ConfigError
from popecs.config.loader import load_config
from popecs.config.md3_sprites import ENV, search_path

HEADER = """
[game]
name = "md3-config"

[world]
width = 10.0
height = 6.0

[prefabs.hero]
radius = 0.9
"""


def fake_player(folder: Path, skins: tuple[str, ...] = ("default",), parts=("lower", "upper", "head")) -> Path:
    """A folder with the files the loader checks for (their contents are the md3 package's business)."""
    folder.mkdir(parents=True, exist_ok=True)
    for part in parts:
        (folder / f"{part}.md3").write_bytes(b"IDP3")
    (folder / "animation.cfg").write_text("0 1 0 10 // BOTH_DEATH1\n")
    for skin in skins:
        for part in parts:
            (folder / f"{part}_{skin}.skin").write_text("")
    return folder


def write(tmp_path: Path, sprite: str) -> Path:
    path = tmp_path / "world.toml"
    path.write_text(HEADER + f"sprite = {sprite}\n")
    return path


def error(tmp_path: Path, sprite: str) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        load_config(write(tmp_path, sprite))
    return info.value


def test_a_relative_player_folder_resolves_and_the_skin_defaults(tmp_path):
    fake_player(tmp_path / "players" / "hero")
    cfg = load_config(write(tmp_path, '{ kind = "md3", player = "players/hero" }'))
    s = cfg.prefabs["hero"]["sprite"]
    assert s["player"] == str((tmp_path / "players" / "hero").resolve()) and s["skin"] == "default"
    assert s["weapon"] == ""


def test_md3_references_use_the_search_path(tmp_path, monkeypatch):
    fake_player(tmp_path / "pak" / "models" / "players" / "hero", skins=("default", "red"))
    (tmp_path / "pak" / "models" / "gun.md3").write_bytes(b"IDP3")
    monkeypatch.setenv(ENV, str(tmp_path / "pak"))
    assert search_path() == [tmp_path / "pak"]
    cfg = load_config(write(tmp_path, '{ kind = "md3", player = "md3:models/players/hero", skin = "red", '
                                      'weapon = "md3:models/gun.md3" }'))
    s = cfg.prefabs["hero"]["sprite"]
    assert s["skin"] == "red" and s["weapon"] == str((tmp_path / "pak" / "models" / "gun.md3").resolve())


def test_the_default_search_path_is_shared_md3_beside_the_checkout(monkeypatch):
    monkeypatch.delenv(ENV, raising=False)
    (root,) = search_path()
    assert root == Path(__file__).resolve().parents[2].parent / "shared" / "md3"


def test_player_is_required(tmp_path):
    e = error(tmp_path, '{ kind = "md3" }')
    assert e.key == "prefabs.hero.sprite.player" and "is required" in str(e) and "md3:" in str(e)


def test_a_missing_md3_player_says_how_to_set_the_search_path(tmp_path, monkeypatch):
    monkeypatch.setenv(ENV, str(tmp_path / "nowhere"))
    e = error(tmp_path, '{ kind = "md3", player = "md3:models/players/major" }')
    assert e.key == "prefabs.hero.sprite.player"
    assert "not found" in str(e) and ENV in str(e) and str(tmp_path / "nowhere") in str(e)


def test_a_missing_relative_player_names_the_folder_looked_for(tmp_path):
    e = error(tmp_path, '{ kind = "md3", player = "players/ghost" }')
    assert "not found" in str(e) and str(tmp_path / "players" / "ghost") in str(e)


def test_an_incomplete_player_is_refused(tmp_path):
    fake_player(tmp_path / "legs_only", parts=("lower", "head"))
    e = error(tmp_path, '{ kind = "md3", player = "legs_only" }')
    assert "lacks upper.md3" in str(e)


def test_an_unknown_skin_lists_the_skins_there(tmp_path):
    fake_player(tmp_path / "hero", skins=("default", "blue"))
    e = error(tmp_path, '{ kind = "md3", player = "hero", skin = "green" }')
    assert e.key == "prefabs.hero.sprite.skin" and "blue, default" in str(e)


def test_a_skin_must_be_a_name_not_a_path(tmp_path):
    fake_player(tmp_path / "hero")
    e = error(tmp_path, '{ kind = "md3", player = "hero", skin = "../x.png" }')
    assert e.key == "prefabs.hero.sprite.skin" and "skin name" in str(e)


def test_the_weapon_must_be_an_md3_file(tmp_path):
    fake_player(tmp_path / "hero")
    (tmp_path / "gun.png").write_bytes(b"")
    e = error(tmp_path, '{ kind = "md3", player = "hero", weapon = "gun.png" }')
    assert e.key == "prefabs.hero.sprite.weapon" and "must be an .md3" in str(e)
    e = error(tmp_path, '{ kind = "md3", player = "hero", weapon = "nogun.md3" }')
    assert e.key == "prefabs.hero.sprite.weapon" and "not found" in str(e)


def test_the_reference_documents_the_keys():
    from popecs.config.reference import reference_markdown

    text = reference_markdown()
    assert "md3" in text and "POPECS_MD3_PATH" in text and "tag_weapon" in text
