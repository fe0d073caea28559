"""The game's and `popecs md2 render`'s outputs do what they say, and a bad one stops before the run starts."""
from __future__ import annotations

import os
import subprocess
import sys

import moderngl
import pytest
from PIL import Image

from games.ballworld import CONFIG
from games.ballworld.autopilot import autopilot
from popecs.loop.cli import MAX_BALLS, game_main
from tests.config.test_config_errors import REPO, broken

MODEL = REPO / "content" / "models" / "hopper.md2"


def play(capsys, *argv):
    """Run Ballworld's command line in-process: (exit code, stdout, stderr lines)."""
    code = game_main(CONFIG, ["--headless", *map(str, argv)], autopilot=autopilot, prog="ballworld")
    out, err = capsys.readouterr()
    return code, out, err.strip().splitlines()


def refused(capsys, *argv):
    """The single stderr line of a command line refused at start-up (exit 2, nothing on stdout)."""
    code, out, err = play(capsys, *argv)
    assert code == 2, err
    assert out == "" and len(err) == 1 and "Traceback" not in err[0], err
    return err[0]


def durations(path):
    """Frame durations (ms) of an animated image (GIF, WebP, APNG)."""
    with Image.open(path) as im:
        found = []
        for i in range(im.n_frames):
            im.seek(i)
            im.load()  # WebP sets a frame's duration when it is decoded
            found.append(im.info["duration"])
        return found


def gl_largest():
    ctx = moderngl.create_standalone_context(require=330, backend="egl")
    try:
        from popecs.render.context import max_surface_size
        return max_surface_size(ctx)
    finally:
        ctx.release()


# -- screenshots -------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name,fmt", [("shot.png", "PNG"), ("shot.jpg", "JPEG"), ("shot.jpeg", "JPEG"),
                                      ("shot.webp", "WEBP")])
def test_screenshot_in_each_supported_format(tmp_path, capsys, name, fmt):
    path = tmp_path / name
    code, _out, err = play(capsys, "--frames", 3, "--screenshot", path)
    assert code == 0, err
    with Image.open(path) as im:
        assert im.format == fmt and im.size == (1280, 720)
        if fmt == "JPEG":
            assert im.mode == "RGB"
        colours = im.convert("RGB").getcolors(1 << 20)
        assert colours is not None and len(colours) > 10  # a drawn scene, not a blank image


@pytest.mark.parametrize("name", ["shot.bmp", "shot.tiff", "shot"])
def test_unsupported_screenshot_format_is_refused_before_the_run(tmp_path, capsys, name):
    line = refused(capsys, "--frames", 3, "--screenshot", tmp_path / name)
    assert line.startswith(f"ballworld: --screenshot {tmp_path / name}: unsupported image format")
    assert line.endswith("supported: .png, .jpg, .jpeg, .webp")
    assert list(tmp_path.iterdir()) == []


def run_popecs(*args):
    return subprocess.run([sys.executable, "-m", "popecs", *map(str, args)], cwd=REPO, capture_output=True,
                          text=True, timeout=120)


@pytest.mark.parametrize("name,fmt", [("m.jpg", "JPEG"), ("m.webp", "WEBP"), ("m.png", "PNG")])
def test_md2_render_writes_jpeg_as_rgb_and_webp(tmp_path, name, fmt):
    proc = run_popecs("md2", "render", MODEL, "-o", tmp_path / name, "--size", "96x64")
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    with Image.open(tmp_path / name) as im:
        assert im.format == fmt and im.size == (96, 64)
        assert fmt != "JPEG" or im.mode == "RGB"


def test_md2_render_refuses_an_unknown_format_in_one_line(tmp_path):
    proc = run_popecs("md2", "render", MODEL, "-o", tmp_path / "m.bmp")
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.strip().splitlines() == [
        f"popecs md2 render: -o {tmp_path / 'm.bmp'}: unsupported image format ('.bmp'); "
        "supported: .png, .jpg, .jpeg, .webp"]


# -- sizes -----------------------------------------------------------------------------------------------------
def test_game_size_beyond_gl_is_one_line_naming_the_largest(tmp_path, capsys):
    mw, mh = gl_largest()
    line = refused(capsys, "--frames", 3, "--size", f"{mw + 1}x{mh}", "--screenshot", tmp_path / "big.png")
    assert line == f"ballworld: --size {mw + 1}x{mh} is too large: this OpenGL allows at most {mw}x{mh}"
    assert not (tmp_path / "big.png").exists()


def test_md2_render_size_beyond_gl_is_one_line_naming_the_largest(tmp_path):
    mw, mh = gl_largest()
    proc = run_popecs("md2", "render", MODEL, "-o", tmp_path / "m.png", "--size", f"20x{mh + 1}")
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.strip().splitlines() == [
        f"popecs md2 render: --size 20x{mh + 1} is too large: this OpenGL allows at most {mw}x{mh}"]


# -- recordings ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("frames", [60, 61, 37])
def test_gif_frame_durations_add_up_to_game_time(tmp_path, capsys, frames):
    path = tmp_path / "run.gif"
    code, _out, err = play(capsys, "--frames", frames, "--autopilot", "--record", path, "--size", "160x90")
    assert code == 0, err
    found = durations(path)
    assert len(found) > 1
    assert abs(sum(found) - frames * 1000 / 60) <= 10  # within one centisecond of the game time
    assert min(found) >= 20  # no frame too short for a GIF viewer to honour


@pytest.mark.parametrize("name,fmt", [("run.webp", "WEBP"), ("run.png", "PNG"), ("run.gif", "GIF")])
def test_animated_recording_formats(tmp_path, capsys, name, fmt):
    path = tmp_path / name
    code, out, err = play(capsys, "--frames", 40, "--autopilot", "--record", path, "--size", "160x90")
    assert code == 0, err
    assert f"recording written to {path}" in out
    with Image.open(path) as im:
        assert im.format == fmt and im.is_animated and im.n_frames > 1 and im.size == (160, 90)
    assert abs(sum(durations(path)) - 40 * 1000 / 60) <= 10


def test_recording_to_a_folder_needs_a_trailing_slash(tmp_path, capsys):
    folder = tmp_path / "frames"
    code, _out, err = play(capsys, "--frames", 6, "--record", f"{folder}/", "--size", "64x48")
    assert code == 0, err
    assert sorted(p.name for p in folder.iterdir()) == ["frame_00000.png", "frame_00001.png", "frame_00002.png"]
    with Image.open(folder / "frame_00000.png") as im:
        assert im.size == (64, 48)


@pytest.mark.parametrize("name", ["run.mp4", "run", "run.avi"])
def test_unsupported_recording_is_refused_listing_the_formats(tmp_path, capsys, name):
    line = refused(capsys, "--frames", 3, "--record", tmp_path / name)
    assert line.startswith(f"ballworld: --record {tmp_path / name}: unsupported recording format")
    for listed in (".gif", ".webp", ".png (APNG)", "folder", "ending in /"):
        assert listed in line
    assert list(tmp_path.iterdir()) == []  # no folder of PNGs named run.mp4


def test_recording_into_an_existing_file_as_a_folder_is_refused(tmp_path, capsys):
    (tmp_path / "taken").write_text("x")
    line = refused(capsys, "--frames", 3, "--record", f"{tmp_path / 'taken'}/")
    assert "is a file, expected a folder" in line


# -- skins -----------------------------------------------------------------------------------------------------
def test_broken_skin_named_by_the_configuration_stops_at_start_up(tmp_path, capsys):
    bad = tmp_path / "bad.pcx"
    bad.write_bytes(b"\x0a\x05\x01\x08 this is not a picture")
    path = broken(tmp_path, "content:models/hopper.pcx", str(bad))
    code = game_main(path, ["--headless", "--frames", "3"], prog="ballworld")
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"ballworld: {path}: [prefabs.player.sprite.skin] skin '{bad}' cannot be read")


def test_configuration_naming_no_skin_still_runs(tmp_path, capsys):
    path = broken(tmp_path, ', skin = "content:models/hopper.pcx"', "")
    code = game_main(path, ["--headless", "--frames", "3", "--screenshot", str(tmp_path / "s.png")], prog="ballworld")
    _out, err = capsys.readouterr()
    assert code == 0, err
    assert (tmp_path / "s.png").is_file()


# -- balls -----------------------------------------------------------------------------------------------------
def test_balls_beyond_the_documented_limit_are_refused_at_once():
    proc = subprocess.run([sys.executable, "-m", "games.ballworld", "--headless", "--frames", "1",
                           "--balls", str(MAX_BALLS * 10)], cwd=REPO, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.strip().splitlines()[-1] == (
        f"ballworld: error: --balls {MAX_BALLS * 10:,} is more than the limit of {MAX_BALLS:,}")
    help_text = subprocess.run([sys.executable, "-m", "games.ballworld", "--help"], cwd=REPO, capture_output=True,
                               text=True, timeout=600).stdout
    assert f"at most {MAX_BALLS:,}" in " ".join(help_text.split())


# -- progress --------------------------------------------------------------------------------------------------
def _on_a_terminal(args, env_extra):
    """Run ``python -m games.ballworld ARGS`` with stderr on a pseudo-terminal; (exit code, what the terminal got)."""
    import pty

    master, slave = pty.openpty()
    env = {k: v for k, v in os.environ.items() if k != "POPECS_PROGRESS"}
    env.update(POPECS_PROGRESS_DELAY="0", **env_extra)
    proc = subprocess.Popen([sys.executable, "-m", "games.ballworld", *map(str, args)], cwd=REPO, env=env,
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=slave)
    os.close(slave)
    seen = bytearray()
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:  # EIO: the child closed the terminal
            break
        if not chunk:
            break
        seen += chunk
    proc.stdout.read()
    proc.wait(timeout=120)
    os.close(master)
    return proc.returncode, seen.decode(errors="replace")


def test_headless_run_shows_progress_on_a_terminal_and_not_with_quiet(tmp_path):
    code, terminal = _on_a_terminal(["--headless", "--frames", 40, "--record", tmp_path / "r.gif",
                                     "--size", "64x48"], {})
    assert code == 0, terminal
    assert "running" in terminal and "/40" in terminal and "frame/s" in terminal and "game time" in terminal
    assert "encoding r.gif" in terminal
    code, terminal = _on_a_terminal(["--headless", "--frames", 40, "--quiet"], {})
    assert code == 0 and terminal.strip() == ""


def test_headless_run_shows_no_progress_when_stderr_is_not_a_terminal(monkeypatch):
    monkeypatch.setenv("POPECS_PROGRESS_DELAY", "0")
    monkeypatch.delenv("POPECS_PROGRESS", raising=False)
    proc = subprocess.run([sys.executable, "-m", "games.ballworld", "--headless", "--frames", "40"], cwd=REPO,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and proc.stderr == ""


def test_spawning_many_balls_shows_progress(monkeypatch):
    proc = subprocess.run([sys.executable, "-m", "games.ballworld", "--headless", "--frames", "1", "--balls", "300"],
                          cwd=REPO, capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, POPECS_PROGRESS="1", POPECS_PROGRESS_DELAY="0"))
    assert proc.returncode == 0, proc.stderr
    assert "spawning balls" in proc.stderr and "300/300" in proc.stderr


def test_size_is_checked_before_the_game_is_built(tmp_path, capsys, monkeypatch):
    import popecs.config.game

    def never(self, *args, **kwargs):
        raise AssertionError("the game was built before --size was checked")

    monkeypatch.setattr(popecs.config.game.ConfiguredGame, "__init__", never)
    mw, mh = gl_largest()
    line = refused(capsys, "--frames", 3, "--balls", 1000, "--size", f"{mw}x{mh * 2}", "--record",
                   tmp_path / "r.gif")
    assert line == f"ballworld: --size {mw}x{mh * 2} is too large: this OpenGL allows at most {mw}x{mh}"


def test_broken_skin_found_beside_the_model_stops_at_start_up(tmp_path, capsys):
    import shutil

    models = tmp_path / "models"
    models.mkdir()
    shutil.copy(REPO / "content" / "models" / "hopper.md2", models / "hopper.md2")
    (models / "hopper.pcx").write_bytes(b"\x0a\x05\x01\x08 not a picture either")
    named = 'model = "content:models/hopper.md2", skin = "content:models/hopper.pcx"'
    text = CONFIG.read_text().replace(named, f'model = "{models / "hopper.md2"}"')
    assert str(models) in text
    path = tmp_path / "world.toml"
    path.write_text(text.replace("../../content", str(REPO / "content")))
    code = game_main(path, ["--headless", "--frames", "3"], prog="ballworld")
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"ballworld: {path}: [prefabs.player.sprite.model] the skin found beside "
                               f"{models / 'hopper.md2'}: skin '{models / 'hopper.pcx'}' cannot be read")


# -- outputs that cannot be made, and the end of a long run --------------------------------------------------
@pytest.mark.skipif(not os.path.isdir("/proc"), reason="needs /proc (a folder no file can be made in)")
@pytest.mark.parametrize("flag, name", [("--screenshot", "x.png"), ("--record", "r.gif")])
def test_a_folder_no_file_can_be_made_in_is_refused_before_the_run(capsys, flag, name):
    # /proc passes the permission bits for root; only trying to make a file tells
    line = refused(capsys, "--frames", 3, flag, f"/proc/{name}")
    assert line == f"ballworld: {flag} /proc/{name}: folder /proc is not writable"


def test_the_whole_state_is_hashed_only_when_the_summary_is_printed(capsys, monkeypatch):
    import popecs.config.game as configured

    def no_hashing(world):
        raise AssertionError("state_digest ran for a run that prints no JSON")

    monkeypatch.setattr(configured, "state_digest", no_hashing)
    code, out, err = play(capsys, "--frames", 3)
    assert code == 0, err
    assert "after 3 frames" in out
    monkeypatch.undo()
    code, out, err = play(capsys, "--frames", 3, "--json")
    assert code == 0 and '"state_digest"' in out


@pytest.mark.parametrize("command", ["render", "view"])
@pytest.mark.parametrize("broken_skin", ["missing", "corrupt"])
def test_md2_tools_refuse_a_named_skin_they_cannot_read(tmp_path, command, broken_skin):
    skin = tmp_path / "skin.pcx"
    if broken_skin == "corrupt":
        skin.write_bytes(b"\x0a\x05\x01\x08 not a picture")
    extra = ["-o", tmp_path / "m.png"] if command == "render" else []
    proc = run_popecs("md2", command, MODEL, "--skin", skin, *extra)
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"popecs md2 {command}: --skin {skin}: skin '{skin}'"), lines
    assert not (tmp_path / "m.png").exists()
