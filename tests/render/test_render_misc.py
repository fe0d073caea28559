"""Shaders, contexts, animation clocks, HUD, capture and the md2 CLI commands."""

import numpy as np
import pytest

from popecs.render.animation import AnimationClocks, AnimationSet, frame_pairs
from tests.render.conftest import REPO, lit_mask, shared_model
from tests.render.md2_fixtures import leaning_box


# -- shaders and contexts -----------------------------------------------------
@pytest.mark.gl
def test_shader_error_names_the_shader_and_shows_the_log(gl_context):
    from popecs.render.shaders import ShaderError, compile_program

    bad = "#version 330\nout vec4 f;\nvoid main() { f = vec4(undefined_thing); }\n"
    good_vs = "#version 330\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0, 1); }\n"
    with pytest.raises(ShaderError) as info:
        compile_program(gl_context, "my_broken_shader", good_vs, bad)
    assert "my_broken_shader" in str(info.value)
    assert "undefined_thing" in str(info.value)


@pytest.mark.gl
def test_read_pixels_is_top_row_first_and_png_round_trips(make_target, tmp_path):
    from PIL import Image

    target = make_target(4, 4)
    target.fbo.clear(0, 0, 0, 1)
    target.ctx.scissor = (0, 2, 4, 2)     # GL's top half (y from the bottom)
    target.fbo.clear(1, 0, 0, 1)
    target.ctx.scissor = None
    px = target.read_pixels()
    assert px.shape == (4, 4, 4) and px.dtype == np.uint8
    assert (px[0, :, 0] == 255).all() and (px[3, :, 0] == 0).all()
    path = target.save_png(tmp_path / "shot.png")
    assert np.array_equal(np.asarray(Image.open(path)), px)


def test_window_without_display_raises_a_clear_error(monkeypatch):
    from popecs.render.context import GlfwWindow, RenderContextError

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(RenderContextError, match="no display"):
        GlfwWindow(64, 64)


@pytest.mark.gl
def test_create_context_falls_back_to_headless_without_display(monkeypatch):
    from popecs.render import RenderTarget, create_context

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    surface = create_context(None, 32, 16)
    try:
        assert isinstance(surface, RenderTarget) and surface.size == (32, 16)
    finally:
        surface.release()


WINDOW_SCRIPT = """
import sys
import numpy as np
from PIL import Image
from popecs.camera import Camera
from popecs.render import GlfwWindow
from popecs.render.capture import screenshot
from popecs.render.sprites import SpriteRenderer

window = GlfwWindow(200, 120, "popecs test")
cam = Camera((0, 0, 10, 6), window.size, show_fraction=1.0)
window.clear((0, 0, 0, 1))
SpriteRenderer(window.ctx).draw_circles(cam, np.array([[5.0, 3.0]]), 1.0, (1, 0, 0, 1))
path = screenshot(window, sys.argv[1])
window.swap()
window.poll()
assert not window.should_close
window.close()
assert window.should_close
window.release()
px = np.asarray(Image.open(path))
cx, cy = cam.world_to_screen((5.0, 3.0)).astype(int)
assert px[cy, cx, 0] > 100 and px[cy, cx, 1] < 60, px[cy, cx]
print("window ok")
"""


def _run_with_display(args, display, timeout=600):  # a hang guard, not a speed limit
    # A fresh process: Mesa's GLX in a process that already made an EGL
    # context (the other GL tests) exits without a message.
    import os
    import subprocess
    import sys

    env = dict(os.environ, DISPLAY=display)
    return subprocess.run([sys.executable, *args], env=env, capture_output=True, text=True, timeout=timeout,
                          cwd=str(REPO))


@pytest.mark.xvfb
def test_window_opens_draws_screenshots_and_closes(xvfb_display, tmp_path):
    shot = tmp_path / "window.png"
    proc = _run_with_display(["-c", WINDOW_SCRIPT, str(shot)], xvfb_display)
    assert proc.returncode == 0, proc.stderr
    assert "window ok" in proc.stdout and shot.exists()


@pytest.mark.xvfb
def test_md2_viewer_plays_and_screenshots(xvfb_display, tmp_path):
    import popecs.md2 as md2

    model_path = tmp_path / "box.md2"
    md2.save(leaning_box(), model_path)
    shot = tmp_path / "viewer.png"
    proc = _run_with_display(["-m", "popecs", "md2", "view", str(model_path), "--anim", "lean", "--size", "160x120",
                              "--max-frames", "5", "--screenshot", str(shot)], xvfb_display)
    assert proc.returncode == 0, proc.stderr
    from PIL import Image

    assert lit_mask(np.asarray(Image.open(shot))).sum() > 100


# -- animation ----------------------------------------------------------------
def test_frame_pairs_loop_and_hold():
    fa, fb, t = frame_pairs(40, 45, 10.0, np.array([0.0, 0.25, 0.55, 0.6]), True)
    assert fa.tolist() == [40, 42, 45, 40] and fb.tolist() == [41, 43, 40, 41]
    assert t == pytest.approx([0.0, 0.5, 0.5, 0.0])
    fa, fb, t = frame_pairs(178, 183, 7.0, np.array([0.5, 10.0]), False)
    assert (fa[1], fb[1], t[1]) == (183, 183, 0.0), "a death holds its last frame"
    assert fb[0] == fa[0] + 1


def test_animation_set_from_frame_names_and_clocks():
    anims = AnimationSet.for_model(leaning_box())
    assert anims["stand"].first == 0 and anims["death"].first == 2 and not anims["death"].loop
    assert "lean" in anims
    with pytest.raises(KeyError, match="stand"):
        anims.index("nope")
    clocks = AnimationClocks(anims, 3)
    clocks.set_state([1], "death")
    clocks.step(100.0)
    clocks.set_state([0, 1], "death")     # 0 starts dying; 1 is already dying: its clock is kept
    fa, fb, blend = clocks.frames()
    death, stand = anims.index("death"), anims.index("stand")
    assert clocks.state.tolist() == [death, death, stand], "both selected critters die, the third stands"
    assert fa.tolist() == [2, 2, 0] and fb.tolist() == [2, 2, 0], "death01 held by both dying, stand01 by the third"
    assert blend.tolist() == [0.0, 0.0, 0.0]
    assert clocks.elapsed[1] == 100.0 and clocks.elapsed[0] == 0.0


def test_animation_set_for_sydney_uses_standard_rates():
    import popecs.md2 as md2

    anims = AnimationSet.for_model(md2.load(shared_model("irrlicht_sydney.md2")))
    assert (anims["run"].first, anims["run"].last, anims["run"].fps) == (40, 45, 10.0)
    assert anims["stand"].fps == 9.0 and not anims["death"].loop


# -- HUD and capture ------------------------------------------------------------
@pytest.mark.gl
def test_hud_text_appears_and_is_rasterised_only_on_change(make_target, gl_context):
    from popecs.render.hud import Hud

    target = make_target(320, 180)
    hud = Hud(gl_context)
    for _ in range(3):
        hud.set_text("score", "Score: 12", (10, 10))
        hud.draw(target.size)
    assert hud.rasterise_count == 1
    hud.set_text("score", "Score: 13", (10, 10))
    hud.set_timings({"physics": 1.25, "render": 3.5})
    hud.set_text("over", "GAME OVER", (160, 90), anchor="mm", size=32, color=(255, 0, 0, 255))
    hud.draw(target.size)
    assert hud.rasterise_count == 4
    px = target.read_pixels()
    assert lit_mask(px[5:35, 5:140]).sum() > 50
    red = px[75:105, 60:260]
    assert ((red[..., 0] > 150) & (red[..., 1] < 60)).sum() > 100


@pytest.mark.gl
def test_recording_writes_a_gif_and_png_frames(make_target, gl_context, tmp_path):
    from PIL import Image

    from popecs.render.capture import record

    target = make_target(32, 32)

    def draw(i):
        target.clear((i / 4, 0, 0, 1))

    gif = record(target, draw, 4, tmp_path / "clip.gif", fps=10)
    with Image.open(gif) as im:
        assert im.n_frames == 4
    folder = record(target, draw, 3, tmp_path / "frames")
    assert sorted(p.name for p in folder.iterdir()) == ["frame_00000.png", "frame_00001.png", "frame_00002.png"]


# -- CLI --------------------------------------------------------------------------
@pytest.mark.gl
def test_md2_render_command_writes_a_png(tmp_path, capsys):
    import popecs.md2 as md2
    from popecs.cli import main
    from PIL import Image

    model_path = tmp_path / "box.md2"
    md2.save(leaning_box(), model_path)
    out = tmp_path / "box.png"
    assert main(["md2", "render", str(model_path), "-o", str(out), "--frame", "1", "--size", "96x64"]) == 0
    px = np.asarray(Image.open(out))
    assert px.shape == (64, 96, 4)
    assert (np.abs(px[..., :3].astype(int) - px[0, 0, :3]).sum(axis=2) > 30).sum() > 50


def test_md2_render_bad_model_exits_2_with_the_message(tmp_path, capsys):
    from popecs.cli import main

    bad = tmp_path / "bad.md2"
    bad.write_bytes(b"not an md2 file at all")
    assert main(["md2", "render", str(bad), "-o", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert "bad.md2" in err
    assert main(["md2", "view", str(bad)]) == 2
