"""The rig places N players in bulk: the torso on lower's tag_torso, the head and gun on the torso's tags."""
from __future__ import annotations

import math

import numpy as np
import pytest

from popecs.render.md3_rig import MODEL_TO_WORLD, PlayerAnimation, PlayerAnimations, base_placement
from popecs.render.md3_shapes import box_player as player


def standing(rig, n):
    legs_id, torso_id = rig.standing()
    legs = rig.animations.frames(np.full(n, legs_id), np.zeros(n))
    torso = rig.animations.frames(np.full(n, torso_id), np.zeros(n))
    return legs, torso


def test_parts_hang_on_their_tags_for_every_instance():
    rig = player()
    n = 5
    pos = np.column_stack([np.arange(n) * 3.0, np.ones(n), np.zeros(n)])
    scale = 0.1
    placed = rig.place(pos, 0.0, scale, *standing(rig, n))
    lower, upper, head, gun = (placed[k] for k in ("lower", "upper", "head", "weapon"))
    # lower: at the position, shifted by the centring offset (model z only), upright (model z -> world y)
    want = pos + (MODEL_TO_WORLD @ rig.offset) * scale
    assert np.allclose(lower.origins, want, atol=1e-5)
    assert np.allclose(lower.matrices, MODEL_TO_WORLD * scale, atol=1e-6)
    # tag_torso sits 2 units up in lower's space: the torso origin is 0.2 world units above the legs'
    assert np.allclose(upper.origins - lower.origins, [0.0, 2 * scale, 0.0], atol=1e-5)
    # the head 20 units above the torso, the gun 6 forward, 10 to the right (-y: toward the viewer), 12 up
    assert np.allclose(head.origins - upper.origins, [0.0, 20 * scale, 0.0], atol=1e-5)
    assert np.allclose(gun.origins - upper.origins, [6 * scale, 12 * scale, 10 * scale], atol=1e-5)
    assert (head.origins[:, 1] > upper.origins[:, 1]).all() and (upper.origins[:, 1] > lower.origins[:, 1]).all()


def test_a_player_facing_minus_x_holds_its_gun_on_the_minus_x_side():
    rig = player()
    placed = rig.place(np.zeros((2, 3)), np.array([0.0, math.pi]), 1.0, *standing(rig, 2))
    gun = placed["weapon"].origins - placed["upper"].origins
    assert gun[0, 0] > 5 and gun[1, 0] < -5


def test_the_standing_player_is_two_units_tall_at_unit_scale_and_centred():
    rig = player()
    placed = rig.place(np.zeros((1, 3)), 0.0, rig.unit_scale, *standing(rig, 1))
    ys = []
    for name in ("lower", "upper", "head"):
        p = placed[name]
        for s in rig.parts()[name].surfaces:
            ys.append((s.positions[int(p.frame_a[0])] @ p.matrices[0].T + p.origins[0])[:, 1])
    ys = np.concatenate(ys)
    assert ys.max() - ys.min() == pytest.approx(2.0, abs=1e-5)
    assert (ys.max() + ys.min()) / 2 == pytest.approx(0.0, abs=1e-5)


def test_legs_and_torso_play_separate_frames():
    rig = player()
    a = rig.animations
    legs = a.frames([a.index("LEGS_RUN")], [0.1])
    torso = a.frames([a.index("TORSO_ATTACK")], [0.0])
    placed = rig.place(np.zeros((1, 3)), 0.0, 1.0, legs, torso)
    assert int(placed["lower"].frame_a[0]) == 2 and int(placed["upper"].frame_a[0]) == 4
    assert int(placed["head"].frame_a[0]) == 0


def test_frames_beyond_a_model_are_clipped_not_an_error():
    rig = player(frames=8)
    big = (np.array([50]), np.array([60]), np.array([0.5]))
    placed = rig.place(np.zeros((1, 3)), 0.0, 1.0, big, big)
    assert int(placed["lower"].frame_a[0]) == 7


def test_animation_table_loops_and_holds():
    anims = PlayerAnimations([PlayerAnimation("LEGS_RUN", 10, 13, 10.0, True, "legs"),
                              PlayerAnimation("BOTH_DEATH1", 0, 4, 10.0, False, "both")])
    fa, fb, blend = anims.frames([0, 0, 1], [0.45, 0.95, 10.0])
    assert fa.tolist() == [10, 11, 4] and fb.tolist() == [11, 12, 4]
    assert np.allclose(blend, [0.5, 0.5, 0.0])
    assert anims.index("BOTH_DEATH1") == 1 and anims.pick("LEGS_WALK", "LEGS_RUN") == 0
    assert anims.pick("NOPE") == -1
    with pytest.raises(KeyError, match="LEGS_RUN"):
        anims.index("LEGS_WALK")


def test_base_placement_turns_about_the_vertical():
    origin, matrix = base_placement(np.array([[1.0, 2.0]]), math.pi / 2, 2.0, np.zeros(3))
    assert np.allclose(origin, [[1.0, 2.0, 0.0]])
    # model forward (+x) turned a quarter left is model +y (left), which is world -z (away from the viewer)
    assert np.allclose(matrix[0] @ [1.0, 0.0, 0.0], [0.0, 0.0, -2.0], atol=1e-9)
