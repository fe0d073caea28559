"""Per-system timing: how long each system took over the last steps, for code and the HUD overlay."""
from __future__ import annotations

import statistics
from collections import deque


class SystemProfiler:
    """Keeps the last ``window`` timings (ms) of every named system or frame phase."""

    def __init__(self, window: int = 120) -> None:
        self.window = window
        self._samples: dict[str, deque[float]] = {}
        self.enabled = True

    def record(self, name: str, ms: float) -> None:
        """Add one timing for ``name``."""
        if not self.enabled:
            return
        samples = self._samples.get(name)
        if samples is None:
            samples = self._samples[name] = deque(maxlen=self.window)
        samples.append(ms)

    def last(self) -> dict[str, float]:
        """The most recent timing of each system (ms)."""
        return {name: s[-1] for name, s in self._samples.items() if s}

    def medians(self) -> dict[str, float]:
        """The median over the window of each system (ms), in first-seen order."""
        return {name: statistics.median(s) for name, s in self._samples.items() if s}

    def totals(self) -> dict[str, float]:
        """The sum over the window of each system (ms)."""
        return {name: float(sum(s)) for name, s in self._samples.items()}

    def reset(self) -> None:
        """Forget every timing."""
        self._samples.clear()
