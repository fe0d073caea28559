"""The md2_load benchmark: its model has real files' GL commands, and the readers it compares read the same numbers.

No timing is asserted. vgio comes with the test extra, so the peer checks
run (never skip) where ../shared/md2/models is present.
"""
from __future__ import annotations

import numpy as np
import pytest

from benchmarks import bench_md2_load as bench
from benchmarks.targets import TARGETS
from popecs.md2 import load


def test_the_benchmark_model_is_covered_by_short_strips_and_fans_like_a_real_file():
    model = load(bench.model_bytes(8))
    cmds = model.glcmds
    assert (model.num_frames, model.num_vertices, len(model.triangles)) == (8, 2048, 4096)
    assert 900 <= len(cmds) <= 1300  # ~1,100: 3 to 4 triangles a command, as the real files' 2.9 to 3.7
    kinds = cmds.kinds()
    assert kinds.count("fan") > 100 and kinds.count("strip") > 100
    drawn = sorted(map(sorted, cmds.triangles().tolist()))
    assert drawn == sorted(map(sorted, model.triangles.tolist()))  # every triangle once


def test_the_per_vertex_reader_reads_what_load_reads():
    bench.check_same(bench.model_bytes(3, 8, 4))  # positions, normals, texcoords, triangles, names, GL commands


def test_vgio_and_popecs_read_the_same_numbers_from_every_real_file():
    paths = bench.real_files()
    if not paths:
        pytest.skip(f"real MD2 test data not available: {bench.REAL_MODELS} is missing")
    bench.check_folder(paths)
    decoded = bench.vgio_load(paths[0])
    assert decoded["positions"].dtype == np.float32 and decoded["normals"].shape == decoded["positions"].shape



def test_the_issue_15_targets_judge_this_benchmarks_rows():
    """The issue-15 targets read the rows this benchmark names (a quick run's rows would be judged)."""
    from benchmarks.harness import BenchContext
    from benchmarks.targets import evaluate
    rows = bench.run(BenchContext(tiny=True))
    assert {r.variant for r in rows} >= {"bulk", "per-vertex"}
    ours = [t for t in TARGETS if t.issue == 15 and t.name == "md2_load"]
    verdicts = {v.target.variant: v for v in evaluate(rows, ours)}
    assert verdicts["bulk"].status == "not measured"  # a tiny run has no 512-frame row
    if bench.real_files():
        assert verdicts["folder/popecs"].status in ("met", "missed") and verdicts["folder/popecs"].value is not None
