"""A configured game of 100 animated MD3 players with weapons: one draw per surface, through the WorldRenderer."""
from __future__ import annotations

import pytest

from popecs.config.game import ConfiguredGame
from popecs.input.sources import ScriptedInput
from popecs.loop.runner import make_renderer
from tests.md3render.conftest import BFG, MAJOR, lit_mask, shared_md3

pytestmark = pytest.mark.gl

WORLD = """
[game]
name = "md3-crowd"
seed = 2
background = [0.0, 0.0, 0.0]

[world]
width = 40.0
height = 10.0

[camera]
track = false

[prefabs.hero]
tags = ["Player"]
radius = 0.5
edge = "bounce"
bounciness = 1.0
max_speed = 5.0
sprite = {{ kind = "md3", player = "{major}", weapon = "{bfg}" }}

[[spawn]]
prefab = "hero"
position = [8.0, 2.0]
count = {count}
spacing = [0.24, 0.04]
velocity = [1.5, 0.0]
"""


def crowd(tmp_path, count: int) -> ConfiguredGame:
    path = tmp_path / "world.toml"
    path.write_text(WORLD.format(major=shared_md3(MAJOR), bfg=shared_md3(BFG), count=count))
    return ConfiguredGame(path, input_source=ScriptedInput.steps([]))


@pytest.mark.parametrize("count", [1, 100])
def test_players_draw_in_one_draw_per_surface(tmp_path, gl_context, count):
    from popecs.render import RenderTarget

    game = crowd(tmp_path, count)
    game.run_steps(30)  # running: the legs play LEGS_RUN, each player at its own phase
    surface = RenderTarget(gl_context, 480, 120)
    renderer = make_renderer(game, surface)
    try:
        stats = renderer.draw()
        mesh = renderer.md3.meshes[0]
        surfaces = mesh.draw_calls()
        assert surfaces == 5  # l_lower, u_torso, h_head and the BFG's two
        assert stats.by_kind["md3"] == surfaces, "one draw per surface however many players (<= 3 is the target)"
        (batch,) = [b for b in renderer.pack() if b.kind == "md3"]  # one batch: every player of the one model
        shown = len(batch.pos)
        assert shown >= min(count, 50), "most of the crowd is in view"
        assert stats.instances == surfaces * shown  # each draw drew every player in view
        assert lit_mask(surface.read_pixels()).sum() > 40 * shown ** 0.5
    finally:
        renderer.release()
        surface.release()


def test_the_sprite_colour_tints_each_player_in_the_world(tmp_path, gl_context):
    """The world's ``color`` column rides to the MD3 draw: a player turned pure red draws no green or blue."""

    from popecs.render import RenderTarget

    game = crowd(tmp_path, 2)
    cols = game.world.columns
    rows = game.prefab_rows("hero")
    surface = RenderTarget(gl_context, 480, 120)
    renderer = make_renderer(game, surface)
    try:
        renderer.draw()
        white = surface.read_pixels()[..., :3].astype(int)
        cols.color[rows] = (1.0, 0.0, 0.0, 1.0)
        (batch,) = [b for b in renderer.pack() if b.kind == "md3"]
        assert batch.colors is not None and (batch.colors[:, :3] == (1.0, 0.0, 0.0)).all()
        renderer.draw()
        red = surface.read_pixels()[..., :3].astype(int)
        drawn = white.sum(axis=-1) > 0  # the background is black
        assert lit_mask(white).sum() > 50
        assert (red[~drawn] == 0).all(), "the same pixels are drawn"
        assert red[drawn][:, 1:].max() <= 2 and red[drawn][:, 0].max() > 60, "the players keep only their red"
    finally:
        renderer.release()
        surface.release()
