"""Bounding a model reader's work by counting, not by the clock: the fuzz tests of MD2 and MD3 share it.

:func:`measured_load` loads one input while it counts the lines of the reader's own package that run
(``sys.settrace``, only frames whose code lies in that package) and the peak of memory allocated above
the start (``tracemalloc``). :func:`checked_load` also asserts both stayed within a
:class:`WorkBound`: a constant plus a multiple of the input's size. A busy machine cannot fail it.
"""
from __future__ import annotations

import sys
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any


@dataclass
class Work:
    """What one load cost: lines of the reader's package executed and the peak bytes allocated above the start."""

    lines: int = 0
    peak_bytes: int = 0


@dataclass(frozen=True)
class WorkBound:
    """At most ``lines_base + lines_per_byte * size`` lines and ``memory_base + memory_per_byte * size`` bytes."""

    lines_base: int
    lines_per_byte: float
    memory_base: int
    memory_per_byte: float

    def allows(self, work: Work, size: int) -> bool:
        """Whether ``work`` is no more than a load of a ``size``-byte input may do."""
        return (work.lines <= self.lines_base + self.lines_per_byte * size
                and work.peak_bytes <= self.memory_base + self.memory_per_byte * size)


def measured_load(load: Callable[[bytes], Any], error: type[Exception], package: ModuleType,
                  data: bytes) -> tuple[str, Work]:
    """('ok' or 'error', the work done) for ``load(data)``; any exception but ``error`` propagates."""
    code = str(Path(package.__file__ or "").resolve().parent)
    work = Work()

    def count_lines(frame: Any, event: str, arg: Any) -> Any:
        if event == "line":
            work.lines += 1
        return count_lines

    def only_the_reader(frame: Any, event: str, arg: Any) -> Any:  # its own frames, not numpy's or the test's
        return count_lines if frame.f_code.co_filename.startswith(code) else None

    started = tracemalloc.is_tracing()
    if not started:
        tracemalloc.start()
    tracemalloc.reset_peak()
    base = tracemalloc.get_traced_memory()[0]
    previous = sys.gettrace()
    sys.settrace(only_the_reader)
    try:
        load(data)
        outcome = "ok"
    except error as exc:
        assert str(exc)
        outcome = "error"
    finally:
        sys.settrace(previous)
        work.peak_bytes = tracemalloc.get_traced_memory()[1] - base
        if not started:
            tracemalloc.stop()
    return outcome, work


def checked_load(load: Callable[[bytes], Any], error: type[Exception], package: ModuleType, bound: WorkBound,
                 data: bytes) -> str:
    """'ok' or 'error', after asserting the load's work stayed within ``bound`` for the input's size."""
    outcome, work = measured_load(load, error, package, data)
    size = len(data)
    assert bound.allows(work, size), (
        f"a {size}-byte input ran {work.lines} lines of {package.__name__} and allocated {work.peak_bytes} bytes "
        f"at the peak; allowed {bound.lines_base + bound.lines_per_byte * size:.0f} lines and "
        f"{bound.memory_base + bound.memory_per_byte * size:.0f} bytes")
    return outcome
