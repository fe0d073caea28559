"""``popecs sweep``: a table and a plot from the command line; every mistake one line on stderr, exit code 2."""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from popecs.cli import main as popecs
from popecs.sweep import read_csv, settings_product
from popecs.sweep.plot import plot_sweep


def _refused(capsys, argv):
    assert popecs(["sweep", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("popecs sweep: ") and err.count("\n") == 1, err
    return err


@pytest.mark.parametrize("sets, words", [
    (["rules.ball_rate=1,2"], ["[rules.ball_rate] unknown key; expected one of:", "first_balls", "grace",
                               "rate_per_point"]),
    (["rules.first_balls=1.5"], ["[rules.first_balls] must be an integer, got 1.5"]),
    (["rules.grace=fast"], ["[rules.grace] must be a finite number >= 0, got 'fast'"]),
    (["spawners.bals.rate=1"], ["[spawners.bals] no such table in [spawners]; the tables there: balls"]),
    (["rules.grace"], ["expected KEY=V1,V2,..."]),
    (["grace=1,2"], ["must be a dotted path into the world configuration"]),
    (["rules.grace=1,,2"], ["an empty value"]),
    (["rules.grace=1,1"], ["the value 1 is given twice"]),
    (["rules.grace=1", "rules.grace=2"], ["rules.grace is given twice"]),
    (["game.seed=1,2"], ["the seeds come from --seeds"]),
])
def test_a_bad_setting_is_refused_before_any_run(capsys, tmp_path, sets, words):
    argv = ["ballworld", "--seeds", "2", "--out", str(tmp_path / "t.csv")]
    for s in sets:
        argv += ["--set", s]
    err = _refused(capsys, argv)
    for w in words:
        assert w in err
    assert not (tmp_path / "t.csv").exists()


@pytest.mark.parametrize("extra, words", [
    (["--seeds", "0"], "--seeds must be at least 1, got 0"),
    (["--seeds", "2", "--frames", "0"], "--frames must be at least 1, got 0"),
    (["--seeds", "2", "--plot", "p.gif"], "the format is the extension; expected one of .png, .svg, .pdf"),
    (["--seeds", "2", "--policy", "nowhere:fn"], "--policy nowhere:fn: cannot import 'nowhere'"),
])
def test_bad_options_are_refused(capsys, tmp_path, monkeypatch, extra, words):
    monkeypatch.chdir(tmp_path)
    assert words in _refused(capsys, ["ballworld", *extra, "--out", "t.csv"])


def test_an_unknown_game_or_folder_is_refused(capsys, tmp_path):
    assert "no game named 'balworld'; did you mean 'ballworld'?" in _refused(
        capsys, ["balworld", "--seeds", "1", "--out", str(tmp_path / "t.csv")])
    assert "does not exist" in _refused(capsys, ["ballworld", "--seeds", "1", "--out",
                                                 str(tmp_path / "nowhere" / "t.csv")])


def test_a_sweep_writes_its_table_and_plot(capsys, tmp_path, monkeypatch):
    monkeypatch.setenv("POPECS_PROGRESS", "1")  # the bar, off a terminal too, from the first run on
    monkeypatch.setenv("POPECS_PROGRESS_DELAY", "0")
    out, png = tmp_path / "t.csv", tmp_path / "t.png"
    assert popecs(["sweep", "ballworld", "--seeds", "3", "--seed-start", "5", "--set", "rules.first_balls=1,2",
                   "--frames", "2", "--policy", "none", "--workers", "1", "--out", str(out),
                   "--plot", str(png)]) == 0
    said = capsys.readouterr()
    assert "6 runs in" in said.err and "runs/s on 1 process" in said.err
    assert all(f"| {n}/6 [" in said.err for n in (0, 2, 3, 5, 6))  # the bar counts the runs of each group
    assert "rules.first_balls=1: score mean 0.00" in said.out and f"plot written to {png}" in said.out
    rows = read_csv(out)
    assert [(r["rules.first_balls"], r["seed"]) for r in rows] == [(n, s) for n in (1, 2) for s in (5, 6, 7)]
    assert all(r["frames"] == 2 and r["steps"] == 4 and r["game"] == "ballworld" for r in rows)
    with Image.open(png) as image:
        assert image.format == "PNG" and image.width > 600 and image.height > 400
        pixels = np.asarray(image.convert("RGB"))
    assert len(np.unique(pixels.reshape(-1, 3), axis=0)) > 20  # drawn, not blank


def test_the_plot_has_a_group_per_setting_in_each_panel(tmp_path):
    settings = settings_product(["rules.grace=1,2,3"])
    rows = [{"rules.grace": s["rules.grace"], "seed": k, "score": k % 4 + i, "time": 1.0 + k, "game_over": k % 2 == 0}
            for i, s in enumerate(settings) for k in range(10)]
    fig = plot_sweep(rows, settings, tmp_path / "p.png")
    score_violin, score_hist, life_violin, life_hist = fig.axes
    assert [t.get_text() for t in score_violin.get_xticklabels()] == ["rules.grace=1", "rules.grace=2",
                                                                     "rules.grace=3"]
    assert [t.get_text() for t in life_violin.get_xticklabels()] == [f"rules.grace={g}\ngame over 5/10"
                                                                    for g in (1, 2, 3)]
    for hist in (score_hist, life_hist):
        assert [t.get_text() for t in hist.get_legend().get_texts()] == ["rules.grace=1", "rules.grace=2",
                                                                         "rules.grace=3"]
    assert (tmp_path / "p.png").stat().st_size > 10_000
