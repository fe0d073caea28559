"""Players: three models joined by tags, posed in bulk; the chain lower -> tag_torso -> upper -> tag_head -> head,
the weapon on tag_weapon; interpolated tags stay rotations and equal the frames at blend 0 and 1."""
from __future__ import annotations

import numpy as np
import pytest

from md3_testdata import BFG, PLAYERS, RAPH, real_path, small_model
from popecs.md3 import MD3Error, MD3Model, lerp_tag, load, load_player, pose_players, save
from popecs.md3.player import orthonormalise


def rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]], np.float32)  # rows: the x, y, z axes


def part(tags: dict[str, tuple[tuple[float, float, float], np.ndarray]], frames: int = 2) -> MD3Model:
    model = small_model(frames=frames, tags=len(tags))
    model.tag_names = list(tags)
    for k, (origin, axes) in enumerate(tags.values()):
        model.tag_origins[:, k] = origin
        model.tag_axes[:, k] = axes
    return model


def write_player(folder, lower: MD3Model, upper: MD3Model, head: MD3Model) -> None:
    folder.mkdir(exist_ok=True)
    for name, model in (("lower", lower), ("upper", upper), ("head", head)):
        save(model, folder / f"{name}.md3")


def test_the_chain_composes_as_quake_iii_does(tmp_path):
    """lower's tag_torso at (0, 0, 10) turned 90 degrees; upper's tag_head at (1, 0, 0) in the torso's own axes."""
    lower = part({"tag_torso": ((0, 0, 10), rot_z(np.pi / 2))})
    upper = part({"tag_head": ((1, 0, 0), np.eye(3, dtype=np.float32)), "tag_weapon": ((0, 2, 0), rot_z(np.pi))})
    write_player(tmp_path / "p", lower, upper, part({}))
    player = load_player(tmp_path / "p", weapon=small_model(frames=1, tags=0))
    assert any("animation.cfg" in w for w in player.warnings) and any(".skin" in w for w in player.warnings)
    pose = player.pose(np.array([[0, 1]]), np.array([0.5]), np.array([[1, 0]]), np.array([0.0]),
                       root_origins=np.array([[100, 0, 0]]))
    assert np.allclose(pose.lower.origins, [[100, 0, 0]]) and np.allclose(pose.lower.axes, np.eye(3))
    assert np.allclose(pose.upper.origins, [[100, 0, 10]]) and np.allclose(pose.upper.axes, rot_z(np.pi / 2), atol=1e-6)
    assert np.allclose(pose.head.origins, [[100, 1, 10]], atol=1e-5)  # the torso's x axis points along world y
    assert np.allclose(pose.weapon.origins, [[98, 0, 10]], atol=1e-5)
    assert np.allclose(pose.weapon.axes, rot_z(np.pi) @ rot_z(np.pi / 2), atol=1e-6)  # tag.axes @ parent.axes
    assert np.allclose(pose.weapon.axes, rot_z(3 * np.pi / 2), atol=1e-6)
    # matrices(): the column-vector form of the same transform
    point = np.array([1.0, 2.0, 3.0], np.float32)
    m = pose.head.matrices()[0]
    assert np.allclose(m @ np.append(point, 1), np.append(pose.head.apply(point[None])[0, 0], 1), atol=1e-5)


def test_missing_parts_and_tags_are_refused(tmp_path):
    lower = part({"tag_torso": ((0, 0, 10), np.eye(3, dtype=np.float32))})
    upper = part({"tag_head": ((0, 0, 5), np.eye(3, dtype=np.float32))})
    write_player(tmp_path / "ok", lower, upper, part({}))
    with pytest.raises(MD3Error, match=r"upper\.md3 has no tag_weapon to hold a weapon"):
        load_player(tmp_path / "ok", weapon=small_model(frames=1, tags=0))
    write_player(tmp_path / "no_torso", part({"tag_x": ((0, 0, 0), np.eye(3, dtype=np.float32))}), upper, part({}))
    with pytest.raises(MD3Error, match=r"lower.md3 has no tag_torso \(its tags: \['tag_x'\]\)"):
        load_player(tmp_path / "no_torso")
    with pytest.raises(MD3Error, match="does not exist"):
        load_player(tmp_path / "nowhere")
    player = load_player(tmp_path / "ok")
    with pytest.raises(MD3Error, match=r"legs_frames holds frame 2, expected 0\.\.1"):
        player.pose(np.array([[0, 2]]), np.zeros(1), np.array([[0, 0]]), np.zeros(1))
    with pytest.raises(MD3Error, match="expected integer"):
        player.pose(np.array([[0.5, 1]]), np.zeros(1), np.array([[0, 0]]), np.zeros(1))
    with pytest.raises(MD3Error, match="no tag 'tag_nope'"):
        lerp_tag(player.lower, "tag_nope", np.array([[0, 0]]), np.zeros(1))


def test_raph_has_no_upper_here():
    with pytest.raises(MD3Error, match=r"has no upper\.md3"):
        load_player(real_path(RAPH))


def test_orthonormalise():
    rng = np.random.default_rng(1)
    a = rng.normal(size=(500, 3, 3))
    r = orthonormalise(a)
    assert np.allclose(r @ np.swapaxes(r, 1, 2), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(r), np.sign(np.einsum("ni,ni->n", np.cross(a[:, 0], a[:, 1]), a[:, 2])))
    assert np.allclose(r[:, 0], a[:, 0] / np.linalg.norm(a[:, 0], axis=1, keepdims=True))  # x keeps its direction
    rotation = rot_z(0.3).astype(np.float64) * 2.5  # scaled, like beret's tags
    assert np.allclose(orthonormalise(rotation), rot_z(0.3), atol=1e-7)
    assert np.allclose(orthonormalise(np.zeros((3, 3))) @ orthonormalise(np.zeros((3, 3))).T, np.eye(3))


@pytest.mark.parametrize("name", list(PLAYERS))
def test_real_players_stand_upright_with_the_weapon_in_hand(name):
    player = load_player(real_path(PLAYERS[name]), weapon=real_path(BFG))
    cfg = player.animations
    assert cfg is not None and cfg.check_frames(player.lower.num_frames, player.upper.num_frames) == []
    assert all(player.skins[p] is not None for p in ("lower", "upper", "head"))
    idle, stand = cfg["LEGS_IDLE"], cfg["TORSO_STAND"]
    pose = player.pose(np.array([[idle.first, idle.first]]), np.zeros(1),
                       np.array([[stand.first, stand.first]]), np.zeros(1))
    lower, upper, head = (pose.lower.origins[0], pose.upper.origins[0], pose.head.origins[0])
    assert upper[2] > lower[2] + 5 and head[2] > upper[2] + 10  # the torso on the hips, the head above the torso
    # the head's mesh sits above the legs' mesh, and the weapon between the hips and the head
    head_z = pose.head.apply(player.head.surfaces[0].positions[0])[0, :, 2]
    legs_z = np.concatenate([s.positions[idle.first, :, 2] for s in player.lower.surfaces])
    assert head_z.min() > np.median(legs_z)
    weapon = pose.weapon.origins[0]
    assert upper[2] - 5 < weapon[2] < head[2] and np.hypot(*(weapon - upper)[:2]) < 20


@pytest.mark.parametrize("name", list(PLAYERS))
def test_interpolated_tags_are_rotations_and_meet_the_frames(name):
    player = load_player(real_path(PLAYERS[name]), weapon=real_path(BFG))
    rng = np.random.default_rng(5)
    n = 64
    legs = rng.integers(0, player.lower.num_frames, size=(n, 2))
    torso = rng.integers(0, player.upper.num_frames, size=(n, 2))
    blend = rng.random(n)
    blend[:8], blend[8:16] = 0.0, 1.0
    pose = pose_players(player, legs, blend, torso, blend[::-1].copy())
    for transforms in pose.parts().values():
        a = transforms.axes.astype(np.float64)
        assert np.abs(a @ np.swapaxes(a, 1, 2) - np.eye(3)).max() < 1e-5
        assert np.allclose(np.linalg.det(a), 1, atol=1e-5)
    tag = lerp_tag(player.lower, "tag_torso", legs, blend)
    stored = player.lower.tag_axes[:, player.lower.tag_index("tag_torso")].astype(np.float64)
    stored = stored / np.linalg.norm(stored, axis=2, keepdims=True)
    origins = player.lower.tag_origins[:, player.lower.tag_index("tag_torso")]
    for rows, column in ((slice(0, 8), 0), (slice(8, 16), 1)):  # blend 0: frame a; blend 1: frame b
        frames = legs[rows, column]
        assert np.allclose(tag.origins[rows], origins[frames], atol=1e-5)
        assert np.allclose(tag.axes[rows], stored[frames], atol=1e-5)
    # the bulk answer is the per-player answer
    for i in (0, 9, 30, 63):
        one = pose_players(player, legs[i:i + 1], blend[i:i + 1], torso[i:i + 1], blend[::-1][i:i + 1])
        for key, transforms in one.parts().items():
            assert np.allclose(transforms.origins[0], pose.parts()[key].origins[i], atol=1e-5)
            assert np.allclose(transforms.axes[0], pose.parts()[key].axes[i], atol=1e-6)


def test_head_follows_the_torso_not_the_legs():
    player = load_player(real_path(PLAYERS["major"]))
    cfg = player.animations
    assert cfg is not None
    run, stand = cfg["LEGS_RUN"], cfg["TORSO_STAND"]
    torso = np.array([[stand.first, stand.first]] * 2)
    a = player.pose(np.array([[run.first, run.first], [run.first + 3, run.first + 3]]), np.zeros(2), torso, np.zeros(2))
    rel = [np.linalg.inv(a.upper.matrices()[i]) @ a.head.matrices()[i] for i in range(2)]
    assert np.allclose(rel[0], rel[1], atol=1e-4)  # the head stays put on the torso while the legs run
    assert not np.allclose(a.upper.origins[0], a.upper.origins[1])  # while the torso rides the legs


def test_load_player_is_case_insensitive_and_takes_a_skin(tmp_path):
    lower = part({"TAG_TORSO": ((0, 0, 10), np.eye(3, dtype=np.float32))})
    upper = part({"tag_head": ((0, 0, 5), np.eye(3, dtype=np.float32))})
    folder = tmp_path / "p"
    folder.mkdir()
    save(lower, folder / "Lower.MD3")
    save(upper, folder / "upper.md3")
    save(part({}), folder / "HEAD.md3")
    (folder / "lower_red.skin").write_text("body,models/p/red.tga\n")
    player = load_player(folder, skin="red")
    assert player.skins["lower"] is not None and player.skins["lower"].shader_for("BODY") == "models/p/red.tga"
    assert player.skins["upper"] is None
    assert load(folder / "Lower.MD3").tag_names == ["TAG_TORSO"]
