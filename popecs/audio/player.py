"""The sound plugin: each step's events become voices, mixed to the audio device and to a recorded track.

:func:`sound_plugin` subscribes a :class:`SoundPlayer` to the world's
event queue. At the end of every step it looks up each event's
:class:`Sound`, and plays it once per step however many events of that
name the step had (ten thousand bumps are one bump, not a roar), unless
its ``cooldown`` has not passed. Pitch variation draws from the player's
own numbers (a hash of the sound seed, the world's seed, the step and the
event's name), never from the world's RNG: sound can't change the
simulation, and the same run always sounds the same.
"""
from __future__ import annotations

import math
import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from popecs.audio.mixer import MixSettings, SoundTrack, voice
from popecs.audio.synth import RATE, noise
from popecs.events import EventBatch, events_plugin


@dataclass(frozen=True)
class Sound:
    """What plays for one event: its samples (mono float32 at RATE) and how (gain, pitch, variation, cooldown)."""

    samples: np.ndarray
    gain: float = 1.0
    pitch: float = 1.0      # playback rate: 2 is an octave up and half as long
    variation: float = 0.0  # each play's rate is pitch * (1 + variation * u), u uniform in [-1, 1)
    cooldown: float = 0.0   # seconds after a play during which this event plays nothing more

    def __post_init__(self) -> None:
        samples = np.asarray(self.samples, dtype=np.float32)
        if samples.ndim != 1 or not len(samples):
            raise ValueError(f"Sound.samples must be a non-empty 1-D array of mono samples, got shape {samples.shape}")
        object.__setattr__(self, "samples", samples)
        for name, ok, expected in (("gain", 0 <= self.gain < math.inf, "a finite number >= 0"),
                                   ("pitch", 0 < self.pitch < math.inf, "a finite number > 0"),
                                   ("variation", 0 <= self.variation < 1, "a number in [0, 1)"),
                                   ("cooldown", 0 <= self.cooldown < math.inf, "a finite number >= 0")):
            if not ok:
                raise ValueError(f"Sound.{name} must be {expected}, got {getattr(self, name)!r}")


class Output(Protocol):
    """Where voices go: the live device or a recorded track."""

    def play(self, samples: np.ndarray, step: int) -> None: ...


def rate_factor(seed: int, world_seed: int, step: int, name: str) -> float:
    """The uniform number in [-1, 1) that sets the pitch variation of event ``name`` at ``step``."""
    key = (int(seed) * 1_000_003 + int(world_seed)) * 1_000_033 + int(step)
    key = (key * 65_599 + zlib.crc32(name.encode())) % 2 ** 64
    return float(noise(1, key)[0])


class SoundPlayer:
    """Turns each step's events into voices for its outputs; ``muted`` and ``volume`` apply to every output."""

    def __init__(self, world: Any, sounds: Mapping[str, Sound], *, step: float, volume: float = 1.0, seed: int = 0,
                 voices: int = 16, muted: bool = False) -> None:
        self.world = world
        self.sounds = dict(sounds)
        self.step = float(step)
        self.seed = int(seed)
        self.voices = int(voices)
        self.settings = MixSettings(volume=float(volume), muted=bool(muted))
        self.outputs: list[Any] = []
        self.track: SoundTrack | None = None
        self.live: Any = None
        self.played: list[tuple[int, str, float]] = []  # (step, event, rate) of the last step's plays
        self.plays = 0
        self._last: dict[str, int] = {}

    # -- settings ---------------------------------------------------------------
    @property
    def muted(self) -> bool:
        """Whether every output is silent (the mute action, --mute)."""
        return self.settings.muted

    @muted.setter
    def muted(self, value: bool) -> None:
        self.settings.muted = bool(value)

    def toggle_mute(self) -> bool:
        """Mute or unmute; returns whether it is muted now."""
        self.muted = not self.muted
        return self.muted

    def toggle_mute_quietly(self) -> None:
        """:meth:`toggle_mute` as a key's handler (returns nothing)."""
        self.toggle_mute()

    @property
    def volume(self) -> float:
        """The master volume, 0 to 1."""
        return self.settings.volume

    @volume.setter
    def volume(self, value: float) -> None:
        if not (math.isfinite(value) and 0.0 <= value <= 1.0):
            raise ValueError(f"the master volume must be a number in [0, 1], got {value!r}")
        self.settings.volume = float(value)

    # -- outputs ------------------------------------------------------------------
    def record(self, path: str | Path) -> SoundTrack:
        """Write the mix from now on to the WAV file ``path`` (closed by :meth:`close`)."""
        self.track = SoundTrack(path, step=self.step, start_step=int(self.world.step_count), settings=self.settings,
                                voices=self.voices)
        self.outputs.append(self.track)
        return self.track

    def open_device(self, **kwargs: Any) -> Any:
        """Play on the audio device from now on (silence and one notice without one); returns the LiveOutput."""
        from popecs.audio.device import LiveOutput

        self.live = LiveOutput(self.settings, voices=self.voices, **kwargs)
        if self.live.playing:
            self.outputs.append(self.live)
        return self.live

    def close(self) -> Path | None:
        """Finish the recorded track (at the current step) and release the device; returns the track's path."""
        path = None
        if self.track is not None:
            path = self.track.close(int(self.world.step_count))
            self.outputs.remove(self.track)
            self.track = None
        if self.live is not None:
            if self.live in self.outputs:
                self.outputs.remove(self.live)
            self.live.close()
            self.live = None
        return path

    # -- the step -----------------------------------------------------------------
    def voice_for(self, name: str, step: int) -> tuple[np.ndarray, float] | None:
        """The voice event ``name`` plays at ``step`` and its rate (None: no sound for it)."""
        sound = self.sounds.get(name)
        if sound is None:
            return None
        rate = sound.pitch
        if sound.variation:
            rate *= 1.0 + sound.variation * rate_factor(self.seed, self.world.seed, step, name)
        return voice(sound.samples, sound.gain, rate), rate

    def on_events(self, batches: list[EventBatch]) -> None:
        """Play this step's events (the event queue's subscriber, called at the end of every step).

        The recorded track is written up to the end of the step, so muting
        between steps silences the track from the next step on, exactly.
        """
        self.played = []
        done: set[str] = set()
        for batch in batches:  # bounded by the step's batches (one per event name and emitter)
            name = batch.name
            if name in done or name not in self.sounds:
                continue
            done.add(name)
            last = self._last.get(name)
            wait = self.sounds[name].cooldown
            if last is not None and wait > 0 and (batch.step - last) * self.step < wait - 1e-9:
                continue
            found = self.voice_for(name, batch.step)
            assert found is not None
            samples, rate = found
            self._last[name] = batch.step
            self.played.append((batch.step, name, rate))
            self.plays += 1
            for out in self.outputs:  # bounded by the outputs (a device and a track)
                out.play(samples, batch.step)
        if self.track is not None:
            self.track.flush(int(self.world.step_count) + 1)


def sound_plugin(game: Any, sounds: Mapping[str, Sound], *, volume: float = 1.0, seed: int = 0, voices: int = 16,
                 muted: bool = False) -> SoundPlayer:
    """Give ``game`` sound: an event queue (if it has none) and a SoundPlayer listening to it; returns the player.

    Call ``player.record(path)`` and / or ``player.open_device()`` for it to
    be heard; ``player.close()`` at the end.
    """
    queue = events_plugin(game)
    player = SoundPlayer(game.world, sounds, step=game.dt, volume=volume, seed=seed, voices=voices, muted=muted)
    queue.subscribe(player.on_events)
    return player


def sounds_from_config(table: Mapping[str, Any], file: str = "") -> dict[str, Sound]:
    """The :class:`Sound` of each checked ``[sounds]`` entry (``table["play"]``), decoded (else ConfigError)."""
    from popecs.audio.sounds import SoundFileError, decode
    from popecs.config.errors import ConfigError

    out = {}
    for name, entry in table.get("play", {}).items():
        try:
            samples = decode(entry["sound"], RATE)
        except SoundFileError as exc:
            raise ConfigError(file, f"sounds.{name}.sound", str(exc)) from None
        out[name] = Sound(samples, gain=entry["gain"], pitch=entry["pitch"], variation=entry["variation"],
                          cooldown=entry["cooldown"])
    return out


def game_sound(game: Any) -> tuple[Any, SoundPlayer | None]:
    """A configured game's events and sound, as its ``[events]`` and ``[sounds]`` say: (queue, player).

    Both None when the configuration has neither (the game pays nothing).
    The events come with an :class:`~popecs.events.detect.EventDetector`
    for popecs' own events and the configured contact pairs.
    """
    from popecs.ecs.components import Player, tag
    from popecs.events.detect import EventDetector

    cfg = game.config
    events = cfg.events or {}
    if not (cfg.sounds or events.get("custom") or events.get("contacts")):
        return None, None
    queue = events_plugin(game)

    def kind(name: str) -> type:
        return Player if name == "Player" else tag(name)

    contacts = {name: [(kind(a), kind(b)) for a, b in pairs] for name, pairs in events.get("contacts", {}).items()}
    game.add_system(EventDetector(game.world, contacts=contacts, collisions=game.collisions))
    player = None
    if cfg.sounds:
        s = cfg.sounds
        player = sound_plugin(game, sounds_from_config(s, cfg.file), volume=s["volume"], seed=s["seed"],
                              voices=s["voices"])
    return queue, player
