"""Every benchmark runs at tiny N through the harness, so none of them rots. Timings are never asserted.

One `python -m benchmarks --tiny --json --plot --markdown` run (in-process,
through ``benchmarks.__main__.main``) is shared by the tests; the GL
benchmarks (sprites, md2_anim, ballworld) need a headless EGL context and
the run is skipped, saying why, when none can be made.
"""
from __future__ import annotations

import json
import math

import pytest

from benchmarks import __main__ as cli
from benchmarks.harness import BenchContext, Outcome, Row, discover, run_benchmark
from benchmarks.report import format_table, markdown_table
from benchmarks.targets import TARGETS, evaluate, format_targets
from tests.gl_check import headless_gl_problem

ROW_KEYS = {"name", "variant", "n", "median_ms", "min_ms", "max_ms", "runs"}
EXPECTED = {"physics", "collisions", "md2_load", "sprites", "md2_anim", "ballworld", "peers", "games"}


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    """The whole suite at tiny N: exit status, parsed JSON, and the output paths."""
    reason = headless_gl_problem()
    if reason is not None:
        pytest.skip(f"no headless OpenGL for the GL benchmarks: {reason}")
    out = tmp_path_factory.mktemp("bench")
    paths = {k: out / f"tiny.{k}" for k in ("json", "png", "md")}
    rc = cli.main(["--tiny", "--json", str(paths["json"]), "--plot", str(paths["png"]),
                   "--markdown", str(paths["md"])])
    return rc, json.loads(paths["json"].read_text()), paths


def test_discovery_finds_every_benchmark_module():
    modules = discover()
    names = {m.NAME for m in modules}
    assert names >= EXPECTED
    for m in modules:
        assert isinstance(m.DESCRIPTION, str) and m.DESCRIPTION
        assert callable(m.run)


def test_tiny_run_succeeds_with_rows_from_every_benchmark(tiny_run):
    rc, doc, _ = tiny_run
    assert rc == 0, doc["failed"]
    assert doc["failed"] == []
    assert doc["mode"] == "tiny"
    assert {r["name"] for r in doc["rows"]} >= EXPECTED


def test_json_rows_have_the_documented_keys_and_positive_finite_times(tiny_run):
    _, doc, _ = tiny_run
    for r in doc["rows"]:
        assert set(r) >= ROW_KEYS, r
        assert isinstance(r["n"], int) and isinstance(r["runs"], int) and r["runs"] >= 1
        for key in ("median_ms", "min_ms", "max_ms"):
            assert math.isfinite(r[key]) and r[key] > 0, (r["name"], r["variant"], key, r[key])
        assert r["min_ms"] <= r["median_ms"] <= r["max_ms"]
        if "baseline" in r:
            assert "ratio" in r
            if r["ratio"] is not None:
                assert math.isfinite(r["ratio"]) and r["ratio"] > 0


def test_compared_variants_carry_a_ratio(tiny_run):
    _, doc, _ = tiny_run
    compared = [r for r in doc["rows"] if "baseline" in r]
    assert {r["name"] for r in compared} >= {"physics", "collisions", "md2_load", "sprites", "md2_anim"}
    assert all(r["ratio"] is not None for r in compared)


def test_ballworld_rows_name_the_profiler_systems(tiny_run):
    _, doc, _ = tiny_run
    rows = [r for r in doc["rows"] if r["name"] == "ballworld"]
    variants = {r["variant"] for r in rows}
    assert {"frame", "listeners", "forces", "integrate", "collisions", "animation", "camera", "render"} <= variants
    systems = {s for r in rows for s in r.get("systems", "").split("+") if s}
    assert {"InputSystem", "ListenerSystem", "ForceSystem", "IntegrateSystem", "CollisionSystem",
            "MD2AnimationSystem", "LifecycleSystem"} <= systems


def test_plot_is_a_valid_png(tiny_run):
    from PIL import Image

    _, _, paths = tiny_run
    assert paths["png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with Image.open(paths["png"]) as img:
        img.verify()
    with Image.open(paths["png"]) as img:
        assert img.width >= 400 and img.height >= 300


def test_targets_evaluate_without_error(tiny_run):
    _, doc, paths = tiny_run
    assert len(doc["targets"]) == len(TARGETS)
    assert {t["status"] for t in doc["targets"]} <= {"met", "missed", "not measured"}
    text = paths["md"].read_text()
    assert "## Targets" in text and "## Machine" in text and "| benchmark |" in text


def test_targets_report_met_and_missed_with_the_margin():
    rows = [Row("physics", "bulk", 10_000, 2.0, 2.0, 2.0, 3, baseline="per-entity", ratio=10.0),
            Row("physics", "bulk", 100_000, 20.0, 20.0, 20.0, 3),
            Row("md2_anim", "gpu-instanced", 1000, 5.0, 5.0, 5.0, 3, extra={"draw_calls": 1})]
    by_label = {v.target.label: v for v in evaluate(rows)}
    assert by_label["physics: 10k bodies < 1 ms/step"].text.startswith("missed by 1.00 ms")
    assert by_label["physics: >= 20x vs per-entity at 10k"].text.startswith("missed by 10.0x")
    assert by_label["physics: cost/body at 100k <= 1.5x that at 10k"].status == "met"
    assert by_label["md2: 1000 animated critters in 1 draw call"].status == "met"
    assert by_label["collisions: 10k bodies < 3 ms/step"].status == "not measured"
    assert f"2 met, 2 missed, {len(TARGETS) - 4} not measured" in format_targets(evaluate(rows))


def test_a_benchmark_that_raises_becomes_a_failed_outcome():
    class Broken:
        NAME = "broken"
        DESCRIPTION = "raises"

        @staticmethod
        def run(ctx: BenchContext) -> list[Row]:
            raise RuntimeError("boom")

    outcome = run_benchmark(Broken, BenchContext(tiny=True))  # type: ignore[arg-type]
    assert isinstance(outcome, Outcome) and outcome.failed
    assert "RuntimeError: boom" in outcome.error and outcome.rows == []


def test_failed_benchmark_makes_the_run_exit_non_zero(monkeypatch, capsys):
    import types

    broken = types.ModuleType("benchmarks.bench_broken")
    broken.NAME, broken.DESCRIPTION = "broken", "raises"

    def run(ctx):
        raise RuntimeError("boom")

    broken.run = run
    fine = types.ModuleType("benchmarks.bench_fine")
    fine.NAME, fine.DESCRIPTION = "fine", "one row"
    fine.run = lambda ctx: [Row("fine", "only", 1, 1.0, 1.0, 1.0, 1)]
    monkeypatch.setattr(cli, "discover", lambda: [broken, fine])
    assert cli.main(["--tiny"]) == 1
    out = capsys.readouterr().out
    assert "FAILED broken: RuntimeError: boom" in out and "fine" in out


def test_only_accepts_repeats_and_comma_lists_and_rejects_unknown_names():
    modules = discover()
    picked = cli.select(modules, ["physics", "md2_load,physics"])
    assert [m.NAME for m in picked] == ["physics", "md2_load"]
    with pytest.raises(ValueError, match="unknown benchmark"):
        cli.select(modules, ["nope"])
    assert cli.main(["--tiny", "--only", "nope"]) == 2


def test_tables_render_every_row():
    rows = [Row("a", "x", 1000, 1.5, 1.0, 2.0, 3, baseline="y", ratio=2.0), Row("a", "y", 1000, 3.0, 3, 3, 3)]
    assert len(format_table(rows).splitlines()) == 4
    assert "2.0x vs y" in markdown_table(rows)
