"""What ran the benchmarks: commit, date, CPU, cores, memory, OS, Python, numpy, GL renderer."""
from __future__ import annotations

import os
import platform
import subprocess
import time
from pathlib import Path
from typing import Any

#: the repository the benchmarks belong to (its commit is the one measured)
REPO = Path(__file__).resolve().parent.parent


def _git(repo: Path, *args: str) -> str | None:
    try:
        done = subprocess.run(["git", *args], capture_output=True, text=True, timeout=10, cwd=repo)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def commit(repo: Path = REPO) -> str | None:
    """``git rev-parse --short HEAD`` of ``repo``, with "+dirty" when tracked files differ from it; None outside git."""
    head = _git(repo, "rev-parse", "--short", "HEAD")
    if not head:
        return None
    dirty = _git(repo, "status", "--porcelain", "--untracked-files=no")
    return f"{head}+dirty" if dirty else head


def cpu_model(cpuinfo: str | None = None) -> str:
    """The CPU's model name from /proc/cpuinfo (``cpuinfo`` given: parse that text), else platform's guess."""
    if cpuinfo is None:
        try:
            cpuinfo = Path("/proc/cpuinfo").read_text()
        except OSError:
            cpuinfo = ""
    for line in cpuinfo.splitlines():
        key, _, value = line.partition(":")
        if key.strip() in ("model name", "Model name", "Processor", "cpu model") and value.strip():
            return value.strip()
    return platform.processor() or platform.machine() or "unknown CPU"


def memory_gib(meminfo: str | None = None) -> float | None:
    """Total RAM in GiB from /proc/meminfo (``meminfo`` given: parse that text), None when unknown."""
    if meminfo is None:
        try:
            meminfo = Path("/proc/meminfo").read_text()
        except OSError:
            return None
    for line in meminfo.splitlines():
        if line.startswith("MemTotal:"):
            kib = int(line.split()[1])
            return round(kib / 1024**2, 1)
    return None


def gl_renderer() -> str:
    """The headless GL context's renderer and version, or why there is none."""
    try:
        from popecs.render import create_headless

        target = create_headless(8, 8)
        text = f"{target.ctx.info['GL_RENDERER']} ({target.ctx.info['GL_VERSION']})"
        target.release()
        return text
    except Exception as exc:  # noqa: BLE001 - the description is best effort
        return f"unavailable: {exc}"


def machine() -> dict[str, Any]:
    """Everything the reports say about the run's machine and code, as JSON-ready values."""
    import numpy

    return {
        "commit": commit(),
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "ram_gib": memory_gib(),
        "os": platform.platform(),
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "gl": gl_renderer(),
    }


def machine_lines(info: dict[str, Any]) -> list[str]:
    """The machine as Markdown bullet lines (shared by RESULTS.md and the README's section)."""
    ram = f", {info['ram_gib']:g} GiB RAM" if info.get("ram_gib") else ""
    gl = str(info.get("gl", "")).lower()
    soft = ", software rendering (no GPU)" if any(name in gl for name in ("llvmpipe", "softpipe", "swrast")) else ""
    return [
        f"- CPU: {info.get('cpu')}, {info.get('cores')} cores{ram}",
        f"- GL: {info.get('gl')}{soft}",
        f"- OS: {info.get('os')}",
        f"- Python {info.get('python')}, numpy {info.get('numpy')}",
    ]
