"""Record a session's per-step inputs to a file, and replay them headless to reproduce the run exactly.

A recording is two lines of JSON (UTF-8). The first is the header::

    {"format": "popecs-input", "version": 1, "game": "ballworld", "game_version": "1",
     "dt": 0.008333, "seed": 7, "start_step": 0, "steps": 600, "sha256": "..."}

The second holds the samples, run-length encoded (a held key is one run
however long): ``{"runs": [[count, [actions...]], [count, [actions...], {axis: value}], ...]}``.
``sha256`` is the digest of the second line, so a damaged file is refused.
Because the simulation samples input once per fixed step, replaying the
samples in a world made with the same seed and step gives the same
:func:`~popecs.ecs.persist.state_digest`.
"""
from __future__ import annotations

import bisect
import hashlib
import json
import math
from pathlib import Path
from typing import Any
from collections.abc import Iterable

from popecs.input.state import InputSample

FORMAT = "popecs-input"
VERSION = 1


class ReplayError(ValueError):
    """A recording cannot be replayed here: names the file and what did not match or was damaged."""


def _encode_runs(samples: Iterable[InputSample]) -> list[list[Any]]:
    runs: list[list[Any]] = []
    last: InputSample | None = None
    for s in samples:
        if runs and s == last:
            runs[-1][0] += 1
            continue
        run: list[Any] = [1, sorted(s.actions)]
        if s.axes:
            run.append(dict(s.axes))
        runs.append(run)
        last = s
    return runs


class Recorder:
    """An input source that passes another source's samples through and keeps them for a file.

    Put it where the source goes (``input_system.source = Recorder(source, ...)``,
    or :func:`popecs.input.plugin.input_plugin` with ``record=``); call
    :meth:`save` when the session ends. ``game``, ``game_version``, ``dt``
    and ``seed`` go into the header and are checked on replay.
    """

    def __init__(self, source: Any, *, game: str, dt: float, seed: int, game_version: str = "1") -> None:
        self.source = source
        self.game, self.game_version = str(game), str(game_version)
        self.dt, self.seed = float(dt), int(seed)
        self.start_step: int | None = None
        self.samples: list[InputSample] = []

    def sample(self, world: Any) -> InputSample:
        """Ask the wrapped source, keep the answer, return it."""
        step = int(world.step_count)
        if self.start_step is None:
            self.start_step = step
        expected = self.start_step + len(self.samples)
        if step != expected:
            raise ReplayError(f"recording of {self.game!r}: expected step {expected}, got step {step} "
                              "(a recording must see every step; was a save loaded mid-recording?)")
        s = self.source.sample(world) if self.source is not None else InputSample()
        self.samples.append(s)
        return s

    def dumps(self) -> str:
        """The recording as file text (header line + runs line)."""
        body = json.dumps({"runs": _encode_runs(self.samples)}, separators=(",", ":"), sort_keys=True)
        header = {"format": FORMAT, "version": VERSION, "game": self.game, "game_version": self.game_version,
                  "dt": self.dt, "seed": self.seed, "start_step": self.start_step or 0,
                  "steps": len(self.samples), "sha256": hashlib.sha256(body.encode()).hexdigest()}
        return json.dumps(header, separators=(",", ":"), sort_keys=True) + "\n" + body + "\n"

    def save(self, path: str | Path) -> Path:
        """Write the recording to ``path`` and return it."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.dumps(), encoding="utf-8")
        return path


class ReplaySource:
    """Plays a recording back as an input source: step ``start_step + i`` gets sample ``i``.

    Steps before the recording or after its end get no input;
    :attr:`finished` turns true once the last sample was played. Build it
    with :meth:`load` / :meth:`loads`, which refuse a file for another game,
    game version, step or seed, or a damaged one.
    """

    def __init__(self, header: dict[str, Any], samples: list[tuple[int, InputSample]]) -> None:
        self.header = header
        self.game, self.game_version = header["game"], header["game_version"]
        self.dt, self.seed = float(header["dt"]), int(header["seed"])
        self.start_step, self.steps = int(header["start_step"]), int(header["steps"])
        self._ends = [end for end, _ in samples]  # cumulative end index of each run
        self._samples = [s for _, s in samples]
        self.finished = self.steps == 0

    def sample(self, world: Any) -> InputSample:
        """The recorded sample for this step (empty outside the recording)."""
        i = int(world.step_count) - self.start_step
        if i < 0 or i >= self.steps:
            self.finished = self.finished or i >= self.steps
            return InputSample()
        if i == self.steps - 1:
            self.finished = True
        return self._samples[bisect.bisect_right(self._ends, i)]

    @classmethod
    def load(cls, path: str | Path, *, game: str, game_version: str | None = None,
             dt: float | None = None, seed: int | None = None) -> ReplaySource:
        """Read and check a recording file (see :meth:`loads`)."""
        where = str(path)
        try:
            raw = Path(path).read_bytes()
        except OSError as exc:
            raise ReplayError(f"{where}: cannot read the input recording: {exc.strerror}") from None
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise ReplayError(f"{where}: not an input recording (not UTF-8 text)") from None
        return cls.loads(text, game=game, game_version=game_version, dt=dt, seed=seed, where=where)

    @classmethod
    def loads(cls, text: str, *, game: str, game_version: str | None = None, dt: float | None = None,
              seed: int | None = None, where: str = "<recording>") -> ReplaySource:
        """Parse and check recording text; ``game`` (and any of version, dt, seed given) must match."""
        def fail(msg: str) -> ReplayError:
            return ReplayError(f"{where}: {msg}")

        lines = text.split("\n")
        if lines and lines[-1] == "":
            lines.pop()
        try:
            header = json.loads(lines[0]) if lines else None
        except ValueError as exc:
            raise fail(f"not an input recording: the header line is not JSON ({exc})") from None
        if not isinstance(header, dict) or header.get("format") != FORMAT:
            found = header.get("format") if isinstance(header, dict) else type(header).__name__
            raise fail(f"not a popecs input recording (format {found!r}, expected {FORMAT!r})")
        if header.get("version") != VERSION:
            raise fail(f"input recording format version {header.get('version')!r}; this popecs reads version {VERSION}")
        for key, kind in (("game", str), ("game_version", str), ("dt", (int, float)), ("seed", int),
                          ("start_step", int), ("steps", int), ("sha256", str)):
            if not isinstance(header.get(key), kind) or isinstance(header.get(key), bool):
                raise fail(f"corrupt header: {key!r} is {header.get(key)!r}")
        if header["game"] != game:
            raise fail(f"this is a recording of game {header['game']!r}, not {game!r}")
        if game_version is not None and header["game_version"] != str(game_version):
            raise fail(f"this recording is of {game!r} version {header['game_version']!r}; "
                       f"this is version {str(game_version)!r} and may play differently")
        if dt is not None and not math.isclose(header["dt"], dt, rel_tol=0, abs_tol=1e-12):
            raise fail(f"recorded with step {header['dt']!r} s, but this game steps {dt!r} s")
        if seed is not None and header["seed"] != int(seed):
            raise fail(f"recorded with seed {header['seed']}, but the world has seed {seed}")
        if len(lines) != 2:
            raise fail(f"corrupt: expected 2 lines (header and runs), found {len(lines)}")
        if hashlib.sha256(lines[1].encode()).hexdigest() != header["sha256"]:
            raise fail("checksum mismatch: the recording was changed or damaged after it was written")
        try:
            runs = json.loads(lines[1])["runs"]
            samples, end = [], 0
            for run in runs:
                count, actions = int(run[0]), run[1]
                axes = run[2] if len(run) > 2 else None
                if count <= 0 or len(run) > 3 or not all(isinstance(a, str) for a in actions):
                    raise ValueError(f"bad run {run!r}")
                end += count
                samples.append((end, InputSample.of(actions, axes)))
        except (ValueError, KeyError, TypeError, IndexError) as exc:
            raise fail(f"corrupt runs: {exc}") from None
        if end != header["steps"]:
            raise fail(f"corrupt: the runs hold {end} steps, the header says {header['steps']}")
        return cls(header, samples)
