"""popecs.accel.compile_notice: a still-running first step says it is compiling; a quick one says nothing."""
from __future__ import annotations

import threading

from popecs.accel import COMPILE_NOTICE, compile_notice


def test_a_block_still_running_after_the_delay_is_announced_once():
    said: list[str] = []
    heard = threading.Event()

    def say(message: str) -> None:
        said.append(message)
        heard.set()

    with compile_notice(say, delay=0.0):
        assert heard.wait(timeout=60), "the notice never came"  # hang guard, not a speed limit
    assert said == [COMPILE_NOTICE]
    assert "first run only" in COMPILE_NOTICE


def test_a_block_that_ends_before_the_delay_says_nothing():
    said: list[str] = []
    with compile_notice(said.append, delay=3600.0):
        pass
    assert said == []


def test_the_timer_is_cancelled_when_the_block_raises():
    said: list[str] = []
    try:
        with compile_notice(said.append, delay=3600.0):
            raise RuntimeError("boom")
    except RuntimeError:
        pass
    assert said == []
    assert not any(isinstance(t, threading.Timer) and t.is_alive() for t in threading.enumerate())
