"""The command line: --record-audio writes the run's soundtrack, --mute silences it, a bad name is refused first."""
import json
import wave

import numpy as np

from games.ballworld import CONFIG
from games.ballworld.autopilot import autopilot
from popecs.loop.cli import game_main


def samples(path):
    with wave.open(str(path), "rb") as w:
        return w.getframerate(), np.frombuffer(w.readframes(w.getnframes()), dtype="<i2")


def run(argv, capsys):
    code = game_main(CONFIG, ["--headless", "--quiet", "--seed", "3", *argv], autopilot=autopilot, prog="ballworld")
    return code, capsys.readouterr()


def test_record_audio_writes_the_runs_sound_and_mute_makes_it_silent(tmp_path, capsys):
    code, out = run(["--frames", "240", "--autopilot", "--json", "--record-audio", str(tmp_path / "a.wav")], capsys)
    assert code == 0, out.err
    summary = json.loads(out.out)
    assert summary["audio"] == str(tmp_path / "a.wav") and summary["audio_seconds"] == 4.0  # 240 frames at 60 fps
    rate, loud = samples(tmp_path / "a.wav")
    assert rate == 44100 and len(loud) == 176400 and np.abs(loud).max() > 1000  # the autopilot hops
    code, out = run(["--frames", "240", "--autopilot", "--json", "--mute", "--record-audio", str(tmp_path / "m.wav")],
                    capsys)
    assert code == 0, out.err
    _, muted = samples(tmp_path / "m.wav")
    assert len(muted) == len(loud) and not muted.any()
    assert json.loads(out.out)["state_digest"] == summary["state_digest"]  # sound or not, the same run


def test_a_soundtrack_that_is_not_a_wav_name_is_refused_before_the_run(tmp_path, capsys):
    code, out = run(["--frames", "5", "--record-audio", str(tmp_path / "a.mp3")], capsys)
    assert code == 2
    assert "--record-audio" in out.err and "give a name ending in .wav" in out.err
    code, out = run(["--frames", "5", "--record-audio", str(tmp_path / "nowhere" / "a.wav")], capsys)
    assert code == 2 and "does not exist" in out.err


def test_a_game_without_sounds_records_silence_of_the_run_s_length(tmp_path, capsys):
    text = CONFIG.read_text()
    quiet = tmp_path / "world.toml"
    quiet.write_text(text.split("\n[events]")[0])
    code = game_main(quiet, ["--headless", "--quiet", "--frames", "30", "--record-audio", str(tmp_path / "q.wav")],
                     prog="quiet")
    assert code == 0, capsys.readouterr().err
    _, track = samples(tmp_path / "q.wav")
    assert len(track) == 22050 and not track.any()
