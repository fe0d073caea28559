"""build_model: arrays to an MD3Model on the file's grid, with normals of MD3's winding, exactly round-tripping."""
from __future__ import annotations

import numpy as np
import pytest

from popecs.md3 import MD3Error, SurfaceSpec, build_model, load, save, vertex_normals
from popecs.md3.builder import box


def test_a_built_model_round_trips_exactly():
    spec = box(frames=3, shaders=["models/test/box"])
    spec.positions[1] += 0.3  # off the 1/64 grid: snapped
    spec.positions[2] *= 1.5
    model = build_model([spec, box(size=(2, 2, 2), frames=3, name="lid")], frame_names=["a", "b", "c"],
                        tags={"tag_head": ((0, 0, 5), np.eye(3)),
                              "tag_weapon": (np.array([[1, 0, 0], [2, 0, 0], [3, 0, 0]]), np.eye(3))},
                        name="models/test/box.md3")
    assert load(save(model)) == model and save(load(save(model))) == save(model)
    assert np.array_equal(model.surfaces[0].positions * 64, np.rint(model.surfaces[0].positions * 64))
    assert model.tag_origins[:, 1, 0].tolist() == [1, 2, 3] and model.frame_names == ["a", "b", "c"]
    assert np.allclose(model.frame_bounds[2], [[-6, -6, -6], [6, 6, 6]], atol=1 / 64)
    assert model.frame_radii[0] == pytest.approx(np.sqrt(48), abs=0.05)


def test_normals_follow_md3s_clockwise_winding():
    """As in real files: the vertex normal points outward and against cross(v1 - v0, v2 - v0)."""
    model = build_model([box()])
    s = model.surfaces[0]
    p, t = s.positions[0], s.triangles
    face = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
    assert (np.sum(face * p[t].mean(axis=1), axis=1) < 0).all()  # clockwise seen from outside
    assert (np.sum(s.normals[0] * p, axis=1) > 0).all()  # normals outward
    corner = np.ones(3) / np.sqrt(3)
    assert np.allclose(s.normals[0][7], corner, atol=0.02)  # the (+,+,+) corner, within the encoding's step
    assert np.array_equal(vertex_normals(p[None], np.zeros((0, 3), int)), np.zeros((1, 8, 3)))


def test_builder_refusals():
    with pytest.raises(MD3Error, match="expected"):
        build_model([SurfaceSpec("x", np.zeros((2, 3)), np.zeros((1, 3), int))])
    with pytest.raises(MD3Error, match=r"triangles index vertices outside 0\.\.7"):
        build_model([SurfaceSpec("x", np.zeros((1, 8, 3)), [[0, 1, 8]])])
    with pytest.raises(MD3Error, match="within -512"):
        build_model([box(size=(2000, 1, 1))])
    with pytest.raises(MD3Error, match="different frame counts"):
        build_model([box(frames=1), box(frames=2)])
    with pytest.raises(MD3Error, match="2 frame names for 1 frames"):
        build_model([box()], frame_names=["a", "b"])
