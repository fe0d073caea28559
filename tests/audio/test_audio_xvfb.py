"""Sound in a real window (Xvfb): live playback through a device, the M key mutes, no device is one notice.

The game runs through its own command line in a process of its own, keys
from xdotool paced by the game's steps (tests/key_script.py). The live
output is miniaudio's null device (this machine has no sound card), so the
real playback thread pulls the real mix; the step-aligned track written
meanwhile (--record-audio) shows what was heard: the first hop, then
silence from the step the M key muted the game.
"""
import logging
import math
import wave

import numpy as np
import pytest

from tests.key_script import StepKeyScript, focus_window

pytestmark = [pytest.mark.xvfb, pytest.mark.fresh_process]

DT = 1.0 / 120.0


def read_wav(path):
    with wave.open(str(path), "rb") as w:
        return np.frombuffer(w.readframes(w.getnframes()), dtype="<i2")


def test_sound_plays_live_and_the_m_key_mutes_it(xvfb_display, tmp_path, monkeypatch, capsys):
    import games.ballworld.__main__ as ballworld_main
    import popecs.loop.runner as runner
    from popecs.audio.player import SoundPlayer

    track = tmp_path / "window.wav"
    real_run_window, real_open = runner.run_window, SoundPlayer.open_device
    seen: dict = {}
    def open_null(self, **kwargs):
        seen["live"] = real_open(self, backends=["null"])
        return seen["live"]

    monkeypatch.setattr(SoundPlayer, "open_device", open_null)

    def run_window_with_keys(game, surface, options, keyboard, commands=None):
        def muted():
            if game.sound.muted and "mute_step" not in seen:
                seen["mute_step"] = game.world.step_count
            return game.sound.muted

        def script(keys):
            keys.down("Up")
            yield keys.seen("hop", 30)
            keys.up("Up")
            yield keys.released("hop")
            yield keys.steps(30)
            keys.down("m")
            yield muted
            keys.up("m")
            yield keys.steps(5)
            keys.down("Up")
            yield keys.seen("hop", 60)
            keys.up("Up")
            yield keys.released("hop")
            yield keys.steps(30)

        keys = StepKeyScript(game.input.source.source if hasattr(game.input.source, "source") else game.input.source,
                             script, on_done=surface.close)
        game.input.source = keys
        seen["keys"], seen["game"] = keys, game
        options.frames = 100_000  # a hang guard only: the key script closes the window
        focus_window(game.config.game["title"])
        try:
            return real_run_window(game, surface, options, keyboard, commands)
        finally:
            keys.release_all()

    monkeypatch.setattr(runner, "run_window", run_window_with_keys)
    code = ballworld_main.main(["--size", "640x360", "--json", "--record-audio", str(track)])
    out = capsys.readouterr()
    assert code == 0, out.err
    keys, game = seen["keys"], seen["game"]
    assert keys.stalled is None, keys.stalled
    assert game.events.totals["hop"] == 2 and game.sound.plays >= 2
    live = seen["live"]
    assert live.backend == "Null" and not live.playing  # closed at the end of the run
    assert live.mixer.position > 0  # the null device's thread pulled the live mix
    samples = read_wav(track)
    cut = math.floor(seen["mute_step"] * DT * 44100 + 0.5)
    assert np.abs(samples[:cut]).max() > 1000  # the first hop was heard
    assert not samples[cut:].any()             # muted from then on: the second hop is silent


def test_a_window_without_an_audio_device_plays_silently_after_one_notice(xvfb_display, caplog, capsys):
    import games.ballworld.__main__ as ballworld_main
    from popecs.audio.device import open_device

    try:
        open_device().close()
    except OSError:
        pass
    else:
        pytest.skip("this machine has an audio device")
    with caplog.at_level(logging.WARNING, logger="popecs.audio"):
        code = ballworld_main.main(["--size", "320x180", "--frames", "30", "--json"])
    assert code == 0, capsys.readouterr().err
    notices = [r.getMessage() for r in caplog.records if "no audio device" in r.getMessage()]
    assert len(notices) == 1 and notices[0].endswith("playing without sound"), notices
