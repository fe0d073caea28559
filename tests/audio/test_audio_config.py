"""[sounds] and [events] in a world.toml: what they accept, and a precise ConfigError for each mistake."""
import shutil
from pathlib import Path

import pytest

from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config

DATA = Path(__file__).parent / "data"

BASE = """
[game]
name = "s"
[world]
width = 20.0
height = 10.0
[collision]
layers = ["a", "b", "c"]
[prefabs.hero]
tags = ["Player"]
layer = ["a"]
collides_with = ["b"]
score = true
health = { value = 3, maximum = 3 }
listener = { type = "hopper" }
[prefabs.coin]
tags = ["Coin"]
layer = ["b"]
collides_with = ["a"]
[prefabs.cloud]
tags = ["Cloud"]
layer = ["c"]
"""


def write(tmp_path, extra):
    shutil.copy(DATA / "tone.ogg", tmp_path / "tone.ogg")
    path = tmp_path / "world.toml"
    path.write_text(BASE + extra)
    return path


def error(tmp_path, extra) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        load_config(write(tmp_path, extra))
    return info.value


def test_files_effects_and_shorthand_are_accepted(tmp_path):
    cfg = load_config(write(tmp_path, """
[events]
custom = ["whoosh"]
contacts = { pickup = ["Player", "Coin"], clink = [["Coin", "Player"]] }
[sounds]
volume = 0.5
hop = "content:sounds/hop.wav"
whoosh = { sound = "tone.ogg", gain = 2.0, pitch = 0.5, variation = 0.1, cooldown = 0.2 }
pickup = "tone.ogg"
clink = "content:sounds/score.wav"
"""))
    assert cfg.sounds["volume"] == 0.5 and cfg.sounds["voices"] == 16
    assert set(cfg.sounds["play"]) == {"hop", "whoosh", "pickup", "clink"}
    assert cfg.sounds["play"]["whoosh"] == {"sound": str(tmp_path / "tone.ogg"), "gain": 2.0, "pitch": 0.5,
                                            "variation": 0.1, "cooldown": 0.2}
    assert cfg.sounds["play"]["hop"]["gain"] == 1.0
    assert cfg.events["contacts"] == {"pickup": [("Player", "Coin")], "clink": [("Coin", "Player")]}
    game = ConfiguredGame(cfg)
    assert set(game.sound.sounds) == {"hop", "whoosh", "pickup", "clink"}
    assert game.sound.volume == 0.5


def test_a_game_without_sounds_or_events_has_neither(tmp_path):
    game = ConfiguredGame(load_config(write(tmp_path, "")))
    assert game.sound is None and game.events is None


@pytest.mark.parametrize("extra, key, words", [
    ("[sounds]\nhopp = 'content:sounds/hop.wav'", "sounds.hopp", "unknown event 'hopp' (did you mean 'hop'?)"),
    ("[sounds]\nwhoosh = 'tone.ogg'", "sounds.whoosh", "declare the game's own events in [events].custom"),
    ("[sounds]\nvolum = 0.5", "sounds.volum", "(did you mean 'volume'?)"),
    ("[sounds]\nhop = 'nothere.wav'", "sounds.hop.sound", "file not found"),
    ("[sounds]\nhop = 'world.toml'", "sounds.hop.sound", "unsupported sound type '.toml'"),
    ("[sounds]\nhop = { sound = 'tone.ogg', gain = 5.0 }", "sounds.hop.gain", "must be at most 4"),
    ("[sounds]\nhop = { sound = 'tone.ogg', gain = -1 }", "sounds.hop.gain", "must be a finite number >= 0"),
    ("[sounds]\nhop = { sound = 'tone.ogg', pitch = 8.0 }", "sounds.hop.pitch", "must be at most 4"),
    ("[sounds]\nhop = { sound = 'tone.ogg', variation = 0.9 }", "sounds.hop.variation", "must be at most 0.5"),
    ("[sounds]\nhop = { gain = 1.0 }", "sounds.hop.sound", "is required"),
    ("[sounds]\nhop = { sound = 'tone.ogg', loud = true }", "sounds.hop.loud", "unknown key"),
    ("[sounds]\nhop = 42", "sounds.hop", "must be a sound file name or a table"),
    ("[sounds]\nvolume = 1.5", "sounds.volume", "must be a number in [0, 1]"),
    ("[sounds]\nvoices = 0", "sounds.voices", "must be at least 1"),
    ("[events]\ncustom = ['two words']", "events.custom", "must be identifiers"),
    ("[events]\ncustom = ['hop']", "events.custom", "is one of popecs' own events"),
    ("[events]\ncontacts = { pickup = 'Coin' }", "events.contacts.pickup", "must be a pair of kind names"),
    ("[events]\ncontacts = { pickup = ['Player', 'Coins'] }", "events.contacts.pickup",
     "no prefab has the tag 'Coins' (did you mean 'Coin'?)"),
    ("[events]\ncontacts = { pickup = ['Player', 'Cloud'] }", "events.contacts.pickup",
     "Player with Cloud can never touch"),
    ("[events]\nbogus = 1", "events.bogus", "unknown key"),
])
def test_each_mistake_is_a_precise_config_error(tmp_path, extra, key, words):
    exc = error(tmp_path, extra)
    assert exc.key == key, str(exc)
    assert words in str(exc)
    assert str(tmp_path / "world.toml") in str(exc)


def test_a_file_that_does_not_decode_is_refused_when_the_game_is_built(tmp_path):
    path = write(tmp_path, "[sounds]\nhop = 'broken.mp3'")
    (tmp_path / "broken.mp3").write_bytes(b"\x00" * 64)
    with pytest.raises(ConfigError) as info:
        ConfiguredGame(load_config(path))
    assert info.value.key == "sounds.hop.sound" and "cannot decode it as mp3 audio" in str(info.value)


def test_the_readme_snippet_for_the_demo_game_loads(tmp_path):
    snippet = (Path(__file__).resolve().parents[2] / "docs" / "_readme_snippets" / "sound.toml").read_text()
    path = tmp_path / "world.toml"
    path.write_text("""
[game]
name = "demo"
[world]
width = 20.0
height = 10.0
[collision]
layers = ["ship", "gem", "rock"]
[prefabs.ship]
tags = ["Player"]
layer = ["ship"]
collides_with = ["gem", "rock"]
[prefabs.gem]
tags = ["Gem"]
layer = ["gem"]
collides_with = ["ship"]
[prefabs.rock]
tags = ["Rock"]
layer = ["rock"]
collides_with = ["ship", "rock"]
""" + snippet)
    cfg = load_config(path)
    assert set(cfg.sounds["play"]) == {"hop", "jump", "score", "pickup", "bump", "hit", "fire", "explode", "wave",
                                       "game_over", "restart"}
    assert len(ConfiguredGame(cfg).sound.sounds) == 11
