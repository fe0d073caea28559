"""Sound for the runner: the window plays it live, any run may write it (``--record-audio``), ``--mute``."""
from __future__ import annotations

from pathlib import Path
from typing import Any

from popecs.audio.player import SoundPlayer, sound_plugin


def record_problem(path: str) -> str | None:
    """Why ``--record-audio path`` can't be written (not a .wav name), or None."""
    if Path(path).suffix.lower() != ".wav":
        return f"the soundtrack is written as WAV: give a name ending in .wav (got {Path(path).name!r})"
    return None


def start_sound(game: Any, *, record: str | None = None, mute: bool = False, live: bool = False,
                **device: Any) -> SoundPlayer | None:
    """Make ``game``'s sound heard as a run asks: a track written to ``record``, the device when ``live``.

    A game without ``[sounds]`` still writes a (silent) track when asked
    to. Returns the game's SoundPlayer, or None when there is nothing to do.
    """
    player: SoundPlayer | None = getattr(game, "sound", None)
    if player is None and record:
        player = game.sound = sound_plugin(game, {})
    if player is None:
        return None
    player.muted = mute
    if record:
        player.record(record)
    if live:
        player.open_device(**device)
    return player


def finish_sound(player: SoundPlayer | None, result: dict[str, Any]) -> None:
    """Close the track and the device; say in ``result`` where the track went and how long it lasts."""
    if player is None:
        return
    track = player.track
    path = player.close()
    if path is not None and track is not None:
        result["audio"] = str(path)
        result["audio_seconds"] = round(track.seconds, 6)
