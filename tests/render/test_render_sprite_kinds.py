"""Composite, bubble and flipbook sprites and the rotate flag, read back from the framebuffer.

A composite's nose part points the way the body faces (right at heading 0,
up at pi/2, half way between at the interpolated moment); rotate = false
polygons and rotate = true pictures turn (or not) as flagged; bubbles are
hollow; a flipbook shows the cell its age and fps say; and however many
sprites there are, each kind is one draw call (every composite prefab's
parts together in one).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from PIL import Image

from popecs.camera import Camera
from popecs.ecs import World
from popecs.physics import Border
from popecs.render.components import Sprite, add_sprite_columns, sprite_row_values
from popecs.render.sprite_book import Composite, Part, SpriteBook, drawn_headings
from popecs.render.world_renderer import WorldRenderer
from tests.render.conftest import REPO, lit_mask, red_mask

pytestmark = pytest.mark.gl

SIZE = (320, 180)
BLUE_BODY = (0.2, 0.4, 1.0, 1.0)
NOSE = Part("polygon", offset=(1.3, 0.0), scale=0.4, sides=3, color=(1.0, 0.0, 0.0, 1.0))
SHIP = Composite((Part("circle", scale=0.9), NOSE))
#: four 8x8 cells, left to right: red, green, blue, white
CELL_COLOURS = [(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)]


def world_with(sprite: Sprite, book: SpriteBook, positions, *, heading: float = 0.0, radius: float = 1.0) -> World:
    """A 16x9 world with one body of ``sprite`` at each position (its book entry as its layer)."""
    world = World(border=Border(0, 0, 16, 9))
    add_sprite_columns(world)
    positions = np.asarray(positions, dtype=np.float64).reshape(-1, 2)
    extra = sprite_row_values(sprite, book.add_sprite(sprite))
    world.spawn_many(len(positions), lambda: (sprite,), positions=positions,
                     body=dict(radius=radius, heading=heading, extra=extra))
    return world


def camera(target) -> Camera:
    return Camera((0, 0, 16, 9), target.size, show_fraction=1.0)


def draw(target, world, book, alpha: float = 1.0, step: float = 0.0):
    renderer = WorldRenderer(target, world, camera(target), background=(0, 0, 0), book=book, step=step)
    stats = renderer.draw(alpha)
    pixels = target.read_pixels().copy()
    renderer.release()
    return pixels, stats


def centroid(mask: np.ndarray) -> np.ndarray:
    ys, xs = np.nonzero(mask)
    assert len(xs), "nothing of that colour was drawn"
    return np.array([xs.mean() + 0.5, ys.mean() + 0.5])


def nose_direction(pixels, cam, centre) -> float:
    """The angle (world radians, y up) from the body's centre to the red nose's centroid."""
    nose = centroid(red_mask(pixels))
    body = cam.world_to_screen(centre)
    return math.atan2(-(nose[1] - body[1]), nose[0] - body[0])


@pytest.mark.parametrize("heading", [0.0, math.pi / 2, math.pi, -2.5])
def test_composite_parts_turn_with_the_heading(make_target, heading):
    target = make_target(*SIZE)
    book = SpriteBook()
    ship = Sprite(kind="composite", parts=SHIP.parts, color=BLUE_BODY)
    world = world_with(ship, book, [(8.0, 4.5)], heading=heading)
    pixels, stats = draw(target, world, book)
    assert stats.by_kind == {"composite": 1}
    assert (np.remainder(nose_direction(pixels, camera(target), (8.0, 4.5)) - heading + math.pi, 2 * math.pi)
            - math.pi) == pytest.approx(0.0, abs=0.03)
    distance = np.linalg.norm(centroid(red_mask(pixels)) - camera(target).world_to_screen((8.0, 4.5)))
    assert distance * camera(target).pixel_size() == pytest.approx(1.3, abs=0.08), "the nose sits at its offset"
    # the body part takes the body's colour: blue at the centre
    cx, cy = camera(target).world_to_screen((8.0, 4.5)).astype(int)
    r, g, b = pixels[cy, cx, :3].astype(int)
    assert b > 200 and r < 80, (r, g, b)


def test_nose_right_at_heading_0_and_up_at_half_pi(make_target):
    """The issue's own check, in screen terms: right of the centre at 0, above it at pi/2."""
    target = make_target(*SIZE)
    book = SpriteBook()
    ship = Sprite(kind="composite", parts=SHIP.parts, color=BLUE_BODY)
    centre = camera(target).world_to_screen((8.0, 4.5))
    right = centroid(red_mask(draw(target, world_with(ship, book, [(8.0, 4.5)], heading=0.0), book)[0])) - centre
    up = centroid(red_mask(draw(target, world_with(ship, book, [(8.0, 4.5)], heading=math.pi / 2), book)[0])) - centre
    assert right[0] > 20 and abs(right[1]) < 2
    assert up[1] < -20 and abs(up[0]) < 2


def test_composites_turn_the_short_way_between_steps(make_target):
    """Drawn at alpha = 0.5 between headings 3.0 and -3.0, the nose points at pi (not back through 0)."""
    target = make_target(*SIZE)
    book = SpriteBook()
    ship = Sprite(kind="composite", parts=SHIP.parts, color=BLUE_BODY)
    world = world_with(ship, book, [(8.0, 4.5)], heading=-3.0)
    world.columns.prev_heading[:] = 3.0
    pixels, _ = draw(target, world, book, alpha=0.5)
    angle = nose_direction(pixels, camera(target), (8.0, 4.5))
    assert abs(abs(angle) - math.pi) < 0.05, angle
    assert drawn_headings(np.array([-3.0]), np.array([3.0]), 0.5)[0] == pytest.approx(math.pi)
    assert drawn_headings(np.array([1.0]), np.array([0.0]), 0.25)[0] == pytest.approx(0.25)


def test_rotate_flag_stops_polygons_and_turns_pictures(make_target, tmp_path):
    target = make_target(*SIZE)
    book = SpriteBook()
    fixed = Sprite(kind="polygon", sides=3, color=(1, 0, 0, 1), rotate=False)
    turning = Sprite(kind="polygon", sides=3, color=(1, 0, 0, 1))
    at_0 = draw(target, world_with(fixed, book, [(8, 4.5)], heading=0.0, radius=2.0), book)[0]
    at_1 = draw(target, world_with(fixed, book, [(8, 4.5)], heading=1.0, radius=2.0), book)[0]
    np.testing.assert_array_equal(at_0, at_1)
    turned = draw(target, world_with(turning, book, [(8, 4.5)], heading=1.0, radius=2.0), book)[0]
    assert (lit_mask(turned) != lit_mask(at_0)).sum() > 200, "a polygon without the flag turns with its heading"
    # a picture red on its right half, blue on its left: rotate = true turns the red half to the top at pi/2
    sheet = tmp_path / "half.png"
    pic = np.zeros((16, 16, 4), np.uint8)
    pic[:, :, 3] = 255
    pic[:, 8:, 0] = 255
    pic[:, :8, 2] = 255
    Image.fromarray(pic, "RGBA").save(sheet)
    for rotate, top_is_red in ((True, True), (False, False), (None, False)):
        image = Sprite(kind="image", image=str(sheet), rotate=rotate)
        book = SpriteBook()
        pixels = draw(target, world_with(image, book, [(8, 4.5)], heading=math.pi / 2, radius=2.0), book)[0]
        red = centroid(red_mask(pixels)) - camera(target).world_to_screen((8, 4.5))
        if top_is_red:
            assert red[1] < -10 and abs(red[0]) < 2, red
        else:
            assert red[0] > 10 and abs(red[1]) < 2, red


def test_bubbles_are_hollow_rings(make_target):
    target = make_target(*SIZE)
    book = SpriteBook()
    bubble = Sprite(kind="bubble", color=(0.0, 1.0, 0.0, 1.0), width=0.1)
    pixels, stats = draw(target, world_with(bubble, book, [(8, 4.5)], radius=2.0), book)
    assert stats.by_kind == {"bubbles": 1}
    cam = camera(target)
    px = 1.0 / cam.pixel_size()  # pixels per world unit
    cx, cy = cam.world_to_screen((8, 4.5))
    lit = lit_mask(pixels)
    ys, xs = np.nonzero(lit)
    r = np.hypot(xs + 0.5 - cx, ys + 0.5 - cy) / px
    assert r.min() > 1.75 and r.max() < 2.05, "lit only on the ring: outer radius 2, width 0.2"
    assert not lit[int(cy), int(cx)], "the middle is empty"
    for angle in np.linspace(0, 2 * math.pi, 12, endpoint=False):  # closed all the way round
        x, y = cx + 1.9 * px * math.cos(angle), cy - 1.9 * px * math.sin(angle)
        assert lit[int(y), int(x)], f"a gap in the ring at {angle:.2f} rad"


def four_cell_sheet(tmp_path):
    """A 32x8 sheet of four 8x8 cells in the CELL_COLOURS."""
    pic = np.zeros((8, 32, 4), np.uint8)
    for k, colour in enumerate(CELL_COLOURS):
        pic[:, 8 * k:8 * k + 8, :3] = colour
    pic[:, :, 3] = 255
    path = tmp_path / "cells.png"
    Image.fromarray(pic, "RGBA").save(path)
    return path


@pytest.mark.parametrize("age, cell", [(0.0, 0), (0.19, 0), (0.21, 1), (0.65, 3), (0.81, 0), (1.45, 3)])
def test_flipbook_shows_the_cell_of_its_age_at_its_fps(make_target, tmp_path, age, cell):
    """5 cells per second, 4 cells: the cell shown at age t is floor(5 t) mod 4."""
    target = make_target(*SIZE)
    book = SpriteBook()
    image = Sprite(kind="image", image=str(four_cell_sheet(tmp_path)), frame=(8, 8), fps=5.0)
    world = world_with(image, book, [(8, 4.5)], radius=1.5)
    world.columns.age[:] = age
    pixels, stats = draw(target, world, book)
    assert stats.by_kind == {"image": 1}
    cx, cy = camera(target).world_to_screen((8, 4.5)).astype(int)
    assert tuple(pixels[cy, cx, :3]) == CELL_COLOURS[cell]


def test_flipbook_plays_at_the_interpolated_moment(make_target, tmp_path):
    """Drawn at alpha between two steps, the clock is the last step's age less (1 - alpha) steps."""
    target = make_target(*SIZE)
    book = SpriteBook()
    image = Sprite(kind="image", image=str(four_cell_sheet(tmp_path)), frame=(8, 8), fps=5.0)
    world = world_with(image, book, [(8, 4.5)], radius=1.5)
    world.columns.age[:] = 0.22  # cell 1 at the last step; 0.22 - 0.5 * 0.1 = 0.17 is still cell 0
    cx, cy = camera(target).world_to_screen((8, 4.5)).astype(int)
    assert tuple(draw(target, world, book, alpha=1.0, step=0.1)[0][cy, cx, :3]) == CELL_COLOURS[1]
    assert tuple(draw(target, world, book, alpha=0.5, step=0.1)[0][cy, cx, :3]) == CELL_COLOURS[0]


def test_first_frame_and_frames_pick_a_loop_of_the_sheet(make_target, tmp_path):
    target = make_target(*SIZE)
    book = SpriteBook()
    image = Sprite(kind="image", image=str(four_cell_sheet(tmp_path)), frame=(8, 8), fps=1.0, first_frame=1, frames=2)
    world = world_with(image, book, [(8, 4.5)], radius=1.5)
    cx, cy = camera(target).world_to_screen((8, 4.5)).astype(int)
    shown = []
    for age in (0.5, 1.5, 2.5):
        world.columns.age[:] = age
        shown.append(tuple(draw(target, world, book)[0][cy, cx, :3]))
    assert shown == [CELL_COLOURS[1], CELL_COLOURS[2], CELL_COLOURS[1]]


def test_the_bundled_coin_spins_at_its_fps(make_target):
    """The coin sheet's face narrows to its edge at cell 2 (a quarter turn): 10 fps puts that at age 0.2 s."""
    target = make_target(*SIZE)
    book = SpriteBook()
    coin = Sprite(kind="image", image=str(REPO / "content" / "models" / "coin_sheet.png"), frame=(32, 32), fps=10)
    world = world_with(coin, book, [(8, 4.5)], radius=3.0)
    widths = []
    for age in (0.05, 0.15, 0.25, 0.45):  # cells 0, 1, 2, 4
        world.columns.age[:] = age
        lit = lit_mask(draw(target, world, book)[0])
        xs = np.nonzero(lit.any(axis=0))[0]
        widths.append(xs.max() - xs.min() + 1)
    full, tilted, edge, back = widths
    assert full > tilted > 2 * edge and back == pytest.approx(full, abs=3), widths


def test_each_kind_is_one_draw_call_from_ten_to_ten_thousand(make_target, tmp_path):
    """Three composite prefabs, bubbles and two sheets: 4 draws at 30 sprites and at 30,000 (all parts in one)."""
    target = make_target(*SIZE)
    book = SpriteBook()
    sprites = [Sprite(kind="composite", parts=SHIP.parts),
               Sprite(kind="composite", parts=(Part("ring"), Part("line", start=(0, 0), end=(1.5, 0)))),
               Sprite(kind="composite", parts=(Part("polygon", sides=5),)),
               Sprite(kind="bubble"),
               Sprite(kind="image", image=str(four_cell_sheet(tmp_path)), frame=(8, 8)),
               Sprite(kind="image", image=str(REPO / "content" / "models" / "coin_sheet.png"), frame=(32, 32))]
    counts = []
    for n in (5, 5000):
        world = World(border=Border(0, 0, 16, 9), capacity=6 * n)
        add_sprite_columns(world)
        rng = np.random.default_rng(n)
        for sprite in sprites:
            world.spawn_many(n, lambda s=sprite: (s,), positions=rng.uniform((0, 0), (16, 9), size=(n, 2)),
                             body=dict(radius=0.1, extra=sprite_row_values(sprite, book.add_sprite(sprite))))
        world.columns.heading[:] = rng.uniform(-math.pi, math.pi, len(world.columns))
        stats = draw(target, world, book)[1]
        counts.append((stats.draw_calls, dict(stats.by_kind), stats.instances))
    assert counts[0][:2] == counts[1][:2] == (4, {"composite": 1, "bubbles": 1, "image": 2})
    assert counts[1][2] == 5000 * (2 + 2 + 1) + 5000 + 2 * 5000, "every part of every composite is an instance"


def test_a_gun_reaching_past_the_radius_is_not_culled(make_target):
    """A composite just off screen whose long gun reaches into the view is drawn (its reach, not its radius)."""
    target = make_target(*SIZE)
    book = SpriteBook()
    gun = Sprite(kind="composite", parts=(Part("circle", scale=0.5),
                                          Part("line", start=(0, 0), end=(4, 0), width=0.3, color=(1, 0, 0, 1))))
    world = world_with(gun, book, [(-2.5, 4.5)], heading=0.0)  # the body 2.5 left of the view, the gun reaching in
    pixels, stats = draw(target, world, book)
    assert stats.by_kind == {"composite": 1}
    assert red_mask(pixels)[:, :10].any()


def test_point_and_quad_parts_draw_the_same_pixels(make_target, gl_context):
    """Parts small enough are point sprites (one vertex each), else quads: the same picture either way,
    parts straddling the view's edges included (the points' guard band)."""
    from popecs.render.sprite_book import expand_parts
    from popecs.render.sprites import SpriteRenderer

    target = make_target(*SIZE)
    cam = camera(target)
    book = SpriteBook()
    book.add(Composite((*SHIP.parts, Part("line", start=(0, 0.5), end=(1.4, 0.5), width=0.15),
                        Part("ring", scale=1.1, width=0.1, color=(0, 1, 0, 1)))))
    pos = np.array([[3.0, 4.5], [8, 4.5], [13, 4.5], [-0.5, 2], [16.3, 7], [8, -0.6]])
    rot = np.array([0, np.pi / 2, np.pi, 0.3, 2.0, -1.0])
    pictures = []
    for points in (True, False):
        sprites = SpriteRenderer(gl_context, point_circles=points)
        rows = sprites.part_stream.rows(4 * len(pos))
        n = expand_parts(book.part_table(), np.zeros(len(pos), np.intp), pos, np.full(len(pos), 1.5), rot,
                         np.tile(BLUE_BODY, (len(pos), 1)).astype(np.float32), rows)
        target.clear((0, 0, 0, 1))
        sprites.draw_parts(cam, n, "composite")
        assert sprites.stats.by_kind == {"composite": 1}
        pictures.append(target.read_pixels().astype(int))
        sprites.release()
    assert lit_mask(pictures[0].astype(np.uint8))[:, :5].any(), "the part straddling the left edge shows"
    assert np.abs(pictures[0] - pictures[1]).max() <= 2


def test_a_texture_sprite_is_drawn_as_a_picture_of_one_cell(make_target, tmp_path):
    target = make_target(*SIZE)
    book = SpriteBook()
    texture = Sprite(kind="texture", image=str(four_cell_sheet(tmp_path)))  # the whole sheet, 4 wide by 1 high
    pixels, stats = draw(target, world_with(texture, book, [(8, 4.5)], radius=2.0), book)
    assert stats.by_kind == {"image": 1}
    cam = camera(target)
    for k, x in enumerate((6.5, 7.5, 8.5, 9.5)):  # the 4-by-1 picture spans 8 +- 2 across, 0.5 high
        sx, sy = cam.world_to_screen((x, 4.5)).astype(int)
        assert tuple(pixels[sy, sx, :3]) == CELL_COLOURS[k]
    sx, sy = cam.world_to_screen((8, 5.2)).astype(int)
    assert tuple(pixels[sy, sx, :3]) == (0, 0, 0), "the quad keeps the picture's aspect"


def test_a_sheet_added_after_the_renderer_was_made_is_drawn(make_target, tmp_path):
    """A rules module may add a flipbook look while playing: its picture is loaded once, on the next frame."""
    target = make_target(*SIZE)
    book = SpriteBook()
    world = world_with(Sprite(kind="bubble"), book, [(4, 4.5)])
    renderer = WorldRenderer(target, world, camera(target), background=(0, 0, 0), book=book)
    image = Sprite(kind="image", image=str(four_cell_sheet(tmp_path)), frame=(8, 8))
    world.spawn(image, body=dict(position=(8, 4.5), radius=1.0, extra=sprite_row_values(image, book.add_sprite(image))))
    stats = renderer.draw()
    assert stats.by_kind == {"bubbles": 1, "image": 1} and len(renderer.sheets) == 1
    cx, cy = camera(target).world_to_screen((8, 4.5)).astype(int)
    assert tuple(target.read_pixels()[cy, cx, :3]) == CELL_COLOURS[0]
    renderer.release()
