"""The peers benchmark: popecs and pymunk simulate the same scene, and its rows and targets are what they say.

No timing is asserted: these check that both sides build the issue's scene
(count, radius, cover, restitution, gravity) and that it evolves alike.
pymunk comes with the test extra, so these run (never skip) in CI.
"""
from __future__ import annotations

import math
import sys

import numpy as np
import pytest

from benchmarks import bench_peers as peers
from benchmarks.harness import BenchContext, Row
from benchmarks.targets import TARGETS, evaluate

PEER_LABELS = [t.label for t in TARGETS if t.name == "peers" and t.kind == "min_ratio"]  # the ratios to pymunk


def both(s: peers.Scene) -> tuple[peers.PopecsScene, peers.PymunkScene]:
    return peers.PopecsScene(s), peers.PymunkScene(s)


def test_the_scene_is_the_issues():
    s = peers.scene(1_000)
    assert s.n == 1_000 and s.pos.shape == (1_000, 2) and s.vel.shape == (1_000, 2)
    assert 0.095 <= s.cover <= 0.10
    assert math.isclose(peers.scene(10_000).cover, 0.10)
    # no two discs overlap at the start, and every one is inside the box
    d = np.linalg.norm(s.pos[:, None, :] - s.pos[None, :, :], axis=2)
    np.fill_diagonal(d, np.inf)
    assert d.min() > 2 * peers.RADIUS
    assert peers.wall_overlap(s.pos, peers.Border.sized(s.width, s.height)) == 0.0
    assert math.isclose(peers.BOUNCINESS**2, 0.81) and math.isclose(peers.DT, 1 / 120)


def test_both_sides_hold_the_same_bodies():
    s = peers.scene(200)
    a, b = both(s)
    try:
        cols = a.world.columns
        assert len(cols) == len(b.bodies) == 200
        np.testing.assert_allclose(a.positions(), b.positions())
        np.testing.assert_allclose(a.positions(), s.pos)
        assert np.allclose(cols.radius, peers.RADIUS) and np.allclose(cols.mass, s.mass)
        assert all(math.isclose(body.mass, s.mass) for body in b.bodies)
        circles = [shape for body in b.bodies for shape in body.shapes]
        assert len(circles) == 200 and all(c.radius == peers.RADIUS for c in circles)
        assert tuple(b.space.gravity) == (0.0, -peers.GRAVITY)
        assert math.isclose(a.kinetic_energy(), b.kinetic_energy())
        assert a.kinetic_energy() > 0
    finally:
        a.close()


def _one_second(s: peers.Scene) -> tuple[peers.PopecsScene, peers.PymunkScene]:
    a, b = both(s)
    for _ in range(120):
        a.step()
        b.step()
    return a, b


@pytest.mark.parametrize("n", [300, 1_000])
def test_after_one_second_both_keep_the_discs_in_the_box_with_the_same_energy(n):
    a, b = _one_second(peers.scene(n))
    try:
        pa, pb = a.positions(), b.positions()
        assert peers.inside(pa, a.border) and peers.inside(pb, b.border)
        assert peers.wall_overlap(pa, a.border) == 0.0  # popecs's bounce edge never lets a disc past
        ka, kb = a.kinetic_energy(), b.kinetic_energy()
        start = peers.PopecsScene(peers.scene(n))
        k0 = start.kinetic_energy()
        start.close()
        assert ka > 10 * k0  # the discs fell: gravity did work on both sides alike
        assert abs(ka - kb) <= 0.03 * kb, (ka, kb)
        assert abs(pa[:, 1].mean() - pb[:, 1].mean()) <= 0.5  # the cloud fell the same distance
    finally:
        a.close()


def _pair_scene(pos: list[tuple[float, float]], vel: list[tuple[float, float]]) -> peers.Scene:
    return peers.Scene(np.array(pos, dtype=float), np.array(vel, dtype=float), 40.0, 400.0)


def _velocities(sim) -> np.ndarray:
    if isinstance(sim, peers.PopecsScene):
        return sim.world.columns.vel.copy()
    return np.array([tuple(body.velocity) for body in sim.bodies])


def test_two_discs_meet_with_restitution_0_81_on_both_sides():
    s = _pair_scene([(15.0, 390.0), (25.0, 390.0)], [(4.0, 0.0), (-4.0, 0.0)])
    for sim in both(s):
        for _ in range(240):  # they meet after ~1 s, long before they reach the floor
            sim.step()
        v = _velocities(sim)
        assert (v[1, 0] - v[0, 0]) / 8.0 == pytest.approx(0.81, abs=0.02), type(sim).__name__
        sim.close()


def test_a_disc_leaves_a_wall_with_0_9_of_its_speed_on_both_sides():
    s = _pair_scene([(5.0, 390.0)], [(-6.0, 0.0)])
    for sim in both(s):
        for _ in range(120):
            sim.step()
        assert _velocities(sim)[0, 0] == pytest.approx(0.9 * 6.0, abs=0.05), type(sim).__name__
        sim.close()


def test_a_tiny_run_gives_popecs_and_pymunk_rows_with_the_ratio():
    rows = peers.run(BenchContext(tiny=True))
    by_variant = {r.variant: r for r in rows}
    assert set(by_variant) == {"popecs", "pymunk"}
    popecs, pymunk = by_variant["popecs"], by_variant["pymunk"]
    assert popecs.baseline == "pymunk" and popecs.ratio == pytest.approx(pymunk.median_ms / popecs.median_ms)
    for r in rows:
        assert r.n == 200 and r.runs == 2 and r.median_ms > 0
        assert r.extra["inside"] is True and r.extra["simulated_s"] == pytest.approx(3 / 120, abs=1e-3)
    assert popecs.extra["ke"] == pytest.approx(pymunk.extra["ke"], rel=0.02)


class _TwoSizes(BenchContext):
    def sizes(self, full, quick=None, tiny=None):
        return [100, 200]


def test_quick_mode_leaves_pymunk_out_past_its_budget_and_says_so(monkeypatch):
    monkeypatch.setattr(peers, "QUICK_PYMUNK_BUDGET_S", 0.0)
    said: list[str] = []
    rows = peers.run(_TwoSizes(quick=True, progress=said.append))
    assert [(r.variant, r.n) for r in rows] == [("popecs", 100), ("pymunk", 100), ("popecs", 200)]
    assert rows[0].ratio is not None and rows[2].ratio is None
    assert rows[2].extra["pymunk"].startswith("left out in quick mode")
    assert any("pymunk left out in quick mode" in m and "n=200" in m for m in said)


def test_the_peer_targets_read_the_popecs_rows_ratio():
    assert len(PEER_LABELS) == 3
    rows = [Row("peers", "popecs", 1_000, 1.0, 1.0, 1.0, 3, baseline="pymunk", ratio=0.5),
            Row("peers", "popecs", 10_000, 1.0, 1.0, 1.0, 3, baseline="pymunk", ratio=2.5),
            Row("peers", "popecs", 100_000, 1.0, 1.0, 1.0, 3, baseline="pymunk", ratio=None)]
    verdicts = {v.target.label: v for v in evaluate(rows) if v.target.name == "peers"}
    at_1k, at_10k, at_100k = (verdicts[label] for label in PEER_LABELS)
    assert at_1k.status == "missed" and at_1k.text.startswith("missed by 0.5x")
    assert at_10k.status == "met"
    assert at_100k.status == "not measured" and "pymunk" in at_100k.text


def test_without_pymunk_the_benchmark_fails_saying_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "pymunk", None)  # import pymunk now raises ModuleNotFoundError
    with pytest.raises(ModuleNotFoundError, match=r"pymunk is not installed.*\.\[benchmarks\]"):
        peers.run(BenchContext(tiny=True))
