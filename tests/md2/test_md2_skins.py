"""Finding a model's skin: by the header's names, then the model's stem, otherwise none (drawn untextured).

The bug this guards: a model whose header names a skin that is not there
used to get "any image in the folder" (the osmp ``tris.md2`` and a gun model
were drawn with the faerie's texture).
"""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import popecs.md2 as md2
from popecs.md2 import find_skin, load_skin
from md2_testdata import real_path, small_model


def _image(path, colour=(200, 40, 40), size=(8, 4)) -> None:
    """A small picture, green on its left quarter and ``colour`` elsewhere, in the format the suffix names."""
    px = np.zeros((size[1], size[0], 3), np.uint8)
    px[:] = colour
    px[:, : max(1, size[0] // 4)] = (10, 250, 10)
    Image.fromarray(px, "RGB").save(path)


def _model(tmp_path, name="tris.md2", skins=("models/monsters/osmp/skin.pcx",)):
    path = tmp_path / name
    md2.save(small_model(skins=skins), path)
    return path, md2.load(path)


@pytest.mark.parametrize("on_disk", ["SKIN.PCX", "skin.png", "Skin.Bmp", "skin.jpg", "SKIN.TGA"])
def test_header_skin_basename_is_found_in_any_case_and_image_format(tmp_path, on_disk):
    path, model = _model(tmp_path)
    _image(tmp_path / "faerie2.bmp")  # a neighbour's skin that must never be picked
    _image(tmp_path / on_disk)
    assert find_skin(path, model) == tmp_path / on_disk


def test_header_path_relative_to_the_folder_wins(tmp_path):
    path, model = _model(tmp_path, skins=("sub/skin.pcx",))
    (tmp_path / "sub").mkdir()
    _image(tmp_path / "sub" / "skin.pcx")
    _image(tmp_path / "skin.png")
    assert find_skin(path, model) == tmp_path / "sub" / "skin.pcx"


def test_an_unrelated_image_is_not_the_skin(tmp_path):
    path, model = _model(tmp_path)
    _image(tmp_path / "irrlicht_faerie2.bmp")
    assert find_skin(path, model) is None
    _image(tmp_path / "weapon.pcx")
    assert find_skin(path, model) is None


def test_model_with_no_header_skin_and_only_a_neighbours_image_has_no_skin(tmp_path):
    path, model = _model(tmp_path, name="w_gun.md2", skins=())
    _image(tmp_path / "irrlicht_faerie2.bmp")
    assert find_skin(path, model) is None


def test_model_stem_is_the_fallback(tmp_path):
    path, model = _model(tmp_path, name="hopper.md2")
    _image(tmp_path / "other.png")
    _image(tmp_path / "HOPPER.jpg")
    assert find_skin(path, model) == tmp_path / "HOPPER.jpg"
    _image(tmp_path / "hopper.pcx")
    assert find_skin(path, model) == tmp_path / "hopper.pcx"  # .pcx is preferred over .jpg


def test_header_name_beats_the_model_stem(tmp_path):
    path, model = _model(tmp_path, name="hopper.md2")
    _image(tmp_path / "hopper.png")
    _image(tmp_path / "skin.tga")
    assert find_skin(path, model) == tmp_path / "skin.tga"


def test_renamed_copies_with_a_prefix_or_a_number_are_found(tmp_path):
    path, model = _model(tmp_path, name="faerie.md2", skins=("players\\male\\weapon.pcx",))
    _image(tmp_path / "faerie2.bmp")
    assert find_skin(path, model) == tmp_path / "faerie2.bmp"
    _image(tmp_path / "q2_abm_WEAPON.pcx")
    assert find_skin(path, model) == tmp_path / "q2_abm_WEAPON.pcx"
    _image(tmp_path / "myweapon.png")  # not behind a separator: not a renamed copy
    _image(tmp_path / "faeriex.png")  # not a number
    assert find_skin(path, model) == tmp_path / "q2_abm_WEAPON.pcx"


@pytest.mark.parametrize("suffix", [".jpg", ".tga"])
def test_jpeg_and_tga_skins_load(tmp_path, suffix):
    skin = tmp_path / f"skin{suffix}"
    _image(skin, colour=(30, 60, 200), size=(32, 8))
    rgba = load_skin(skin)
    assert rgba.shape == (8, 32, 4) and rgba.dtype == np.uint8
    assert np.all(rgba[..., 3] == 255)
    assert np.abs(rgba[4, 24, :3].astype(int) - (30, 60, 200)).max() <= 12  # JPEG is lossy
    assert np.abs(rgba[4, 3, :3].astype(int) - (10, 250, 10)).max() <= 40


def test_real_gun_model_beside_the_faeries_skin_is_untextured(tmp_path):
    """The reported case: a gun model copied next to the faerie's texture used to be drawn with it."""
    (tmp_path / "w_bfg.md2").write_bytes(real_path("q2_abm_w_bfg.md2").read_bytes())
    (tmp_path / "irrlicht_faerie2.bmp").write_bytes(real_path("irrlicht_faerie2.bmp").read_bytes())
    assert find_skin(tmp_path / "w_bfg.md2", md2.load(tmp_path / "w_bfg.md2")) is None


def test_info_says_untextured_when_no_skin_is_found(tmp_path, capsys):
    from popecs.cli import main

    path, _ = _model(tmp_path)
    _image(tmp_path / "irrlicht_faerie2.bmp")
    assert main(["md2", "info", str(path)]) == 0
    out = capsys.readouterr().out
    assert "untextured" in out and "faerie" not in out
    assert main(["md2", "info", str(path), "--json"]) == 0
    assert '"skin_found": null' in capsys.readouterr().out


@pytest.mark.gl
def test_render_without_a_skin_draws_untextured_and_says_so(tmp_path, capsys):
    from popecs.cli import main

    path, _ = _model(tmp_path)
    _image(tmp_path / "irrlicht_faerie2.bmp", colour=(255, 0, 0))  # would paint the torus red
    out = tmp_path / "torus.png"
    assert main(["md2", "render", str(path), "-o", str(out), "--size", "96x64"]) == 0
    captured = capsys.readouterr()
    assert "untextured" in captured.out + captured.err
    px = np.asarray(Image.open(out).convert("RGB")).astype(int)
    background = px[0, 0]
    drawn = px[np.abs(px - background).sum(axis=2) > 30]
    assert len(drawn) > 50  # the model is there
    grey = np.abs(drawn - drawn.mean(axis=1, keepdims=True)).max(axis=1)
    assert np.median(grey) < 12  # shaded grey: neither the faerie's red nor the magenta checker
