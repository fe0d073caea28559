"""The run-a-game-in-a-real-window harness every Xvfb game test shares.

A window test starts a game through its own command line (so the real glfw
window, keyboard and mouse are used) with the window loop wrapped: before
the loop starts, ``drive(game, surface)`` puts a script between the live
input and the input recorder (a :class:`tests.key_script.StepKeyScript` or a
test's own mouse script) and returns it. The script closes the window
(``surface.close``) when it is done; ``frames`` is only a hang guard.

:func:`play_in_window` runs all that and hands back the ``--json`` summary
and the script; :func:`assert_replays` replays the recorded inputs headless
and checks they end in the very state the window run ended in.
"""
from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from tests.key_script import focus_window

Drive = Callable[[Any, Any], Any]


def script_between(make: Callable[[Any, Any, Callable[[], None]], Any]) -> Drive:
    """A ``drive`` that puts ``make(live_source, game, close_window)`` between the live input and the recorder."""
    def drive(game: Any, surface: Any) -> Any:
        recorder = game.input.source
        recorder.source = make(recorder.source, game, surface.close)
        return recorder.source
    return drive


def play_in_window(monkeypatch: Any, capsys: Any, run: Callable[[], int], drive: Drive, *,
                   title: str | None = None, frames: int = 200_000,
                   after: Callable[[], None] | None = None) -> tuple[dict[str, Any], Any]:
    """Run ``run()`` (a game's ``main([... "--json" ...])``) with ``drive``'s script in its window loop.

    ``title`` is the window to focus (default: the game's configured title).
    ``after`` runs when the loop ends, however it ends (e.g. release a mouse
    button). Asserts the command succeeded and the script did not stall;
    returns (the printed ``--json`` summary, the script).
    """
    import popecs.loop.runner as runner

    real_run_window = runner.run_window
    scripts: list[Any] = []

    def run_window_with_script(game: Any, surface: Any, options: Any, keyboard: Any, commands: Any = None) -> Any:
        options.frames = frames
        focus_window(title or game.config.game["title"])
        script = drive(game, surface)
        scripts.append(script)
        try:
            return real_run_window(game, surface, options, keyboard, commands)
        finally:
            release = getattr(script, "release_all", None)
            if release is not None:
                release()
            if after is not None:
                after()

    monkeypatch.setattr(runner, "run_window", run_window_with_script)
    code = run()
    out = capsys.readouterr().out
    assert code == 0, out
    assert scripts, "the game never opened its window loop"
    script = scripts[0]
    assert script.stalled is None, script.stalled
    return json.loads(out), script


def assert_replays(config: Path | str, recording: Path, game_name: str, summary: dict[str, Any], *,
                   prepare: Callable[[Any], None] | None = None) -> Any:
    """Replay ``recording`` headless for the window run's steps; assert it ends in the same state digest.

    ``prepare(game)`` runs before the replay (e.g. add a plugin the window run
    had). Returns the replayed game for further checks.
    """
    from popecs.config.game import ConfiguredGame
    from popecs.input import ReplaySource

    replayed = ConfiguredGame(config)
    replayed.input.source = ReplaySource.load(recording, game=game_name, dt=replayed.dt, seed=replayed.world.seed)
    if prepare is not None:
        prepare(replayed)
    replayed.run_steps(summary["steps"])
    assert replayed.summary()["state_digest"] == summary["state_digest"], "the replay differs from the window run"
    return replayed
