"""Recorders, screenshots, the HUD's figures and progress bars, driven through the runners' real code."""
from __future__ import annotations

import itertools

import numpy as np
import pytest
from PIL import Image

from games.ballworld import CONFIG
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.input.state import InputSample
from popecs.loop.runner import RunOptions, run_headless, run_window
from popecs.render.capture import Recorder, centisecond_durations, screenshot, unused_path
from popecs.render.context import RenderTarget, create_headless
from popecs.render.hud import Hud


def make_game():
    return ConfiguredGame(load_config(CONFIG), seed=3)


def fake_clock(step):
    """A clock that moves ``step`` seconds each time it is read."""
    ticks = itertools.count()
    return lambda: next(ticks) * step


@pytest.fixture
def fps_texts(monkeypatch):
    """What the HUD's "fps" item said in each frame a Recorder grabbed, in order."""
    texts, latest = [], {}
    set_text, add = Hud.set_text, Recorder.add

    def spy_text(self, key, text, *args, **kwargs):
        latest[key] = text
        return set_text(self, key, text, *args, **kwargs)

    def spy_add(self, surface, at=None):
        texts.append(latest.get("fps"))
        return add(self, surface, at)

    monkeypatch.setattr(Hud, "set_text", spy_text)
    monkeypatch.setattr(Recorder, "add", spy_add)
    return texts


# -- frame durations -------------------------------------------------------------------------------------------
def test_centisecond_durations_track_the_running_total_at_60_fps():
    times = np.arange(120) / 60.0  # every frame of a 60 fps run, 2 s
    kept, cs = centisecond_durations(times, 2.0)
    assert cs.sum() == 200
    assert cs.min() >= 2  # 1-centisecond GIF frames play at 10 cs in browsers: none are written
    # each kept frame starts within a centisecond of its own game time
    starts = np.concatenate([[0], np.cumsum(cs)[:-1]])
    assert np.all(np.abs(starts - times[kept] * 100) <= 1.0)


def test_recorder_durations_sum_to_the_time_recorded(tmp_path):
    rec = Recorder(tmp_path / "r.gif", fps=30)
    for i in range(10):
        rec.add_pixels(np.full((8, 8, 4), i * 25, np.uint8), at=i / 30)
    rec.save(end=10 / 30)
    with Image.open(tmp_path / "r.gif") as im:
        found = []
        for i in range(im.n_frames):
            im.seek(i)
            found.append(im.info["duration"])
    assert sum(found) == 330 and len(found) == 10  # 333.3 ms of frames, to the centisecond


def test_a_full_recorder_ends_where_it_started_dropping(tmp_path):
    rec = Recorder(tmp_path / "r.webp", fps=10, max_frames=3)
    for i in range(8):
        rec.add_pixels(np.full((8, 8, 4), i * 30, np.uint8), at=i * 0.1)
    assert rec.dropped == 5
    assert rec.duration(end=0.8) == pytest.approx(0.3)  # not 3 frames stretched over 0.8 s


def test_headless_recording_lasts_the_game_time(tmp_path):
    options = RunOptions(frames=45, record=str(tmp_path / "r.gif"), size=(96, 54), progress=False)
    result = run_headless(make_game(), options)
    assert result["recording_seconds"] == pytest.approx(45 / 60, abs=0.01)


# -- HUD figures -----------------------------------------------------------------------------------------------
def test_first_recorded_frame_shows_the_real_draw_count(tmp_path, fps_texts):
    options = RunOptions(frames=5, record=str(tmp_path / "r.gif"), size=(96, 54), progress=False,
                         clock=fake_clock(0.01))
    result = run_headless(make_game(), options)
    draws = [int(t.split()[-2]) for t in fps_texts]
    assert draws and all(d > 0 for d in draws), fps_texts  # never "0 draws"
    assert len(draws) == 3 and draws[-1] == result["draw_calls"]


def test_headless_hud_shows_the_measured_frame_rate(tmp_path, fps_texts):
    # the headless loop reads the clock once per finished frame: 0.05 s apart is 20 FPS
    options = RunOptions(frames=40, record=str(tmp_path / "r.gif"), size=(96, 54), progress=False,
                         clock=fake_clock(0.05))
    run_headless(make_game(), options)
    assert fps_texts[0].startswith("  -- FPS")  # nothing measured before the first frame finished
    assert fps_texts[-1].startswith(" 20.0 FPS"), fps_texts[-1]  # not the nominal 60


# -- screenshots never overwrite -------------------------------------------------------------------------------
def test_unused_path_adds_a_counter(tmp_path):
    (tmp_path / "s.png").write_bytes(b"x")
    (tmp_path / "s-2.png").write_bytes(b"x")
    assert unused_path(tmp_path / "s.png") == tmp_path / "s-3.png"
    assert unused_path(tmp_path / "t.png") == tmp_path / "t.png"


class FakeWindow(RenderTarget):
    """A headless framebuffer standing in for a glfw window (closes after ``frames`` frames)."""

    def __init__(self, frames, width=96, height=54):
        surface = create_headless(width, height)
        self.__dict__.update(surface.__dict__)
        self.frames_left = frames

    @property
    def should_close(self):
        return self.frames_left <= 0

    def poll(self):
        pass

    def swap(self):
        self.frames_left -= 1

    def close(self):
        self.frames_left = 0

    def toggle_fullscreen(self):
        pass


class F12Twice:
    """An input source pressing the screenshot key on frames 2 and 4 (released in between)."""

    def __init__(self):
        self.polls = 0

    def sample(self, world):
        self.polls += 1
        return InputSample.of({"screenshot"} if self.polls in (2, 4) else ())


def test_f12_twice_in_one_second_writes_two_files(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    window = FakeWindow(frames=6)
    try:
        run_window(make_game(), window, RunOptions(progress=False, clock=fake_clock(0.01)), F12Twice())
    finally:
        window.release()
    shots = sorted(tmp_path.glob("screenshot-*.png"))
    assert len(shots) == 2, shots  # the second did not overwrite the first
    for shot in shots:
        with Image.open(shot) as im:
            assert im.size == (96, 54)


def test_window_recording_lasts_the_time_it_was_shown(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # its F12 presses save screenshots in the current folder: not the repository's
    window = FakeWindow(frames=20)
    try:
        # the loop reads the clock twice a frame (frame start, frame end): 1/60 s a frame
        result = run_window(make_game(), window, RunOptions(progress=False, record=str(tmp_path / "w.gif"),
                                                             clock=fake_clock(1 / 120)), F12Twice())
    finally:
        window.release()
    assert result["recording_seconds"] == pytest.approx(20 / 60, abs=0.02)


def test_screenshot_without_a_name_never_overwrites(tmp_path):
    surface = create_headless(32, 16)
    try:
        first = screenshot(surface, folder=tmp_path)
        second = screenshot(surface, folder=tmp_path)
    finally:
        surface.release()
    assert first != second and first.is_file() and second.is_file()


# -- progress --------------------------------------------------------------------------------------------------
def test_headless_progress_shows_frames_game_time_and_rate(monkeypatch, capsys):
    monkeypatch.setenv("POPECS_PROGRESS_DELAY", "0")
    run_headless(make_game(), RunOptions(frames=61, progress=True))
    err = capsys.readouterr().err
    assert "running" in err and "61/61" in err and "frame/s" in err and "game time 1.0s" in err


def test_no_progress_off_a_terminal(monkeypatch, capsys):
    monkeypatch.setenv("POPECS_PROGRESS_DELAY", "0")
    monkeypatch.delenv("POPECS_PROGRESS", raising=False)
    run_headless(make_game(), RunOptions(frames=20))  # progress=None: decided by the stream, captured here
    assert capsys.readouterr().err == ""


def test_quiet_turns_progress_off_even_when_forced(monkeypatch, capsys):
    from popecs.loop import progress

    monkeypatch.setenv("POPECS_PROGRESS", "1")
    monkeypatch.setenv("POPECS_PROGRESS_DELAY", "0")
    monkeypatch.setattr(progress, "_quiet", False)
    progress.set_quiet(True)
    run_headless(make_game(), RunOptions(frames=20))
    progress.set_quiet(False)
    assert capsys.readouterr().err == ""


def test_encoding_a_recording_shows_progress(monkeypatch, capsys, tmp_path):
    monkeypatch.setenv("POPECS_PROGRESS_DELAY", "0")
    rec = Recorder(tmp_path / "r.png", fps=30)
    for i in range(6):
        rec.add_pixels(np.full((8, 8, 4), i * 40, np.uint8))
    rec.save(progress=True)
    err = capsys.readouterr().err
    assert "encoding r.png" in err and "6/6" in err


def test_content_build_shows_progress(monkeypatch, capsys, tmp_path):
    from content.build_content import FILES, main

    monkeypatch.setenv("POPECS_PROGRESS_DELAY", "0")
    main(tmp_path, progress=True)
    captured = capsys.readouterr()
    assert "building content" in captured.err and f"{len(FILES)}/{len(FILES)}" in captured.err  # a step per file
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(FILES)


def test_skin_problem_names_the_file(tmp_path):
    from popecs.render.skins import skin_problem

    bad = tmp_path / "bad.png"
    bad.write_bytes(b"\x89PNG broken")
    assert str(bad) in skin_problem(bad)
    assert skin_problem(CONFIG.parent.parent.parent / "content" / "models" / "hopper.pcx") is None


@pytest.mark.parametrize("size", [(480, 270), (1280, 720)])
def test_fps_and_status_never_overlap(tmp_path, monkeypatch, size):
    placed = {}
    set_text = Hud.set_text

    def spy(self, key, text, pos=(10, 10), **kwargs):
        placed[key] = (self, text, pos, kwargs.get("size"), kwargs.get("anchor", "lt"))
        return set_text(self, key, text, pos, **kwargs)

    monkeypatch.setattr(Hud, "set_text", spy)
    run_headless(make_game(), RunOptions(frames=3, screenshot=str(tmp_path / "s.png"), size=size, progress=False))
    hud, status, (sx, sy), _, _ = placed["status"]
    _, fps, (fx, fy), fsize, anchor = placed["fps"]
    sw, sh = hud.text_size(status)
    fw, fh = hud.text_size(fps, fsize)
    assert anchor == "rt"
    apart_x = fx - fw >= sx + sw
    apart_y = fy >= sy + sh
    assert apart_x or apart_y, (status, fps)
    assert fx <= size[0] and fy + fh <= size[1]
    if size[0] >= 1280:
        assert fy == sy  # side by side when there is room
