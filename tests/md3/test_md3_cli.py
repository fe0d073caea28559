"""`popecs md3 info`: files and player folders, text and JSON, exit code 2 for a bad model; `popecs md2` still works."""
from __future__ import annotations

import argparse
import json

from md3_testdata import PLAYERS, RAPH, real_path, small_model
from popecs.cli import build_parser
from popecs.cli import main as popecs_main
from popecs.md3 import save
from popecs.md3 import cli as md3_cli


def test_info_on_a_file(tmp_path, capsys):
    path = tmp_path / "small.md3"
    save(small_model(), path)
    assert popecs_main(["md3", "info", str(path)]) == 0
    out = capsys.readouterr().out
    assert "frames: 3 ('frame0' .. 'frame2'), tags: 2 ['tag_0', 'tag_1'], surfaces: 2" in out
    assert "body" in out and "no texture found" in out and "warning: surface 1 ('empty')" in out
    assert popecs_main(["md3", "info", str(path), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["header"]["num_frames"] == 3 and info["surfaces"][0]["vertices"] == 6
    assert info["surfaces"][0]["shaders"] == ["models/test/body", "models/test/body_alt"]


def test_a_bad_file_exits_2_with_one_line(tmp_path, capsys):
    path = tmp_path / "bad.md3"
    path.write_bytes(b"IDP3" + bytes(40))
    assert popecs_main(["md3", "info", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "shorter than the 108-byte MD3 header" in err[0]


def test_info_on_a_player_folder(capsys):
    folder = real_path(PLAYERS["major"])
    assert popecs_main(["md3", "info", str(folder)]) == 0
    out = capsys.readouterr().out
    assert "skins: blue, default, leth, red" in out
    assert "u_torso" in out and "wears 'models/players/major/torso.tga'" in out and "torso.tga" in out
    assert "legs offset 60" in out and "LEGS_WALKCR" in out and "95-100" in out  # 155 - 60
    assert popecs_main(["md3", "info", str(folder), "--json", "--skin", "red"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["parts"]["upper"]["tags"] == ["tag_weapon", "tag_head"]
    assert info["animations"]["list"]["LEGS_TURN"]["first"] == 262 - 60 and info["problem"] is None
    assert info["parts"]["lower"]["surfaces"][0]["wears"] == "models/players/major/lowerred.tga"


def test_an_incomplete_player_is_still_described(capsys):
    assert popecs_main(["md3", "info", str(real_path(RAPH)), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["missing"] == ["upper.md3"] and "has no upper.md3" in info["problem"]
    assert sorted(info["parts"]) == ["head", "lower"] and info["animations"]["layout"] == "named"


def test_the_group_is_extensible_and_md2_still_works(monkeypatch, tmp_path):
    module = tmp_path / "md3_extra_cmd.py"
    module.write_text("def register(commands):\n    p = commands.add_parser('extra')\n"
                      "    p.set_defaults(func=lambda args: 7)\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(md3_cli, "EXTENSIONS", ("popecs.no_such_module", "md3_extra_cmd"))
    assert popecs_main(["md3", "extra"]) == 7
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert {"md2", "md3"} <= set(sub.choices)
    md2 = next(a for a in sub.choices["md2"]._actions if isinstance(a, argparse._SubParsersAction))
    assert "info" in md2.choices


def test_info_on_an_animation_cfg_and_a_skin(capsys):
    cfg = real_path("q3shafe+trepidation/game-media/pak1-ccdata/models/players/bugger/animation.cfg")
    assert popecs_main(["md3", "info", str(cfg)]) == 0
    out = capsys.readouterr().out
    assert "legs offset 133" in out and "251-257" in out  # LEGS_TURN: 384 in the file, 384 - 133 in lower.md3
    assert out.count("warning: line") == 19
    skin = real_path(PLAYERS["zveeep"]) / "upper_default.skin"
    assert popecs_main(["md3", "info", str(skin), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["surfaces"]["u_entire"] == "models/players/zveeep/default.tga"
    assert info["tags"] == ["tag_lower", "tag_head", "tag_weapon"]
