"""Compiled kernels for the per-step loops that whole-column numpy cannot make cheap.

Most of popecs is whole-column numpy: one call does the work of a loop over
every body. Two kinds of work do not fit that shape. At small N (a thousand
bodies) a step is a hundred numpy calls of a few microseconds each, so the
fixed cost per call, not the arithmetic, sets the speed. And some steps are
sequential by nature: a relaxation pass that pushes a ball, then its
neighbour using the ball's new position, cannot be written as one
vectorised expression without changing what it computes.

For those, popecs compiles a plain Python loop with `numba
<https://numba.pydata.org>`_ (LLVM, the accelerator the scientific Python
world keeps). :func:`kernel` is the one decorator the project uses:

- ``cache=True``: the machine code is written beside the module (or, where
  that folder is read-only, numba's per-user cache) and loaded on the next
  start, so only the first run on a machine pays the compile;
- ``nogil=True``: a kernel releases the GIL, so a thread pool or a Ray
  worker can step other worlds meanwhile;
- no ``fastmath`` and no ``parallel``: IEEE arithmetic in the loop's own
  order, so a step's result depends only on its input (digests, saves and
  replays stay exact on every machine).

A kernel is an ordinary Python function underneath: with the environment
variable ``NUMBA_DISABLE_JIT=1`` it runs as written (slowly), which is how
to step through one in a debugger. Kernels take and return numpy arrays and
scalars only; the systems that call them keep the readable column-level
logic (which rows, which bodies) in Python.
"""
from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any, TypeVar, cast

import numba

__all__ = ["COMPILE_NOTICE", "compile_notice", "kernel"]

#: what :func:`compile_notice` says when a block is still running after its delay
COMPILE_NOTICE = ("compiling popecs's kernels for this machine (first run only: the machine code is cached "
                  "for the next start) ...")

F = TypeVar("F", bound=Callable[..., Any])


def kernel(fn: F) -> F:
    """Compile ``fn`` (a loop over numpy arrays) with numba, cached on disk; typed as ``fn`` itself for mypy."""
    return cast(F, numba.njit(cache=True, nogil=True)(fn))


@contextmanager
def compile_notice(say: Callable[[str], None], *, delay: float = 2.0) -> Iterator[None]:
    """Run the block; if it is still running after ``delay`` seconds, call ``say(COMPILE_NOTICE)`` once.

    Wrap a game's first step in it: on a machine whose kernel cache is cold
    the first step compiles every kernel it meets (seconds), and a player
    staring at a still window or a silent terminal should be told why. On a
    warm cache the step ends long before the delay and nothing is said.
    """
    done = threading.Event()

    def notice() -> None:
        if not done.is_set():
            say(COMPILE_NOTICE)

    timer = threading.Timer(delay, notice)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        done.set()
        timer.cancel()
        timer.join()  # cancelled: the thread wakes and ends at once
