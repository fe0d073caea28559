"""`python -m docs.pictures` makes real pictures of both games and of an MD2 model, and the README's are committed."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from docs import pictures
from tests.gl_check import headless_gl_problem

NAMES = ["ballworld.png", "arena.png", "toolkit.png", "md2-hopper.png"]


def _looks_like_a_picture(px: np.ndarray) -> None:
    """Many colours, and no single colour (the background) covering nearly all of it."""
    flat = px.reshape(-1, px.shape[-1])
    colours, counts = np.unique(flat, axis=0, return_counts=True)
    assert len(colours) >= 32, f"only {len(colours)} colours"
    assert counts.max() / len(flat) < 0.99, "nearly all one colour"


@pytest.mark.gl
def test_the_script_makes_a_real_picture_of_each_game_and_the_md2_model(tmp_path, capsys):
    reason = headless_gl_problem()
    if reason is not None:
        pytest.skip(f"no headless OpenGL: {reason}")
    assert pictures.main(["--out", str(tmp_path), "--size", "192x108", "--seconds", "1"]) == 0
    out = capsys.readouterr().out
    for name in NAMES:
        path = tmp_path / name
        assert f"wrote {path}" in out
        with Image.open(path) as img:
            px = np.asarray(img.convert("RGB"))
        assert px.shape == ((108, 192, 3) if name != "md2-hopper.png" else (108, 108, 3)), (name, px.shape)
        _looks_like_a_picture(px)
    ballworld = np.asarray(Image.open(tmp_path / "ballworld.png").convert("RGB")).astype(int)
    arena = np.asarray(Image.open(tmp_path / "arena.png").convert("RGB")).astype(int)
    assert ballworld[..., 2].mean() > arena[..., 2].mean() + 40  # a blue sky against Arena's dark space
    hopper = np.asarray(Image.open(tmp_path / "md2-hopper.png").convert("RGB")).astype(int)
    background = hopper[0, 0]
    model = hopper[np.abs(hopper - background).sum(axis=2) > 40]
    assert len(model) > 0.05 * hopper.shape[0] * hopper.shape[1]  # the model fills a good part of the frame
    assert (model.max(axis=1) - model.min(axis=1)).mean() > 40  # in its skin's colours, not untextured grey


def test_bad_arguments_are_one_line_and_exit_2(capsys):
    assert pictures.main(["--size", "big"]) == 2
    assert pictures.main(["--size", "10x10"]) == 2
    assert pictures.main(["--seconds", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and all(line.startswith("python -m docs.pictures: ") for line in err)


def test_the_readme_pictures_are_committed_and_small():
    for name in NAMES:
        path = Path(pictures.IMAGES) / name
        assert path.is_file(), f"{path} is missing: run python -m docs.pictures"
        assert path.stat().st_size < 400_000, f"{path} is {path.stat().st_size} bytes"
        with Image.open(path) as img:
            assert img.format == "PNG" and min(img.size) >= 256
            _looks_like_a_picture(np.asarray(img.convert("RGB")))
