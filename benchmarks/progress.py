"""Progress of a benchmark run on stderr: a tqdm bar over the benchmarks, naming the one running and its N.

Shown only when stderr is a terminal and ``--quiet`` was not given; a run
piped to a file or a CI log gets no bar (its table on stdout is unchanged).
"""
from __future__ import annotations

import sys
from typing import TextIO

from tqdm import tqdm

from popecs.loop.progress import terminal_size


def wants_progress(stream: TextIO, quiet: bool) -> bool:
    """Whether to show progress on ``stream``: it is a terminal and the run is not quiet."""
    isatty = getattr(stream, "isatty", None)
    return not quiet and callable(isatty) and bool(isatty())


class BenchProgress:
    """A bar over the run's benchmarks; calling it with a message (``physics [bulk] n=10000``) shows that message.

    ``enabled=False`` makes every call a no-op, so callers never test for it.
    """

    def __init__(self, total: int, *, enabled: bool, stream: TextIO | None = None) -> None:
        self.enabled = enabled
        stream = stream if stream is not None else sys.stderr
        columns, rows = terminal_size(stream)  # 80x24 where a pseudo-terminal reports 0x0 (tqdm would draw nothing)
        self.bar = tqdm(total=total, unit="benchmark", file=stream, disable=not enabled, ncols=columns, nrows=rows,
                        leave=True,
                        bar_format="|{bar:20}| {n_fmt}/{total_fmt} benchmarks done [{elapsed}] {desc}")

    def start(self, name: str) -> None:
        """A benchmark begins."""
        self.bar.set_description_str(name, refresh=True)

    def __call__(self, message: str) -> None:
        """What the running benchmark is measuring now (variant and N)."""
        self.bar.set_description_str(message, refresh=True)

    def done(self) -> None:
        """The running benchmark finished (or failed)."""
        self.bar.update(1)

    def write(self, text: str) -> None:
        """A line that must not be overwritten by the bar (a failure)."""
        if self.enabled:
            self.bar.write(text, file=self.bar.fp)

    def close(self) -> None:
        """End the bar."""
        self.bar.close()
