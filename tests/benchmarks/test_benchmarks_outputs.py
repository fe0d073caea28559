"""What `python -m benchmarks` leaves behind: the plot (by default, titles that fit, few lines a panel),
progress on a terminal only, and the README section naming its commit and machine.

These run fake one-row benchmarks (no timing is asserted), so they are quick
and do not depend on the machine's speed.
"""
from __future__ import annotations

import io
import subprocess
import sys
import types

import numpy as np
import pytest
from PIL import Image

from benchmarks import __main__ as cli
from benchmarks.harness import Row, timed_row
from benchmarks.machine import commit, cpu_model, machine_lines, memory_gib
from benchmarks.plot import MAX_LINES_PER_PANEL, plot_loglog, split_panels
from benchmarks.readme import END, START, readme_section, replace_section
from benchmarks.targets import evaluate

LONG = ("load a 2048-vertex, 4096-triangle MD2 (N = frames) from bytes: bulk numpy vs struct per vertex, "
        "then every frame decoded and checked")


def _rows(name: str, variants: int, sizes=(1000, 10_000)) -> list[Row]:
    return [Row(name, f"variant-{v:02d}", n, (v + 1) * n / 1000, 1, 1, 1) for v in range(variants) for n in sizes]


def _inside(bbox, box) -> bool:
    return box[0] <= bbox[0] and box[1] <= bbox[1] and bbox[2] <= box[2] and bbox[3] <= box[3]


def _fake_benchmark(name: str = "fake", n: int = 1234) -> types.ModuleType:
    module = types.ModuleType(f"benchmarks.bench_{name}")
    module.NAME, module.DESCRIPTION = name, "a fake benchmark timing nothing"
    module.run = lambda ctx: [timed_row(name, "only", n, lambda: None, ctx),
                              timed_row(name, "only", n * 10, lambda: None, ctx)]
    return module


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


# -- the plot --------------------------------------------------------------------
def test_titles_and_subtitles_wrap_inside_their_panels_and_are_shown_whole(tmp_path):
    rows = _rows("md2_load_with_a_long_benchmark_name", 2) + _rows("physics", 2)
    layout = plot_loglog(rows, str(tmp_path / "p.png"), panel=(420, 320),
                         title="popecs benchmarks (quick): median ms vs N, log-log, on a narrow page",
                         subtitles={"md2_load_with_a_long_benchmark_name": LONG, "physics": "short"})
    assert layout.texts
    for text, bbox, box in layout.texts:
        assert _inside(bbox, box), (text, bbox, box)
        assert _inside(bbox, (0, 0, *layout.size)), (text, bbox, layout.size)
    shown = " ".join(t for t, _, _ in layout.texts)
    assert " ".join(LONG.split()[-6:]) in shown  # the end of the subtitle is drawn, not cut off
    with Image.open(tmp_path / "p.png") as img:
        px = np.asarray(img.convert("L"))
    assert px.shape == (layout.size[1], layout.size[0])
    assert px[:, -3:].min() > 200  # nothing drawn off the right edge
    assert (px < 100).sum() > 1000  # and something drawn


def test_a_benchmark_with_many_lines_is_split_over_panels_of_few_lines(tmp_path):
    rows = _rows("ballworld", 13) + _rows("physics", 2)
    layout = plot_loglog(rows, str(tmp_path / "p.png"))
    ballworld = [spec for spec, _ in layout.panels if spec.name == "ballworld"]
    assert len(ballworld) == 3
    assert all(len(spec.variants) <= MAX_LINES_PER_PANEL for spec, _ in layout.panels)
    shown = [v for spec in ballworld for v in spec.variants]
    assert sorted(shown) == [f"variant-{v:02d}" for v in range(13)]  # each line exactly once
    assert next(iter(ballworld[0].variants)) == "variant-12"  # the costliest lines first
    assert all("of 13 lines" in spec.title for spec in ballworld)
    for text, bbox, box in layout.texts:
        assert _inside(bbox, box), (text, bbox, box)


def test_split_keeps_small_benchmarks_whole():
    data = {"a": {"x": [(1, 1.0)], "y": [(1, 2.0)]}}
    (spec,) = split_panels(data, {"a": "sub"})
    assert spec.title == "a" and spec.subtitle == "sub" and list(spec.variants) == ["x", "y"]


def test_the_plot_is_written_by_default_and_its_path_printed(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(cli, "discover", lambda: [_fake_benchmark()])
    monkeypatch.chdir(tmp_path)
    assert cli.main(["--tiny", "--quiet"]) == 0
    out = capsys.readouterr().out
    plot = tmp_path / "benchmarks" / "out" / "benchmarks.png"
    assert plot.is_file() and f"plot: {cli.DEFAULT_PLOT}" in out
    with Image.open(plot) as img:
        assert img.width >= 400
    plot.unlink()
    assert cli.main(["--tiny", "--quiet", "--no-plot"]) == 0
    assert not plot.exists() and "plot:" not in capsys.readouterr().out


def test_a_plot_into_a_missing_folder_is_refused_before_running(tmp_path, monkeypatch, capsys):
    ran = []
    module = _fake_benchmark()
    module.run = lambda ctx: ran.append(1) or []
    monkeypatch.setattr(cli, "discover", lambda: [module])
    assert cli.main(["--tiny", "--plot", str(tmp_path / "nope" / "p.png")]) == 2
    err = capsys.readouterr().err
    assert "does not exist" in err and len(err.strip().splitlines()) == 1 and not ran


# -- progress --------------------------------------------------------------------
def test_progress_on_a_terminal_names_the_benchmark_and_its_n(monkeypatch, capsys):
    monkeypatch.setattr(cli, "discover", lambda: [_fake_benchmark(n=4321)])
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert cli.main(["--tiny", "--no-plot"]) == 0
    shown = terminal.getvalue()
    assert "fake" in shown and "n=4321" in shown and "n=43210" in shown and "1/1" in shown


@pytest.mark.parametrize("argv, terminal", [(["--quiet"], True), ([], False)])
def test_no_progress_when_quiet_or_not_a_terminal(monkeypatch, capsys, argv, terminal):
    monkeypatch.setattr(cli, "discover", lambda: [_fake_benchmark(n=4321)])
    stream = _Terminal() if terminal else io.StringIO()
    monkeypatch.setattr(sys, "stderr", stream)
    assert cli.main(["--tiny", "--no-plot", *argv]) == 0
    assert stream.getvalue() == ""
    assert "fake" in capsys.readouterr().out  # the table itself still prints


def test_progress_draws_on_a_pseudo_terminal_that_reports_no_size():
    import os
    import select

    from benchmarks.progress import BenchProgress

    master, slave = os.openpty()  # a fresh pty reports 0 columns x 0 rows; tqdm alone would draw nothing
    try:
        with os.fdopen(slave, "w", closefd=False) as stream:
            bar = BenchProgress(2, enabled=True, stream=stream)
            bar.start("physics [bulk] n=1000")
            bar.done()
            bar.close()
            stream.flush()
        shown = ""  # the pty hands the writes over in pieces: read until the final bar arrived (10 s: a hang guard)
        while not ("1/2 benchmarks done" in shown and "n=1000" in shown) and select.select([master], [], [], 10)[0]:
            shown += os.read(master, 65536).decode(errors="replace")
    finally:
        os.close(master)
        os.close(slave)
    assert "1/2 benchmarks done" in shown and "physics [bulk] n=1000" in shown, shown


def test_quiet_silences_the_engines_own_bars_too(monkeypatch, capsys):
    import popecs.loop.progress as engine_progress

    monkeypatch.setattr(cli, "discover", lambda: [_fake_benchmark(n=4321)])
    monkeypatch.setattr(engine_progress, "_quiet", False)
    monkeypatch.setattr(sys, "stderr", _Terminal())
    assert cli.main(["--tiny", "--no-plot", "--quiet"]) == 0
    assert not engine_progress.progress_enabled(_Terminal())


# -- the README section ------------------------------------------------------------
INFO = {"commit": "abc1234+dirty", "date": "2026-12-16 07:00 UTC", "cpu": "Test CPU 9000", "cores": 2,
        "ram_gib": 7.8, "os": "Linux-test", "python": "3.11.7", "numpy": "2.4.6", "gl": "llvmpipe (4.5)"}

SAMPLE = f"""# project

Intro text that must stay.

## Benchmarks

Hand-written words above the section.

{START}
old table from a commit 17 commits ago: 2fdc621
{END}

## Testing

Words after the section.
"""


def _section() -> str:
    rows = [Row("physics", "bulk", 10_000, 0.2, 0.2, 0.2, 3, baseline="per-entity", ratio=30.0),
            Row("physics", "per-entity", 10_000, 6.0, 6.0, 6.0, 3)]
    return readme_section("quick", rows, evaluate(rows), INFO, 12.0, "benchmarks/results.png", [])


def test_replace_section_swaps_only_what_is_between_the_markers():
    new = replace_section(SAMPLE, _section())
    before, after = SAMPLE.split(START)[0], SAMPLE.split(END)[1]
    assert new.startswith(before + START) and new.endswith(END + after)
    assert "2fdc621" not in new
    inner = new.split(START)[1].split(END)[0]
    assert "commit abc1234+dirty" in inner and "2026-12-16 07:00 UTC" in inner
    assert "`python -m benchmarks --quick --readme`" in inner
    assert "Test CPU 9000, 2 cores, 7.8 GiB RAM" in inner and "llvmpipe (4.5)" in inner
    assert "Linux-test" in inner and "Python 3.11.7, numpy 2.4.6" in inner
    assert "| physics | bulk | 10,000 | 0.200 | 30.0x vs per-entity |" in inner
    assert "![" in inner and "(benchmarks/results.png)" in inner
    assert replace_section(new, _section()) == new  # idempotent: a second run changes nothing else


@pytest.mark.parametrize("text", ["no markers", f"{START} twice {START} {END}", f"{END} before {START}"])
def test_replace_section_refuses_a_readme_without_one_pair_of_markers(text):
    with pytest.raises(ValueError, match="benchmarks:"):
        replace_section(text, "x")


def test_readme_run_rewrites_the_section_from_this_run(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(cli, "discover", lambda: [_fake_benchmark()])
    readme = tmp_path / "README.md"
    readme.write_text(SAMPLE)
    plot = tmp_path / "results.png"
    assert cli.main(["--tiny", "--quiet", "--readme", str(readme), "--plot", str(plot),
                     "--markdown", str(tmp_path / "RESULTS.md")]) == 0
    text = readme.read_text()
    inner = text.split(START)[1].split(END)[0]
    assert text.split(START)[0] == SAMPLE.split(START)[0] and text.split(END)[1] == SAMPLE.split(END)[1]
    assert f"commit {commit()}" in inner and "`python -m benchmarks --tiny --readme`" in inner
    assert "| fake | only | 1,234 |" in inner and "(results.png)" in inner and plot.is_file()
    assert cpu_model() in inner


def test_readme_without_markers_is_a_one_line_error_before_running(tmp_path, monkeypatch, capsys):
    ran = []
    module = _fake_benchmark()
    module.run = lambda ctx: ran.append(1) or []
    monkeypatch.setattr(cli, "discover", lambda: [module])
    readme = tmp_path / "README.md"
    readme.write_text("# no section here\n")
    assert cli.main(["--tiny", "--readme", str(readme)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "README.md" in err and "marker" in err
    assert not ran and readme.read_text() == "# no section here\n"


def test_the_repository_readme_has_the_markers():
    from benchmarks.machine import REPO

    text = (REPO / "README.md").read_text()
    assert text.count(START) == 1 and text.count(END) == 1 and text.index(START) < text.index(END)


# -- the machine -----------------------------------------------------------------
def test_machine_parses_cpuinfo_and_meminfo():
    assert cpu_model("processor\t: 0\nmodel name\t: Intel(R) Xeon(R) Gold 6130\n") == "Intel(R) Xeon(R) Gold 6130"
    assert memory_gib("MemTotal:        8040360 kB\nMemFree: 1 kB\n") == 7.7
    lines = machine_lines(INFO)
    assert lines[0] == "- CPU: Test CPU 9000, 2 cores, 7.8 GiB RAM"


def test_commit_is_short_head_and_says_dirty(tmp_path):
    git = ["git", "-C", str(tmp_path), "-c", "user.name=t", "-c", "user.email=t@t"]
    try:
        subprocess.run([*git, "init", "-q"], check=True)
    except (OSError, subprocess.CalledProcessError) as exc:
        pytest.skip(f"git is not usable here: {exc}")
    (tmp_path / "f.txt").write_text("one\n")
    subprocess.run([*git, "add", "f.txt"], check=True)
    subprocess.run([*git, "commit", "-q", "-m", "one"], check=True)
    head = subprocess.run([*git, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    assert commit(tmp_path) == head
    (tmp_path / "untracked.txt").write_text("not part of the commit, not dirt\n")
    assert commit(tmp_path) == head
    (tmp_path / "f.txt").write_text("two\n")
    assert commit(tmp_path) == f"{head}+dirty"
    assert commit(tmp_path / "nowhere") is None
