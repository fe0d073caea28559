"""Dotted-key overrides of a world configuration: set before the loader checks, refused with a precise error."""
from __future__ import annotations

import pytest

from games.ballworld import CONFIG
from popecs.config.errors import ConfigError
from popecs.config.loader import load_config
from popecs.config.overrides import apply_overrides, format_value, parse_value


def test_values_are_read_as_toml_and_a_bare_word_as_text():
    assert [parse_value(t) for t in ("2", "0.5", "true", "[1, 2.5]", '"a b"', "hello")] == \
        [2, 0.5, True, [1, 2.5], "a b", "hello"]
    assert [format_value(v) for v in (2, 0.5, True, [1, 2.5], "a")] == ["2", "0.5", "true", "[1, 2.5]", "a"]


def test_an_override_reaches_the_checked_configuration_and_leaves_the_raw_one_alone():
    raw = {"rules": {"grace": 4.0}, "spawners": {"balls": {"rate": 0.5}}, "spawn": [{"position": [0, 0]}]}
    out = apply_overrides(raw, {"rules.grace": 1.0, "spawners.balls.rate": 2.0, "spawn.0.position": [1, 2],
                                "camera.zoom": 2.0}, "w.toml")
    assert out == {"rules": {"grace": 1.0}, "spawners": {"balls": {"rate": 2.0}}, "spawn": [{"position": [1, 2]}],
                   "camera": {"zoom": 2.0}}
    assert raw["rules"]["grace"] == 4.0 and raw["spawn"][0]["position"] == [0, 0]
    cfg = load_config(CONFIG, {"rules.grace": 1.5, "spawners.balls.rate": 2.0})
    assert cfg.rules["grace"] == 1.5 and cfg.spawners["balls"]["rate"] == 2.0
    assert load_config(CONFIG).rules["grace"] == 4.0


@pytest.mark.parametrize("overrides, key, words", [
    ({"rules.nope": 1}, "rules.nope", "unknown key; expected one of: alive_per_point, bump_damage"),
    ({"spawners.bals.rate": 1}, "spawners.bals", "no such table in [spawners]; the tables there: balls"),
    ({"spawn.9.position": [1, 2]}, "spawn.9", "index 9 is out of range (the array has 2 entries)"),
    ({"spawn.first.position": [1, 2]}, "spawn.first", "is an array: give an index 0 to 1, got 'first'"),
    ({"rules.grace.x": 1}, "rules.grace", "is 4.0, not a table: a key below it can't be set"),
    ({"rules": 1}, "rules", "an override needs a dotted key path"),
    ({"spawners.balls.rate": -1}, "spawners.balls.rate", "must be"),
])
def test_a_bad_override_names_the_file_the_key_and_what_was_expected(overrides, key, words):
    with pytest.raises(ConfigError) as err:
        load_config(CONFIG, overrides)
    assert err.value.file == str(CONFIG) and err.value.key == key and words in str(err.value)
