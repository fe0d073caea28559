"""Ballworld as a user runs it: the command line, determinism, save/load, the autopilot, the screenshot."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ballworld_helpers import make_game
from games.ballworld.autopilot import autopilot
from games.ballworld.rules import Ball, Hoop
from popecs.loop.runner import RunOptions, run_headless

REPO = Path(__file__).resolve().parents[2]
SUMMARY_KEYS = {"frames", "score", "health", "hoops", "jumps", "bumps", "balls_spawned", "game_over", "state_digest"}


def cli(*args, timeout=600):  # a hang guard, not a speed limit
    """Run `python -m games.ballworld ...` and return (exit code, stdout, stderr)."""
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    proc = subprocess.run([sys.executable, "-m", "games.ballworld", *args], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=timeout)
    return proc.returncode, proc.stdout, proc.stderr


def test_headless_json_is_reproducible_and_complete():
    runs = [cli("--headless", "--frames", "240", "--seed", "5", "--autopilot", "--json") for _ in range(2)]
    for code, _, err in runs:
        assert code == 0, err
    a, b = (json.loads(out) for _, out, _ in runs)
    assert set(a) >= SUMMARY_KEYS
    assert a == b
    assert a["frames"] == 240 and a["steps"] == 480
    code, out, _ = cli("--headless", "--frames", "240", "--seed", "6", "--autopilot", "--json")
    assert json.loads(out)["state_digest"] != a["state_digest"]


def test_save_after_600_and_load_for_600_more_equals_1200(tmp_path):
    save = tmp_path / "bw.sav"
    code, out, err = cli("--headless", "--frames", "600", "--autopilot", "--save", str(save), "--json")
    assert code == 0, err
    first = json.loads(out)
    code, out, err = cli("--headless", "--frames", "600", "--autopilot", "--load", str(save), "--json")
    assert code == 0, err
    resumed = json.loads(out)
    code, out, err = cli("--headless", "--frames", "1200", "--autopilot", "--json")
    assert code == 0, err
    straight = json.loads(out)
    assert resumed["state_digest"] == straight["state_digest"]
    assert resumed["steps"] == straight["steps"] == 2400
    assert first["state_digest"] != straight["state_digest"]


def test_bad_load_file_is_refused_with_one_message(tmp_path):
    bad = tmp_path / "junk.sav"
    bad.write_bytes(b"PK\x03\x04 this is some zip file, not a save" * 4)
    code, _out, err = cli("--headless", "--frames", "10", "--load", str(bad))
    assert code == 2
    assert "junk.sav" in err and "not a popecs save" in err and "Traceback" not in err


def test_autopilot_for_3600_frames_scores_jumps_and_reaches_the_hoop():
    game = make_game(autopilot)
    result = run_headless(game, RunOptions(headless=True, frames=3600))
    summary = {**result, **game.summary()}
    assert summary["frames"] == 3600
    assert summary["jumps"] > 0
    assert summary["score"] > 0
    assert summary["hoops"] >= 1


def test_no_display_main_command_plays_and_says_where_the_recording_went(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    proc = subprocess.run([sys.executable, "-m", "games.ballworld", "--frames", "60"], cwd=tmp_path,
                          env=dict(env, PYTHONPATH=str(REPO)), capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert "no display" not in proc.stderr  # --frames given: runs headless as asked, no auto recording
    proc = subprocess.run([sys.executable, "-c", "import sys; from games.ballworld.__main__ import main; "
                           "import popecs.loop.cli as c; sys.exit(main([]))"], cwd=tmp_path,
                          env=dict(env, PYTHONPATH=str(REPO)), capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    gif = tmp_path / "ballworld-headless.gif"
    assert gif.is_file() and gif.stat().st_size > 10_000
    assert str(gif) in proc.stdout
    assert "no display found" in proc.stderr


@pytest.mark.gl
def test_screenshot_shows_player_balls_hoop_and_hud():
    from popecs.loop.runner import follow, hud_update, make_renderer
    from popecs.render.context import RenderContextError, create_headless

    try:
        surface = create_headless(1280, 720)
    except RenderContextError as exc:
        pytest.skip(f"no headless OpenGL: {exc}")
    game = make_game(autopilot)
    w = game.world
    body = w.body(game.player)
    body.position = (88.0, 0.4)
    w.columns.prev_pos[body.row] = body.position
    game.run_steps(120)
    px = w.body(game.player).position.x
    for dx, y in ((3.0, 3.0), (5.0, 6.0)):
        game.prefabs.spawn("ball", (px + dx, y))
    renderer = make_renderer(game, surface)
    follow(game, renderer, jump=True)
    hud_update(game, renderer, 60.0, False)
    renderer.draw(1.0)
    renderer.draw(1.0)
    pixels = surface.read_pixels()
    surface.save_png(Path(os.environ.get("POPECS_ARTIFACTS", "/tmp")) / "ballworld_screenshot.png")
    cam = renderer.camera

    def patch(world_xy, half=14):
        x, y = cam.world_to_screen(world_xy).astype(int)
        return pixels[max(0, y - half): y + half, max(0, x - half): x + half, :3].reshape(-1, 3).astype(int)

    def has(colors, rgb, tol=40):
        return bool((np.abs(colors - np.array(rgb)).max(axis=1) < tol).any())

    sky = np.array(game.config.game["background"]) * 255
    px, py = w.body(game.player).position
    player = patch((px, py))
    assert has(player, (240, 140, 20), 60) or has(player, (40, 70, 150), 50), "the player's skin is not drawn"
    (hoop,) = [e for e, _ in w.query(Hoop)]
    hoop_px = patch(tuple(w.body(hoop).position), 40)
    assert has(hoop_px, (255, 215, 0), 60) and has(hoop_px, (230, 40, 160), 70), "the hoop is not drawn"
    seen = 0
    view = cam.view_rect()
    for e, _ in w.query(Ball):
        bx, by = w.body(e).position
        if view.xmin + 1 < bx < view.xmax - 1 and view.ymin + 1 < by < view.ymax - 1:
            colors = patch((bx, by), 4)
            assert not has(colors, sky, 12), f"ball {e} at {(bx, by)} is not drawn"
            seen += 1
    assert seen >= 1, "no ball in view to check"
    hud = pixels[5:40, 10:300, :3].reshape(-1, 3).astype(int)
    assert (hud.min(axis=1) > 235).sum() > 50, "no HUD text"
    assert renderer.stats.last_draw_calls <= 8


def test_recorded_inputs_replay_headless_to_the_same_digest(tmp_path):
    rec = tmp_path / "run.popin"
    code, out, err = cli("--headless", "--frames", "300", "--autopilot", "--record-input", str(rec), "--json")
    assert code == 0, err
    played = json.loads(out)
    code, out, err = cli("--replay", str(rec), "--json")
    assert code == 0, err
    replayed = json.loads(out)
    assert replayed["state_digest"] == played["state_digest"] and replayed["steps"] == played["steps"]
    code, _, err = cli("--replay", str(rec), "--seed", "9")
    assert code == 2 and "seed" in err


def test_flag_conflicts_and_late_write_failures_are_one_line():
    code, _, err = cli("--replay", "x.popin", "--record-input", "y.popin")
    assert code == 2 and "--replay and --record-input" in err
    code, _, err = cli("--headless", "--frames", "0", "--record", "/tmp/never.gif")
    assert code == 2 and "at least one frame" in err
    # a folder no file can be made in is found out before the run (not after it, as a late write failure)
    code, _, err = cli("--headless", "--frames", "3", "--save", "/proc/popecs-test.sav")
    assert code == 2 and "folder /proc is not writable" in err and "Traceback" not in err
