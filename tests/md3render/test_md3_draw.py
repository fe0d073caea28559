"""MD3 drawing read back from the framebuffer: one draw per surface, GPU blending, parts where the tags put them."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.render.md2_viewer import orbit_matrix
from popecs.render.md3_renderer import MD3Renderer
from popecs.render.md3_rig import PartPlacement
from tests.md3render.conftest import BFG, MAJOR, lit_mask, shared_md3, solid
from popecs.render.md3_shapes import box_player as player

pytestmark = pytest.mark.gl

COLOURS = {"lower": (220, 40, 40), "upper": (40, 220, 40), "head": (40, 40, 220), "weapon": (230, 230, 40)}
VIEW = orbit_matrix(0.0, 0.0, 3.2, 1.0)  # from +z: the player faces +x, to the right of the picture


def pose(rig, n, legs="LEGS_IDLE", torso="TORSO_STAND", t=0.0):
    a = rig.animations
    return (a.frames(np.full(n, a.index(legs)), np.full(n, t)), a.frames(np.full(n, a.index(torso)), np.full(n, t)))


def coloured(renderer, rig):
    skins = {part: {s.name: solid(COLOURS[part]) for s in model.surfaces} for part, model in rig.parts().items()}
    return renderer.upload_player(rig, skins)


def colour_mask(px, rgb):
    p = px[..., :3].astype(int)
    want = np.array(rgb) > 128
    return (p[..., want] > 60).all(axis=-1) & (p[..., ~want] < 40).all(axis=-1)


@pytest.mark.parametrize("count", [1, 100])
def test_one_draw_per_surface_however_many_players(gl_context, make_target, count):
    rig = player()
    renderer = MD3Renderer(gl_context)
    mesh = coloured(renderer, rig)
    target = make_target(128, 128)
    target.use()
    pos = np.column_stack([np.linspace(-1, 1, count), np.zeros(count), np.zeros(count)])
    renderer.stats.begin_frame()
    assert renderer.draw_player(mesh, VIEW, pos, 0.0, rig.unit_scale * 0.2, *pose(rig, count)) == count
    surfaces = sum(len(m.surfaces) for m in rig.parts().values())
    assert surfaces == 5 and mesh.draw_calls() == 5
    assert renderer.stats.draw_calls == 5 == renderer.stats.by_kind["md3"]
    assert renderer.stats.instances == 5 * count
    assert lit_mask(target.read_pixels()).sum() > 50


def test_parts_stand_on_each_other_with_the_gun_forward(gl_context, make_target):
    rig = player()
    renderer = MD3Renderer(gl_context)
    mesh = coloured(renderer, rig)
    target = make_target(200, 200)
    target.use()
    renderer.draw_player(mesh, VIEW, np.zeros((1, 3)), 0.0, rig.unit_scale, *pose(rig, 1))
    px = target.read_pixels()  # row 0 at the top
    centre = {}
    for part, rgb in COLOURS.items():
        ys, xs = np.nonzero(colour_mask(px, rgb))
        assert len(ys) > 20, f"{part} is drawn in its skin colour"
        centre[part] = (ys.mean(), xs.mean())
    assert centre["head"][0] < centre["upper"][0] < centre["lower"][0], "head above torso above legs"
    assert centre["weapon"][1] > centre["upper"][1] + 10, "the gun points the way the player faces (+x)"


def test_the_gpu_blend_between_two_frames_is_the_frame_between(gl_context, make_target):
    rig = player()  # the legs move 0.5 units along x per frame: frame 1 is halfway from frame 0 to frame 2
    renderer = MD3Renderer(gl_context)
    mesh = coloured(renderer, rig)
    lower = mesh.parts["lower"]

    def draw(fa, fb, blend):
        target = make_target(160, 160)
        target.use()
        origin = np.zeros((1, 3))
        matrix = np.array([np.eye(3) * 0.05])
        renderer.draw(lower, VIEW, PartPlacement(origin, matrix, np.array([fa]), np.array([fb]),
                                                 np.array([blend], np.float32)))
        return target.read_pixels().astype(int)

    halfway, frame1, frame0 = draw(0, 2, 0.5), draw(1, 1, 0.0), draw(0, 0, 0.0)
    assert np.abs(halfway - frame1).max() <= 8
    assert np.abs(frame0 - frame1).max() > 100, "the frames differ, so the blend is tested"


def real_entry(weapon=True):
    from popecs.render.md3_plugin import load_rig

    return load_rig(shared_md3(MAJOR), "default", shared_md3(BFG) if weapon else None)


def test_the_real_player_is_textured_and_recognisable(gl_context, make_target):
    entry = real_entry()
    renderer = MD3Renderer(gl_context)
    mesh = renderer.upload_player(entry.rig, entry.skin_images())
    assert not any(s.skin_is_checker for m in mesh.parts.values() for s in m.surfaces), "every skin image is found"
    view = orbit_matrix(0.5, 0.15, 3.2, 1.0)
    boxes = {}
    for part, part_mesh in mesh.parts.items():  # each part alone, placed as in the whole player
        target = make_target(256, 256)
        target.use()
        placed = entry.rig.place(np.zeros((1, 3)), 0.0, entry.rig.unit_scale, *pose(entry.rig, 1))
        renderer.draw(part_mesh, view, placed[part])
        ys, xs = np.nonzero(lit_mask(target.read_pixels()))
        assert len(ys) > 100, f"{part} shows"
        boxes[part] = (ys.min(), ys.max(), xs.min(), xs.max(), ys.mean())
    head, upper, lower, gun = (boxes[k] for k in ("head", "upper", "lower", "weapon"))
    assert head[4] < upper[4] < lower[4], "head above torso above legs (rows grow downward)"
    assert upper[0] - 10 <= head[1] <= upper[1], "the head sits on the shoulders"
    assert lower[0] <= upper[1] + 5 and upper[1] <= lower[1], "the torso sits on the hips"
    overlap_rows = min(gun[1], upper[1]) - max(gun[0], upper[0])
    overlap_cols = min(gun[3], upper[3]) - max(gun[2], upper[2])
    assert overlap_rows > 10 and overlap_cols > 10, "the weapon is held at the torso (on tag_weapon)"

    target = make_target(256, 256)
    target.use()
    renderer.draw_player(mesh, view, np.zeros((1, 3)), 0.0, entry.rig.unit_scale, *pose(entry.rig, 1))
    px = target.read_pixels()
    ys, xs = np.nonzero(lit_mask(px))
    height = ys.max() - ys.min()
    assert 0.55 * 256 < height < 0.95 * 256, "the player fills most of the picture's height, feet to head"
    assert abs((ys.max() + ys.min()) / 2 - 128) < 20, "centred vertically"
    colours = px[ys, xs, :3].astype(int)
    assert colours.std(axis=0).mean() > 12, "textured: many colours, not one flat shade"
    magenta = (colours[:, 0] > 200) & (colours[:, 1] < 40) & (colours[:, 2] > 200)
    assert magenta.mean() < 0.01, "no missing-skin checker"


def test_each_instance_takes_its_own_tint_in_one_draw_per_surface(gl_context, make_target):
    """Two white players in the same draws: one tinted red, one blue, each part of each takes its tint."""
    rig = player()
    renderer = MD3Renderer(gl_context)
    skins = {part: {s.name: solid((255, 255, 255)) for s in model.surfaces} for part, model in rig.parts().items()}
    mesh = renderer.upload_player(rig, skins)
    target = make_target(200, 100)
    target.use()
    view = orbit_matrix(0.0, 0.0, 3.2, 2.0)
    pos = np.array([[-0.8, 0.0, 0.0], [0.8, 0.0, 0.0]])
    renderer.stats.begin_frame()
    renderer.draw_player(mesh, view, pos, 0.0, rig.unit_scale * 0.6, *pose(rig, 2),
                         tints=np.array([[1.0, 0.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]]))
    assert renderer.stats.draw_calls == 5  # the tints ride in the instance rows: still one draw per surface
    px = target.read_pixels()
    left, right = px[:, :100], px[:, 100:]
    red, blue = (220, 0, 0), (0, 0, 220)
    assert colour_mask(left, red).sum() > 100 and colour_mask(left, blue).sum() == 0
    assert colour_mask(right, blue).sum() > 100 and colour_mask(right, red).sum() == 0
    # untinted (the default) draws the skin as it is: white, lit
    target.clear((0.0, 0.0, 0.0, 1.0))
    renderer.draw_player(mesh, view, pos, 0.0, rig.unit_scale * 0.6, *pose(rig, 2))
    lit = target.read_pixels()[..., :3].astype(int)
    grey = lit_mask(lit) & (np.ptp(lit, axis=-1) < 8)
    assert grey.sum() > 0.9 * lit_mask(lit).sum() > 200
