"""Suite-wide test plumbing.

Tests marked ``fresh_process`` run in a child Python process. On Mesa, a
glfw (GLX) window cannot be made in a process that already made an EGL
context (the X server refuses the GLX MakeCurrent and the process exits),
and headless GL tests make EGL contexts all over the suite; so every test
that opens a real window asks for a process of its own.

Nothing here may depend on how busy the machine is: Hypothesis gets no
per-example deadline and no "too slow" health check (both are wall-clock
limits), and the subprocess timeouts are hang guards, generous enough
that only a hung child reaches them.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, settings

CHILD_ENV = "POPECS_FRESH_PROCESS_TEST"
HANG_GUARD_S = 900  # seconds a child process may take before it counts as hung (never reached when it works)

# loaded before any test module is imported, so every @settings(...) inherits it
settings.register_profile("popecs", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("popecs")


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "fresh_process: run this test in a child process of its own")


@pytest.hookimpl(tryfirst=True)
def pytest_pyfunc_call(pyfuncitem: pytest.Function):
    if pyfuncitem.get_closest_marker("fresh_process") is None or os.environ.get(CHILD_ENV) == pyfuncitem.nodeid:
        return None  # run it here
    env = dict(os.environ, **{CHILD_ENV: pyfuncitem.nodeid})
    proc = subprocess.run([sys.executable, "-m", "pytest", "-o", "addopts=", "-q", "-rs", "-p", "no:cacheprovider",
                           pyfuncitem.nodeid],
                          cwd=str(pyfuncitem.config.rootpath), env=env, capture_output=True, text=True,
                          timeout=HANG_GUARD_S)
    out = proc.stdout + proc.stderr
    if proc.returncode == 0 and " passed" in out:
        return True
    if proc.returncode == 0 and " skipped" in out:
        reason = next((line for line in out.splitlines() if line.startswith("SKIPPED")), "skipped in the child")
        pytest.skip(reason)
    pytest.fail(f"in a fresh process the test failed (exit {proc.returncode}):\n{out[-4000:]}", pytrace=False)


@pytest.fixture
def xvfb_display(monkeypatch):
    """A private Xvfb server on a free display (Xvfb picks it: -displayfd); DISPLAY points at it."""
    for tool in ("Xvfb", "xdotool"):
        if shutil.which(tool) is None:
            pytest.skip(f"{tool} is not installed")
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "1280x800x24", "-nolisten", "tcp"],
                            pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(write_fd)
    try:
        with os.fdopen(read_fd) as pipe:
            number = pipe.readline().strip()
        if not number:
            err = proc.stderr.read().decode(errors="replace")[-400:] if proc.poll() is not None else ""
            pytest.skip(f"Xvfb did not start: {err or 'no display number reported'}")
        display = f":{number}"
        monkeypatch.setenv("DISPLAY", display)
        monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
        yield display
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
