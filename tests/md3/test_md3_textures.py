"""Textures: each surface's image found from its skin entry or shader name as the engine would, and a plain
fallback where there is none."""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from md3_testdata import BFG, PLAYERS, RAPH, real_path
from popecs.md3.shaders import parse_shader_script
from popecs.md3 import (
    TextureError, find_texture, load, load_player, load_texture, load_texture_or_fallback, missing_texture,
    player_textures, surface_textures,
)


def game(tmp_path):
    """A game folder: models/things/box/box.md3 (not written) and images in odd cases."""
    folder = tmp_path / "game" / "models" / "things" / "box"
    folder.mkdir(parents=True)
    Image.new("RGB", (4, 2), (10, 20, 30)).save(folder / "Skin.TGA")
    Image.new("RGB", (2, 2), (0, 255, 0)).save(folder / "other.jpg")
    Image.new("RGBA", (2, 2), (0, 0, 255, 128)).save(folder / "pic.png")
    return folder / "box.md3"


def test_names_resolve_like_the_engine(tmp_path):
    model = game(tmp_path)
    folder = model.parent
    assert find_texture("models/things/box/skin.tga", model) == folder / "Skin.TGA"  # case-insensitive
    assert find_texture("models\\things\\box\\skin", model) == folder / "Skin.TGA"  # backslashes, no extension
    assert find_texture("MODELS/things/box/other.tga", model) == folder / "other.jpg"  # another image suffix
    assert find_texture("$(dir)/pic", model) == folder / "pic.png"  # Spearmint's macro
    assert find_texture("D:\\work\\export\\skin", model) == folder / "Skin.TGA"  # stale absolute path: basename
    assert find_texture("textures/elsewhere/other", model) == folder / "other.jpg"  # last resort: the model's folder
    assert find_texture("models/things/box/Material.010", model) is None
    assert find_texture("", model) is None and find_texture("$(dir)/", model) is None


def test_images_load_as_rgba_and_missing_ones_fall_back(tmp_path):
    model = game(tmp_path)
    rgba = load_texture(model.parent / "Skin.TGA")
    assert rgba.shape == (2, 4, 4) and rgba.dtype == np.uint8 and tuple(rgba[0, 0]) == (10, 20, 30, 255)
    (model.parent / "broken.tga").write_bytes(b"not an image")
    with pytest.raises(TextureError, match=r"broken\.tga"):
        load_texture(model.parent / "broken.tga")
    with pytest.raises(TextureError, match="does not exist"):
        load_texture(model.parent / "nothing.tga")
    notes: list[str] = []
    fallback = load_texture_or_fallback(None, "box.md3 surface 'lid'", notes)
    assert np.array_equal(fallback, missing_texture())
    assert notes == ["box.md3 surface 'lid': no texture found (drawn with the missing-texture checkerboard)"]
    assert np.array_equal(load_texture_or_fallback(model.parent / "broken.tga", "x", notes), missing_texture())
    check = missing_texture()
    assert {tuple(c) for c in check.reshape(-1, 4)} == {(255, 0, 255, 255), (40, 40, 40, 255)}


def test_real_players_find_every_default_skin_image():
    expected = {
        "major": {"lower": ["lower.tga"], "upper": ["torso.tga"], "head": ["head.tga"]},
        "zveeep": {"lower": ["default.tga", "gods_elect.tga"], "upper": ["detect.tga", "default.tga", "gods_elect.tga"],
                   "head": ["detect.tga", "default.tga"]},
        "beret": {"lower": ["skin1.tga", "skin2.tga"], "upper": ["skin1.tga", "skin2.tga"],
                  "head": ["skin2.tga", "skin1.tga"]},
    }
    for name, parts in expected.items():
        player = load_player(real_path(PLAYERS[name]), weapon=real_path(BFG))
        found = player_textures(player)
        assert {p: [t.name if t else None for t in v] for p, v in found.items() if p != "weapon"} == parts
        assert [t.name if t else None for t in found["weapon"]] == ["LDAbfg.tga", "LDAbfg_z.jpg"]
        image = load_texture(found["upper"][0])
        assert image.ndim == 3 and image.shape[2] == 4 and image.shape[0] >= 64


def test_shaders_of_real_models_resolve_as_the_readme_says():
    cases = {
        "GrangerHub+aaa-assets/models/weapons/portalgun/portalgun.md3":
            ["pgshell.jpg", "pgbarrel.jpg", "pgcore1.tga", None, *["pgparts.jpg"] * 4],  # pgcore: its script
        "Turtle-Arena+turtle-arena-data/models/players/raph/head.md3":
            ["head.png", None, None, "head.png", "head.png", None, None],
        "UnvanquishedAssets+map-vega_src.dpkdir/models/mapobjects/vega/pump/pump.md3":
            ["needle.png", "needle.png", "pump.png", "pump.png", "pump.png", None, "pump.png"],
        "q3shafe+trepidation/game-media/pak0-gpl2data/models/players/beret/lower.md3": [None, None],
        "q3shafe+trepidation/game-media/pak0-gpl2data/models/misc/telep.md3": [None, None],
        f"{RAPH}/lower.md3": ["leg.png", "leg.png"],
    }
    for relative, names in cases.items():
        path = real_path(relative)
        assert [t.name if t else None for t in surface_textures(load(path), path)] == names, relative


def test_shader_scripts_give_their_first_stage_image(tmp_path):
    text = """// a comment { with braces }
models/Things/Lamp
{
    surfaceparm nolightmap
    {
        map $lightmap
    }
    {
        clampMap models/things/lamp_glow.tga   /* block
        comment */
        blendFunc add
    }
}
models/things/anim { { animMap 10 models/things/a1.tga models/things/a2.tga } }
models/things/plain { cull none }
"""
    assert parse_shader_script(text) == {"models/things/lamp": "models/things/lamp_glow.tga",
                                         "models/things/anim": "models/things/a1.tga", "models/things/plain": ""}
    model = game(tmp_path)
    (tmp_path / "game" / "scripts").mkdir()
    script = "models/things/box/lid\n{\n{\nmap models/things/box/pic.tga\n}\n}\n"
    (tmp_path / "game" / "scripts" / "things.shader").write_text(script)
    assert find_texture("models/things/box/lid", model) == model.parent / "pic.png"  # the script's image, any suffix
    assert find_texture("models/things/box/skin", model) == model.parent / "Skin.TGA"  # no script: the image
