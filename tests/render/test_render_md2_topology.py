"""One MD2 model submitted five ways (popecs.render.topology): the same triangles, the same pixels.

The index data is checked on its own (every file triangle drawn once, in its
winding; fans recut into strips exactly; restart and multi-draw offsets),
then each real model of ../shared/md2/models with GL commands is drawn at a
fixed blend of two frames every way and the images are compared.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from popecs.camera import Camera
from popecs.render.md2_renderer import DEFAULT_TOPOLOGY, MD2Renderer, scale_for_radius
from popecs.render.topology import (RESTART_INDEX, TOPOLOGIES, StripsAndFans, degenerate, fan_as_strips,
                                    indirect_commands, join_with_restart, md2_strips_and_fans, run_triangles)
from tests.render.conftest import lit_mask, shared_model
from tests.render.md2_fixtures import leaning_box, two_colour_skin

REAL = ["irrlicht_sydney.md2", "irrlicht_faerie.md2", "q2_ghost_ernie.md2", "q2_cero_tris.md2"]


def canonical(tris: np.ndarray) -> list[tuple[int, ...]]:
    """Each triangle rotated to start at its least corner (winding kept), sorted: a multiset to compare."""
    tris = np.asarray(tris, dtype=np.int64).reshape(-1, 3)
    out = []
    for t in tris.tolist():
        k = t.index(min(t))
        out.append(tuple(t[k:] + t[:k]))
    return sorted(out)


def drawn_by_indexed(model) -> list[tuple[int, ...]]:
    """The corner triangles of the model's indexed mesh that have three different vertices."""
    idx = model.unwelded().indices.astype(np.int64)
    return canonical(idx[~degenerate(model.triangles)])


@pytest.mark.parametrize("name", REAL)
def test_the_files_strips_and_fans_draw_every_triangle_once_in_its_winding(name):
    import popecs.md2 as md2

    model = md2.load(shared_model(name))
    runs = md2_strips_and_fans(model)
    assert canonical(runs.triangles()) == drawn_by_indexed(model)
    assert canonical(runs.strips_only().triangles()) == drawn_by_indexed(model)
    assert runs.strips_only().fans == []
    # the file's own commands are used whole, not cut into single triangles
    assert len(runs.strips) + len(runs.fans) == len([c for c in model.glcmds if len(c.indices) >= 3])
    if name == "irrlicht_sydney.md2":  # 184 commands: 1,047 vertices + 182 restarts against 3 x 679
        assert (len(runs.strips), len(runs.fans)) == (37, 147)
        assert runs.vertices_submitted() == 1047 + 36 + 146 < 3 * len(model.triangles)


def test_a_model_without_gl_commands_gets_them_built_and_broken_commands_fall_back_to_triangles():
    box = leaning_box()
    expected = drawn_by_indexed(box)
    box.glcmds = []
    assert canonical(md2_strips_and_fans(box).triangles()) == expected
    # a command whose triangles are not the file's (every winding reversed) is dropped, and the
    # triangles no command covers are drawn as 3-corner strips
    box = leaning_box()
    first = box.glcmds[0]
    assert (first.kind, len(first.indices)) == ("strip", 12)
    first.indices = first.indices[[1, 0, *range(2, 12)]].copy()
    runs = md2_strips_and_fans(box)
    assert canonical(runs.triangles()) == expected
    assert sorted(len(s) for s in runs.strips) == [3] * (10 + 2), "10 loose triangles + the two 1-triangle strips"


def test_strips_joined_by_degenerate_triangles_stay_whole():
    from popecs.md2.model import GLCommand

    box = leaning_box()
    a, b, c = box.glcmds
    assert [len(x.indices) for x in (a, b, c)] == [12, 3, 3] and a.kind == b.kind == "strip"
    joined = np.concatenate([a.indices, a.indices[-1:], b.indices[:1], b.indices])  # a tool's join
    box.glcmds = [GLCommand("strip", np.zeros((len(joined), 2), np.float32), joined), c]
    runs = md2_strips_and_fans(box)
    assert [len(r) for r in runs.strips] == [17, 3] and runs.fans == []
    drawn = runs.triangles()
    assert degenerate(drawn).sum() == 4
    assert canonical(drawn[~degenerate(drawn)]) == drawn_by_indexed(box)


@pytest.mark.parametrize("length", range(3, 12))
def test_a_fan_recut_into_strips_draws_the_same_triangles(length):
    fan = np.arange(100, 100 + length)
    pieces = fan_as_strips(fan)
    got = np.concatenate([run_triangles("strip", p) for p in pieces])
    assert canonical(got) == canonical(run_triangles("fan", fan))
    triangles = length - 2
    assert sum(len(p) for p in pieces) == triangles + 2 * len(pieces), "every 3 triangles cost 5 vertices"


def test_runs_join_with_restart_and_indirect_commands_point_into_the_joined_buffer():
    runs = [np.array([0, 1, 2, 3]), np.array([4, 5, 6]), np.array([7, 8, 9, 10, 11])]
    joined = join_with_restart(runs)
    assert joined.dtype == np.uint32
    assert joined.tolist() == [0, 1, 2, 3, RESTART_INDEX, 4, 5, 6, RESTART_INDEX, 7, 8, 9, 10, 11]
    cmds = indirect_commands(runs, 7)
    assert cmds.shape == (3, 5) and cmds.dtype == np.uint32
    for (count, instances, first, base_vertex, base_instance), run in zip(cmds.tolist(), runs, strict=True):
        assert joined[first:first + count].tolist() == run.tolist()
        assert (instances, base_vertex, base_instance) == (7, 0, 0)
    assert StripsAndFans(runs, []).vertices_submitted() == 12 + 2
    assert join_with_restart([]).size == 0


@pytest.mark.gl
def test_a_bad_topology_is_refused_with_the_choices(gl_context):
    with pytest.raises(ValueError, match="topology must be one of triangles, indexed"):
        MD2Renderer(gl_context, topology="quads")
    with pytest.raises(ValueError, match="got 'fans'"):
        MD2Renderer(gl_context).upload(leaning_box(), skin=two_colour_skin(), topology="fans")


def draw_every_way(target, renderer, model, path):
    """Three instances (running, standing, dying; three headings) at a fixed blend, drawn each way."""
    cam = Camera((0, 0, 8, 6), target.size, show_fraction=1.0)
    last = model.num_frames - 1
    fa, fb = np.array([40, 0, min(185, last - 1)]), np.array([41, 1, min(186, last)])
    images, calls, submitted = {}, {}, {}
    for way in TOPOLOGIES:
        mesh = renderer.upload(model, model_path=path, topology=way)
        target.clear((0, 0, 0, 1))
        renderer.stats.begin_frame()
        renderer.draw(mesh, cam, np.array([[2.0, 3.0], [4.0, 3.0], [6.0, 3.0]]), np.array([0.0, 2.5, np.pi]),
                      scale_for_radius(model, 1.4), fa, fb, 0.35)
        images[way], calls[way], submitted[way] = target.read_pixels(), renderer.stats.draw_calls, \
            mesh.vertices_submitted
        mesh.release()
    return images, calls, submitted


@pytest.mark.gl
@pytest.mark.parametrize("name", REAL)
def test_every_way_of_submitting_the_triangles_draws_the_same_pixels(make_target, gl_context, name):
    import popecs.md2 as md2

    path = shared_model(name)
    model = md2.load(path)
    renderer = MD2Renderer(gl_context)
    images, calls, submitted = draw_every_way(make_target(320, 240), renderer, model, path)
    ref = images["indexed"].astype(int)
    lit = lit_mask(images["indexed"])
    assert lit.sum() > 1500, "three critters drawn"
    out = os.environ.get("POPECS_TOPOLOGY_PNG")
    for way, img in images.items():
        if out:  # to look at: POPECS_TOPOLOGY_PNG=/tmp/dir pytest ...
            from PIL import Image

            Path(out).mkdir(parents=True, exist_ok=True)
            Image.fromarray(img[..., :3]).save(Path(out) / f"{Path(name).stem}-{way}.png")
        diff = np.abs(img.astype(int) - ref).max(axis=2)
        assert (lit_mask(img) == lit).all(), f"{way}: the same silhouette as indexed"
        # rasterising a strip's odd triangle from its vertices in another order may round a
        # colour by one level on a few pixels; nothing else may differ
        assert diff.max() <= 2 and (diff > 0).sum() <= 0.002 * lit.sum(), (way, diff.max(), (diff > 0).sum())
    assert calls == {"triangles": 1, "indexed": 1, "strips-only": 1,
                     "strips-fans": 1 if name == "q2_cero_tris.md2" else 2,
                     "strips-fans-multidraw": 1 if name == "q2_cero_tris.md2" else 2}
    assert submitted["triangles"] == submitted["indexed"] == 3 * len(model.triangles)


@pytest.mark.gl
def test_the_renderer_draws_indexed_triangles_by_default_in_one_call(gl_context):
    renderer = MD2Renderer(gl_context)
    mesh = renderer.upload(leaning_box(), skin=two_colour_skin())
    assert DEFAULT_TOPOLOGY == "indexed" and mesh.topology == "indexed" and len(mesh.draws) == 1
    mesh.release()
