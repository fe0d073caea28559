"""`popecs md3 render` / `view`: images of a player or one model, and errors that exit 2 with one line."""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from popecs.cli import main as popecs_main
from tests.md3render.conftest import BFG, MAJOR, SHARED_MD3, shared_md3

pytestmark = pytest.mark.gl


def test_render_a_strip_of_a_player_with_its_weapon(tmp_path, capsys):
    out = tmp_path / "run.png"
    code = popecs_main(["md3", "render", str(shared_md3(MAJOR)), "--weapon", str(shared_md3(BFG)), "--anim",
                        "LEGS_RUN", "--frames", "3", "--size", "96x128", "-o", str(out)])
    assert code == 0
    assert "legs LEGS_RUN" in capsys.readouterr().out
    image = np.asarray(Image.open(out).convert("RGB")).astype(int)
    assert image.shape == (128, 288, 3)
    background = np.array([0.15, 0.15, 0.2]) * 255
    for k in range(3):  # each third shows a player
        cell = image[:, k * 96:(k + 1) * 96]
        assert (np.abs(cell - background).sum(axis=2) > 30).sum() > 300
    assert not np.array_equal(image[:, :96], image[:, 96:192]), "the frames of the run differ"


def test_render_one_model_file(tmp_path):
    out = tmp_path / "gun.png"
    assert popecs_main(["md3", "render", str(shared_md3(BFG)), "--size", "64x64", "--out", str(out)]) == 0
    assert Image.open(out).size == (64, 64)


def test_one_part_of_a_player_is_drawn_with_the_players_skin(tmp_path):
    """beret's lower.md3 names Blender materials; alone it must still take lower_default.skin's images."""
    beret_lower = shared_md3(MAJOR.replace("/major", "/beret") + "/lower.md3")
    out = tmp_path / "legs.png"
    assert popecs_main(["md3", "render", str(beret_lower), "--size", "96x96", "-o", str(out)]) == 0
    image = np.asarray(Image.open(out).convert("RGB")).astype(int)
    background = np.array([0.15, 0.15, 0.2]) * 255
    drawn = np.abs(image - background).sum(axis=2) > 30
    assert drawn.sum() > 200, "the legs are not in the picture"
    magenta = (image[..., 0] > 200) & (image[..., 2] > 200) & (image[..., 1] < 80)
    assert magenta.sum() < 0.02 * drawn.sum(), "the missing-texture checker was drawn instead of the skin's images"
    camouflage = (image[..., 1] > image[..., 0] + 10) & (image[..., 1] > image[..., 2] + 10)   # green trousers
    assert camouflage.sum() > 0.1 * drawn.sum()


def test_an_unknown_animation_lists_the_players(tmp_path, capsys):
    code = popecs_main(["md3", "render", str(shared_md3(MAJOR)), "--anim", "LEGS_MOONWALK", "-o",
                        str(tmp_path / "x.png")])
    assert code == 2
    err = capsys.readouterr().err
    assert "no animation 'LEGS_MOONWALK'" in err and "LEGS_RUN" in err


def test_a_broken_path_exits_2_with_the_md3_error(tmp_path, capsys):
    bad = tmp_path / "bad.md3"
    bad.write_bytes(b"NOPE" + bytes(200))
    assert popecs_main(["md3", "render", str(bad), "-o", str(tmp_path / "x.png")]) == 2
    assert str(bad) in capsys.readouterr().err
    empty = tmp_path / "empty_player"
    empty.mkdir()
    assert popecs_main(["md3", "view", str(empty)]) == 2
    assert "lower.md3" in capsys.readouterr().err


def test_a_bad_output_format_is_refused_before_loading(tmp_path, capsys):
    assert popecs_main(["md3", "render", str(SHARED_MD3 / "nothing"), "-o", str(tmp_path / "x.bmpx")]) == 2
    assert "x.bmpx" in capsys.readouterr().err
