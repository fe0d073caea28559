"""No audio device means silence and one notice, never an error; a device (miniaudio's null one) pulls the mix."""
import logging

import numpy as np
import pytest

import popecs.audio.device as device
from popecs.audio import LiveOutput, MixSettings, open_device


@pytest.fixture(autouse=True)
def fresh_notice():
    device.reset_notice()
    yield
    device.reset_notice()


def no_device():
    raise OSError("miniaudio: failed to init device -401")


def test_without_a_device_sound_is_silent_and_said_once(caplog):
    said = []
    outs = [LiveOutput(device_factory=no_device, notice=said.append) for _ in range(3)]
    assert said == ["no audio device (miniaudio: failed to init device -401): playing without sound"]
    for out in outs:
        assert not out.playing and out.backend == ""
        out.play(np.ones(100, np.float32))  # nothing happens, nothing fails
        out.close()
    device.reset_notice()
    with caplog.at_level(logging.WARNING, logger="popecs.audio"):
        LiveOutput(device_factory=no_device)
        LiveOutput(device_factory=no_device)
    assert [r.getMessage() for r in caplog.records].count(
        "no audio device (miniaudio: failed to init device -401): playing without sound") == 1


def test_a_failing_miniaudio_device_is_an_os_error_not_a_crash(monkeypatch):
    import miniaudio

    def refuse(*args, **kwargs):
        raise miniaudio.MiniaudioError("failed to init device", -401)

    monkeypatch.setattr(miniaudio, "PlaybackDevice", refuse)
    with pytest.raises(OSError, match="failed to init device"):
        open_device()
    said = []
    out = LiveOutput(notice=said.append)
    assert not out.playing and len(said) == 1
    with pytest.raises(OSError, match="unknown audio backend 'nope'"):
        open_device(["nope"])


def test_this_machines_default_device_opens_or_is_an_os_error():
    try:
        dev = open_device()
    except OSError as exc:
        assert "miniaudio" in str(exc)
    else:
        assert dev.backend.lower() != "null"  # the silent backend is never picked unasked
        dev.close()


def test_the_null_device_pulls_the_mix_from_its_thread():
    settings = MixSettings()
    out = LiveOutput(settings, backends=["null"], notice=pytest.fail)
    try:
        assert out.playing and out.backend == "Null"
        out.play(np.full(2000, 0.25, np.float32))
        for _ in range(500):  # a bounded wait for the device thread (it pulls about every 30 ms)
            if out.mixer.position > 4000:
                break
            import time
            time.sleep(0.01)
        assert out.mixer.position > 4000 and out.mixer.sounding == 0  # the voice was played through
    finally:
        out.close()
    assert not out.playing
