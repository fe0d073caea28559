"""Instanced MD2 rendering read back from the framebuffer: poses, blending, skins, draw calls."""
import logging

import numpy as np
import pytest

from popecs.camera import Camera
from popecs.render.md2_renderer import MD2Renderer, scale_for_radius
from popecs.render.skins import CHECKER_COLORS
from tests.render.conftest import lit_mask, shared_model
from tests.render.md2_fixtures import LEAN, leaning_box, two_colour_skin

pytestmark = pytest.mark.gl


@pytest.fixture
def md2r(gl_context):
    return MD2Renderer(gl_context)


@pytest.fixture
def box():
    return leaning_box()


def render_box(target, md2r, mesh, frame_a, frame_b, blend, heading=0.0):
    cam = Camera((0, 0, 16, 9), target.size, show_fraction=1.0)
    target.clear((0, 0, 0, 1))
    md2r.draw(mesh, cam, np.array([[8.0, 4.5]]), heading, 0.15, frame_a, frame_b, blend)
    return target.read_pixels(), cam


def top_row_centre(mask: np.ndarray) -> float:
    rows = np.nonzero(mask.any(axis=1))[0]
    top = rows.min() + 2
    return float(np.nonzero(mask[top])[0].mean())


def test_model_renders_upright_and_non_empty(make_target, md2r, box):
    target = make_target(320, 180)
    mesh = md2r.upload(box, skin=two_colour_skin())
    px, _cam = render_box(target, md2r, mesh, 0, 0, 0.0)
    mask = lit_mask(px)
    ys, xs = np.nonzero(mask)
    assert mask.sum() > 100
    height, width = ys.max() - ys.min() + 1, xs.max() - xs.min() + 1
    assert height > 4 * width, "the z-up model stands upright in the y-up world"
    assert md2r.stats.draw_calls == 1


def test_silhouette_changes_between_frames_and_halfway_lies_between(make_target, md2r, box):
    target = make_target(320, 180)
    mesh = md2r.upload(box, skin=two_colour_skin())
    m0 = lit_mask(render_box(target, md2r, mesh, 0, 0, 0.0)[0])
    m1 = lit_mask(render_box(target, md2r, mesh, 1, 1, 0.0)[0])
    mh = lit_mask(render_box(target, md2r, mesh, 0, 1, 0.5)[0])
    assert (m0 ^ m1).sum() > 0.3 * m0.sum(), "leaning changes the silhouette"
    c0, c1, ch = top_row_centre(m0), top_row_centre(m1), top_row_centre(mh)
    assert c1 > c0 + 10, "the top leans toward +x at heading 0"
    assert ch == pytest.approx((c0 + c1) / 2, abs=2.0)


def test_heading_pi_faces_minus_x(make_target, md2r, box):
    target = make_target(320, 180)
    mesh = md2r.upload(box, skin=two_colour_skin())
    px, cam = render_box(target, md2r, mesh, 1, 1, 0.0)
    right = top_row_centre(lit_mask(px))
    left = top_row_centre(lit_mask(render_box(target, md2r, mesh, 1, 1, 0.0, heading=np.pi)[0]))
    mid = cam.world_to_screen((8.0, 4.5))[0]
    assert right > mid + 10
    assert left == pytest.approx(2 * mid - right, abs=2.0), "the lean is mirrored"


def test_skin_colours_appear(make_target, md2r, box):
    target = make_target(320, 180)
    mesh = md2r.upload(box, skin=two_colour_skin())
    px = render_box(target, md2r, mesh, 0, 0, 0.0)[0]
    lit = px[lit_mask(px)][:, :3].astype(int)
    assert (lit[:, 1] > 3 * (lit[:, 0] + lit[:, 2] + 1)).mean() > 0.95, "green skin half"


def test_missing_skin_draws_a_checker_and_warns_once(make_target, md2r, box, tmp_path, caplog):
    missing = tmp_path / "no_such_skin.pcx"
    with caplog.at_level(logging.WARNING, logger="popecs.render.skins"):
        mesh = md2r.upload(box, skin=missing)
        md2r.upload(box, skin=missing)
    warnings = [r for r in caplog.records if "no_such_skin.pcx" in r.getMessage()]
    assert len(warnings) == 1
    assert mesh.skin_is_checker
    target = make_target(320, 180)
    cam = Camera((0, 0, 16, 9), target.size, show_fraction=1.0)
    target.clear((0, 0, 0, 1))
    md2r.draw(mesh, cam, np.array([[8.0, 4.5]]), 0.0, 0.3, 0, 0, 0.0)
    lit = target.read_pixels()[lit_mask(target.read_pixels())][:, :3].astype(int)
    magenta = (lit[:, 0] > 100) & (lit[:, 2] > 100) & (lit[:, 1] < 40)
    assert magenta.mean() > 0.2, f"checker colour {CHECKER_COLORS[0]} is visible"


def test_skin_file_is_loaded_and_drawn(make_target, md2r, box, tmp_path):
    from PIL import Image

    skin = two_colour_skin()
    skin[:, :64, :3] = (220, 110, 0)  # the half the box samples: orange, a colour no default texture has
    path = tmp_path / "box.png"
    Image.fromarray(skin, "RGBA").save(path)
    mesh = md2r.upload(box, skin=path)
    assert not mesh.skin_is_checker
    target = make_target(320, 180)
    target.clear((0, 0, 0, 1))
    empty = target.read_pixels()
    px = render_box(target, md2r, mesh, 0, 0, 0.0)[0]
    drawn = lit_mask(px)
    assert drawn.sum() > 100 and not lit_mask(empty).any(), "the box is drawn over an empty frame"
    rgb = px[drawn][:, :3].astype(float)
    r, g, b = rgb[:, 0], rgb[:, 1], rgb[:, 2]
    orange = (r > 40) & (np.abs(g / np.maximum(r, 1) - 0.5) < 0.1) & (b < 0.1 * r + 4)
    assert orange.mean() > 0.95, f"the file's orange (r = 2 g, no blue) is drawn; mean colour {rgb.mean(axis=0)}"


def test_one_draw_call_for_1000_instances_and_gpu_matches_cpu(make_target, md2r, box):
    target = make_target(320, 180)
    cam = Camera((0, 0, 16, 9), target.size, show_fraction=1.0)
    mesh = md2r.upload(box, skin=two_colour_skin())
    rng = np.random.default_rng(3)
    n = 1000
    pos = rng.uniform([0, 0], [16, 9], size=(n, 2))
    args = (pos, rng.uniform(0, 6.3, n), 0.02, rng.integers(0, 3, n), rng.integers(0, 3, n), rng.uniform(0, 1, n))
    md2r.stats.begin_frame()
    target.clear((0, 0, 0, 1))
    md2r.draw(mesh, cam, *args)
    assert (md2r.stats.draw_calls, md2r.stats.instances) == (1, n)
    gpu = target.read_pixels()
    target.clear((0, 0, 0, 1))
    md2r.draw_cpu(mesh, cam, *[a[:50] if np.ndim(a) else a for a in args])
    cpu = target.read_pixels()
    target.clear((0, 0, 0, 1))
    md2r.draw(mesh, cam, *[a[:50] if np.ndim(a) else a for a in args])
    assert np.abs(target.read_pixels().astype(int) - cpu.astype(int)).max() <= 8
    assert lit_mask(gpu).sum() > lit_mask(cpu).sum()


def test_real_sydney_model_is_skinned_and_animates(make_target, md2r):
    import popecs.md2 as md2

    path = shared_model("irrlicht_sydney.md2")
    model = md2.load(path)
    mesh = md2r.upload(model, model_path=path)
    assert not mesh.skin_is_checker, "irrlicht_sydney.bmp found beside the model"
    target = make_target(240, 240)
    cam = Camera((0, 0, 4, 4), target.size, show_fraction=1.0)
    masks = []
    for frame in (0, 185):
        target.clear((0, 0, 0, 1))
        md2r.draw(mesh, cam, np.array([[2.0, 2.0]]), 0.0, scale_for_radius(model, 1.5), frame, frame, 0.0)
        px = target.read_pixels()
        masks.append(lit_mask(px))
        if frame == 0:
            ys, xs = np.nonzero(masks[-1])
            assert np.ptp(ys) > 2 * np.ptp(xs), "standing upright"
            skin = md2.load_skin(md2.find_skin(path, model))[..., :3].reshape(-1, 3).mean(axis=0)
            seen = px[masks[-1]][:, :3].mean(axis=0)
            assert np.allclose(seen / seen.sum(), skin / skin.sum(), atol=0.08), "the skin's colours"
    assert (masks[0] ^ masks[1]).sum() > 0.3 * masks[0].sum(), "death pose differs from stand"


FACING_WORLD = """
[game]
name = "facing"
title = "Facing"
background = [0.0, 0.0, 0.0]

[world]
width = 16.0
height = 9.0

[camera]
track = false

[forces.gravity]
type = "gravity"
intensity = 25.0
direction = [0.0, -1.0]

[prefabs.critter]
tags = ["Player"]
radius = 2.0
max_speed = 40.0
edge = "clamp"
forces = ["gravity"]
listener = { type = "hopper", walk_speed = 3.0 }
sprite = { kind = "md2", model = "critter.md2", skin = "critter.png" }

[[spawn]]
prefab = "critter"
position = [8.0, 2.0]
"""


def lean_px(mask: np.ndarray) -> float:
    """How far right (pixels) the top of a silhouette lies from its bottom."""
    rows = np.nonzero(mask.any(axis=1))[0]
    return top_row_centre(mask) - float(np.nonzero(mask[rows.max() - 2])[0].mean())


def test_md2_critter_faces_the_way_it_walks_in_the_world(make_target, tmp_path):
    """Walking left turns a configured MD2 critter to face -x (animation system + world renderer), and it stays so."""
    from PIL import Image

    from popecs.config.game import ConfiguredGame
    from popecs.input import ScriptedInput
    from popecs.loop.runner import make_renderer
    from popecs.md2 import save
    from popecs.md2.builder import build_model
    from tests.render.md2_fixtures import BOX_TRIANGLES, box_frame

    uv = np.tile([[16, 16], [48, 16], [48, 48], [16, 48]], (2, 1))
    leaning = build_model([("stand01", box_frame(LEAN))], BOX_TRIANGLES, texcoords_px=uv, skin_width=128,
                          skin_height=64)  # its only pose leans toward the way it faces
    (tmp_path / "critter.md2").write_bytes(save(leaning))
    Image.fromarray(two_colour_skin(), "RGBA").save(tmp_path / "critter.png")
    (tmp_path / "world.toml").write_text(FACING_WORLD)
    game = ConfiguredGame(tmp_path / "world.toml")
    game.input.source = ScriptedInput.steps([(0, "right", 30), (30, "left", 30)])  # then nothing: it stands
    renderer = make_renderer(game, make_target(320, 180))
    leans, headings = [], []
    for _ in range(3):  # after walking right, after walking left, after standing still
        game.run_steps(30)
        headings.append(float(game.world.columns.heading[game.world.row_of(game.player)]))
        renderer.draw(1.0)
        mask = lit_mask(renderer.surface.read_pixels())
        assert mask.sum() > 200, "the critter is drawn"
        leans.append(lean_px(mask))
    assert headings == [0.0, pytest.approx(np.pi), pytest.approx(np.pi)]
    right, left, standing = leans
    assert right > 10, f"walking right it faces +x (top {right:.1f} px right of its feet)"
    assert left == pytest.approx(-right, abs=3.0), f"walking left it faces -x: lean {left:.1f} px, mirrored {right:.1f}"
    assert standing == pytest.approx(left, abs=0.5), "standing still it keeps facing left"
