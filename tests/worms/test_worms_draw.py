"""Worms on screen: segments of every side count are one draw (composite looks), and show their sides."""
from worms_helpers import bare_game, place_worm

from games.worms.rules import SIDES_COLUMN
from popecs.loop.runner import draw_frame, make_renderer
from popecs.render.context import create_headless


def test_segments_with_different_side_counts_are_one_draw_and_show_their_sides():
    game = bare_game(player_at=(-18.0, -10.0))
    worm = place_worm(game, (-4.0, 0.0), 3, step=(4.0, 0.0))  # far apart: three separate shapes
    cols = game.world.columns
    for entity, count in zip(worm, (5, 4, 3), strict=True):
        cols.column(SIDES_COLUMN)[game.world.row_of(entity)] = count
    game.run_steps(1)
    book = game.prefabs.sprite_book
    for entity, count in zip(worm, (5, 4, 3), strict=True):
        look = book.composites[int(cols.sprite_layer[game.world.row_of(entity)])]
        assert [(p.shape, p.sides) for p in look.parts] == [("polygon", count)]
    renderer = make_renderer(game, create_headless(400, 240))
    try:
        draw_frame(game, renderer, 1.0, None, False)
        assert renderer.stats.by_kind.get("composite") == 1, renderer.stats.by_kind
        assert "polygon" not in renderer.stats.by_kind
        pixels = renderer.surface.read_pixels()
    finally:
        renderer.release()
        renderer.surface.release()
    # a pentagon covers more of its circle than a square, a square more than a triangle
    lit = (pixels[..., 0] > 150) | (pixels[..., 1] > 150)
    cam = renderer.camera
    areas = []
    for entity in worm:
        x, y = cam.world_to_screen(tuple(cols.pos[game.world.row_of(entity)]))
        box = lit[int(y) - 12:int(y) + 13, int(x) - 12:int(x) + 13]
        areas.append(int(box.sum()))
    assert areas[0] > areas[1] > areas[2] > 0, areas
