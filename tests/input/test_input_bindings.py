"""Bindings: Pop's defaults, configuration overrides, and errors that name the file, entry and known names."""
from __future__ import annotations

import glfw
import pytest

from popecs.input import ACTIONS, BindingError, Bindings, KEY_CODES
from popecs.input.keys import GAMEPAD_AXES, GAMEPAD_BUTTONS


def test_key_codes_are_glfws():
    for name, code in KEY_CODES.items():
        assert getattr(glfw, f"KEY_{name}") == code, name
    for name, index in GAMEPAD_BUTTONS.items():
        assert getattr(glfw, f"GAMEPAD_BUTTON_{name}") == index, name
    for name, index in GAMEPAD_AXES.items():
        assert getattr(glfw, f"GAMEPAD_AXIS_{name}") == index, name


def test_defaults_are_pops_controls():
    b = Bindings.default()
    assert b.actions_for_keys(["LEFT"]) == {"left"} == b.actions_for_keys(["A"])
    assert b.actions_for_keys(["UP"]) == {"up", "hop"}
    assert b.actions_for_keys(["SPACE"]) == {"hop"}
    assert b.actions_for_keys(["P"]) == {"pause"}
    assert b.actions_for_keys(["ENTER"]) == {"restart"}
    assert b.actions_for_keys(["F11"]) == {"fullscreen"}
    assert b.actions_for_keys(["F12"]) == {"screenshot"}
    assert b.actions_for_keys(["INSERT"]) == {"zoom_in"} == b.actions_for_keys(["EQUAL"])
    assert b.actions_for_keys(["DELETE"]) == {"zoom_out"} == b.actions_for_keys(["MINUS"])
    assert b.actions_for_keys(["ESCAPE"]) == {"quit"}
    assert b.actions_for_buttons(["A"]) == {"hop"}
    assert b.actions_for_buttons(["START"]) == {"pause"}
    assert b.actions_for_buttons(["DPAD_LEFT"]) == {"left"} == b.actions_for_buttons(["LEFT_STICK_LEFT"])
    codes = b.key_codes()
    assert set(codes[glfw.KEY_UP]) == {"up", "hop"}


def test_config_overrides_only_the_listed_actions():
    b = Bindings.from_config({"left": ["j", "Arrow_Left"], "hop": "esc", "fire": [],
                              "gamepad": {"hop": ["b", "a"]}}, "game.toml")
    assert b.keys["left"] == ("J", "LEFT")
    assert b.keys["hop"] == ("ESCAPE",)
    assert b.keys["fire"] == ()
    assert b.keys["right"] == ("RIGHT", "D")
    assert b.buttons["hop"] == ("B", "A")
    assert b.actions_for_keys(["A"]) == frozenset()


def test_aliases_for_plus_minus_return():
    b = Bindings.from_config({"zoom_in": ["+", "kp-add"], "zoom_out": ["-"], "restart": ["Return"]}, "x.toml")
    assert b.keys["zoom_in"] == ("EQUAL", "KP_ADD")
    assert b.keys["zoom_out"] == ("MINUS",)
    assert b.keys["restart"] == ("ENTER",)


def test_unknown_action_names_the_file_action_and_known_actions():
    with pytest.raises(BindingError) as info:
        Bindings.from_config({"jmup": ["SPACE"]}, "games/ballworld/game.toml")
    msg = str(info.value)
    assert "games/ballworld/game.toml" in msg
    assert "'jmup'" in msg
    assert "did you mean 'JUMP'" not in msg  # only close real names are suggested
    for action in ACTIONS:
        assert action in msg


def test_unknown_key_names_the_file_action_key_and_known_keys():
    with pytest.raises(BindingError) as info:
        Bindings.from_config({"left": ["LEFT", "LEFTT"]}, "my.toml")
    msg = str(info.value)
    assert msg.startswith("my.toml:")
    assert "'left'" in msg and "'LEFTT'" in msg
    assert "did you mean 'LEFT'" in msg
    assert "known keys:" in msg and "SPACE" in msg and "F12" in msg


def test_unknown_gamepad_button_and_bad_shapes():
    with pytest.raises(BindingError,
                       match=r"pad\.toml: action 'hop' binds unknown gamepad button 'Z'.*known gamepad buttons: A"):
        Bindings.from_config({"gamepad": {"hop": ["Z"]}}, "pad.toml")
    with pytest.raises(BindingError, match=r"pad\.toml: controls\.gamepad names unknown action 'jump'"):
        Bindings.from_config({"gamepad": {"jump": ["A"]}}, "pad.toml")
    with pytest.raises(BindingError, match=r"c\.toml: action 'left' must list key names"):
        Bindings.from_config({"left": 3}, "c.toml")
    with pytest.raises(BindingError, match=r"c\.toml: controls must be a table"):
        Bindings.from_config(["left"], "c.toml")  # type: ignore[arg-type]


def test_games_may_add_actions():
    b = Bindings.from_config({"shield": ["LEFT_SHIFT"]}, "g.toml", extra_actions=["shield"])
    assert b.actions_for_keys(["LEFT_SHIFT"]) == {"shield"}
    assert "shield" in b.actions
