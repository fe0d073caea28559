"""Composite, image and bubble sprites from a world.toml: precise errors for bad values, and the README's fragment.

Each bad value stops loading with a ConfigError naming the file, the key
path and what was expected. The fragment in docs/_readme_snippets/sprites.toml
is pasted into a throwaway configuration, run headless and drawn: one draw
per kind, the ship's nose up (its heading is pi/2), the parts in their colours.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from popecs.config.errors import ConfigError
from popecs.config.loader import load_config
from popecs.config.reference import toml_value
from tests.render.conftest import REPO, red_mask

SNIPPET = REPO / "docs" / "_readme_snippets" / "sprites.toml"
COIN = "content:models/coin_sheet.png"  # 128x64: 4x2 cells of 32x32


def write(tmp_path: Path, sprite: dict, name: str = "thing") -> Path:
    path = tmp_path / "world.toml"
    path.write_text('[game]\nname = "t"\n[world]\nwidth = 16.0\nheight = 9.0\n'
                    f"[prefabs.{name}]\nsprite = {toml_value(sprite)}\n")
    return path


BAD = [
    ({"kind": "composite", "parts": [{"shape": "star"}]}, "prefabs.thing.sprite.parts[0].shape",
     "must be one of 'circle', 'ring', 'polygon', 'line', got 'star'"),
    ({"kind": "composite"}, "prefabs.thing.sprite.parts", "is required for kind = \"composite\""),
    ({"kind": "composite", "parts": [{}]}, "prefabs.thing.sprite.parts[0].shape", "is required"),
    ({"kind": "composite", "parts": "circle"}, "prefabs.thing.sprite.parts", "must be a list of part tables"),
    ({"kind": "circle", "parts": [{"shape": "circle"}]}, "prefabs.thing.sprite.parts",
     "only a kind = \"composite\" sprite has parts"),
    ({"kind": "composite", "parts": [{"shape": "polygon", "sides": 2}]}, "prefabs.thing.sprite.parts[0].sides",
     "must be at least 3"),
    ({"kind": "composite", "parts": [{"shape": "circle", "scale": 0}]}, "prefabs.thing.sprite.parts[0].scale",
     "must be a number > 0"),
    ({"kind": "composite", "parts": [{"shape": "circle", "color": [2, 0, 0]}]},
     "prefabs.thing.sprite.parts[0].color", "must be an [r, g, b] or [r, g, b, a] list"),
    ({"kind": "composite", "parts": [{"shape": "line", "start": [1, 0], "end": [1, 0]}]},
     "prefabs.thing.sprite.parts[0].end", "must differ from start"),
    ({"kind": "composite", "parts": [{"shape": "circle", "glow": 1}]}, "prefabs.thing.sprite.parts[0].glow",
     "unknown key"),
    ({"kind": "image"}, "prefabs.thing.sprite.image", "is required for kind = \"image\""),
    ({"kind": "texture"}, "prefabs.thing.sprite.image", "is required for kind = \"texture\""),
    ({"kind": "image", "image": COIN, "frame": [24, 32]}, "prefabs.thing.sprite.frame",
     "the frame size 24x32 does not divide the 128x64 picture"),
    ({"kind": "image", "image": COIN, "frame": [32.5, 32]}, "prefabs.thing.sprite.frame", "two whole numbers"),
    ({"kind": "image", "image": COIN, "frame": [0, 32]}, "prefabs.thing.sprite.frame", "[0, 0] for the whole"),
    ({"kind": "image", "image": COIN, "frame": [32, 32], "fps": 0}, "prefabs.thing.sprite.fps",
     "must be a number > 0, got 0"),
    ({"kind": "image", "image": COIN, "frame": [32, 32], "fps": -5.0}, "prefabs.thing.sprite.fps",
     "must be a number > 0"),
    ({"kind": "image", "image": COIN, "frame": [32, 32], "frames": 9}, "prefabs.thing.sprite.frames",
     "9 frames from first_frame 0 do not fit in the sheet's 8 cells"),
    ({"kind": "image", "image": COIN, "frame": [32, 32], "first_frame": 8}, "prefabs.thing.sprite.first_frame",
     "must be below the sheet's 8 cells"),
    ({"kind": "image", "image": "content:models/hopper.md2"}, "prefabs.thing.sprite.image", "as a picture"),
    ({"kind": "bubble", "width": 1.5}, "prefabs.thing.sprite.width", "must be at most 1"),
    ({"kind": "bubble", "width": 0}, "prefabs.thing.sprite.width", "must be a number > 0"),
    ({"kind": "polygon", "sides": 5, "rotate": "yes"}, "prefabs.thing.sprite.rotate", "must be true or false"),
    ({"kind": "sprite-sheet"}, "prefabs.thing.sprite.kind", "must be one of"),
]


@pytest.mark.parametrize("sprite, where, words", BAD, ids=[w for _, w, _ in BAD])
def test_bad_sprite_values_are_refused_precisely(tmp_path, sprite, where, words):
    path = write(tmp_path, sprite)
    with pytest.raises(ConfigError) as caught:
        load_config(path)
    message = str(caught.value)
    assert str(path) in message and where in message and words in message, message


def test_good_sprite_values_land_where_they_say(tmp_path):
    from popecs.config.sprites import sprite_component

    cfg = load_config(write(tmp_path, {"kind": "composite", "rotate": False, "parts": [
        {"shape": "line", "start": [0, 0], "end": [2, 0], "color": [1, 0, 0]}, {"shape": "ring", "width": 0.1}]}))
    sprite = sprite_component(cfg.prefabs["thing"]["sprite"])
    assert sprite.rotate is False
    line, ring = sprite.parts
    assert (line.shape, line.end, line.color) == ("line", (2, 0), (1.0, 0.0, 0.0, 1.0))
    assert (ring.shape, ring.width, ring.color) == ("ring", 0.1, None)
    assert line.placement() == pytest.approx((1.0, 0.0, 1.1, 0.1, 0.0))
    cfg = load_config(write(tmp_path, {"kind": "image", "image": COIN, "frame": [32, 32], "fps": 12, "frames": 4}))
    s = cfg.prefabs["thing"]["sprite"]
    assert (Path(s["image"]).name, s["frame"], s["fps"], s["frames"]) == ("coin_sheet.png", [32, 32], 12, 4)


def snippet_config(tmp_path: Path) -> Path:
    """The README fragment's prefabs with a [game], a [world] and one of each spawned, in a throwaway folder."""
    spawn = "".join(f'[[spawn]]\nprefab = "{name}"\nposition = {toml_value(list(pos))}\n'
                    for name, pos in (("ship", (8.0, 4.5)), ("beetle", (4.0, 2.0)), ("coin", (11.0, 6.0)),
                                      ("coin", (12.0, 6.0)), ("bubble", (5.0, 6.0)), ("rock", (12.0, 2.5))))
    path = tmp_path / "world.toml"
    path.write_text('[game]\nname = "sprites-snippet"\nbackground = [0.0, 0.0, 0.0]\n[world]\nwidth = 16.0\n'
                    'height = 9.0\n[camera]\ntrack = false\nzoom = 0.75\n[hud]\nshow_fps = false\nfields = []\n'
                    + spawn + SNIPPET.read_text())
    return path


@pytest.mark.gl
def test_the_readme_fragment_loads_runs_and_draws_one_call_per_kind(tmp_path, gl_context):
    from popecs.config.game import ConfiguredGame
    from popecs.loop.runner import make_renderer
    from popecs.render import RenderTarget

    game = ConfiguredGame(snippet_config(tmp_path))
    game.run_steps(12)
    target = RenderTarget(gl_context, 640, 360)
    renderer = make_renderer(game, target)
    try:
        stats = renderer.draw()
        assert stats.by_kind == {"polygons": 1, "composite": 1, "bubbles": 1, "image": 2}, stats.by_kind
        pixels = target.read_pixels()
        cam = renderer.camera
        ship = game.world.columns.pos[game.world.row_of(game.player)]
        centre = cam.world_to_screen(ship)
        # the red nose (0.55 radii = 0.44 forward) is straight above the centre (heading pi/2): same x, y smaller
        ys, xs = np.nonzero(red_mask(pixels))
        near = np.hypot(xs - centre[0], ys - centre[1]) < 1.2 / cam.pixel_size()
        nose = np.array([xs[near].mean(), ys[near].mean()])
        assert nose[1] < centre[1] - 0.3 / cam.pixel_size() and abs(nose[0] - centre[0]) < 3, (nose, centre)
        # the beetle turns with its heading, the rock (heading 0.5, rotate = false) does not
        rot = {b.kind: b.headings for b in renderer.pack()}
        assert rot["polygon"].tolist() == [0.0], "rotate = false: the rock is drawn unturned"
        images = [b for b in renderer.pack() if b.kind == "image"]
        assert sorted(np.round(np.concatenate([b.headings for b in images]), 4).tolist()) == \
            [0.0, 0.0, round(math.atan2(0.3, 0.8), 4)], "the beetle faces its heading, the coins stay upright"
    finally:
        renderer.release()
        target.release()


def test_the_readme_texts_toml_loads(tmp_path):
    """The TOML block of docs/_readme_snippets/sprites.md is a fragment a game takes as written."""
    import re

    text = (REPO / "docs" / "_readme_snippets" / "sprites.md").read_text()
    (block,) = re.findall(r"```toml\n(.*?)```", text, re.S)
    path = tmp_path / "world.toml"
    path.write_text('[game]\nname = "readme"\n[world]\nwidth = 16.0\nheight = 9.0\n' + block)
    cfg = load_config(path)
    assert [p["shape"] for p in cfg.prefabs["ship"]["sprite"]["parts"]] == ["line", "polygon", "polygon", "ring"]
    assert cfg.prefabs["coin"]["sprite"]["kind"] == "image" and cfg.prefabs["bubble"]["sprite"]["width"] == 0.12
