"""The recorded soundtrack: a known event at a known step puts the known sound's samples at the right offset.

Also: the same run always sounds the same, mute records silence, and the
simulation (its state digest) is the same with and without sound.
"""
import math
import wave
from pathlib import Path

import numpy as np
import pytest

from games.ballworld import CONFIG as BALLWORLD
from popecs.audio import RATE, Sound, decode, sound_plugin, voice
from popecs.audio.synth import to_pcm16
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.ecs.persist import state_digest
from popecs.ecs.system import System
from popecs.ecs.world import World
from popecs.events import emit, queue_of
from popecs.input import ScriptedInput
from popecs.loop.game import Game

CONTENT = Path(__file__).resolve().parents[2] / "content" / "sounds"
STEP = 1.0 / 120.0


def read_wav(path) -> np.ndarray:
    with wave.open(str(path), "rb") as w:
        assert (w.getnchannels(), w.getsampwidth(), w.getframerate()) == (1, 2, RATE)
        return np.frombuffer(w.readframes(w.getnframes()), dtype="<i2")


class EmitAt(System):
    """Raises ``name`` in each of ``steps`` (a stand-in for a rule)."""

    def __init__(self, world, name, steps):
        super().__init__(world)
        self.event, self.steps = name, set(steps)
        self.name = f"EmitAt {name} {sorted(self.steps)}"

    def process(self, dt):
        if self.world.step_count in self.steps:
            emit(self.world, self.event)


def beeping_game(steps, sounds, *, muted=False, volume=1.0):
    game = Game(World(seed=1), step=STEP)
    game.add_system(EmitAt(game.world, "beep", steps))
    player = sound_plugin(game, sounds, volume=volume, muted=muted)
    return game, player


def offset(step, start=0):
    return math.floor((step - start) * STEP * RATE + 0.5)


def test_an_event_at_a_known_step_is_the_sound_at_its_offset_at_its_gain(tmp_path):
    hop = decode(CONTENT / "hop.wav")
    game, player = beeping_game([30], {"beep": Sound(hop, gain=0.5)}, volume=0.8)
    game.run_steps(10)  # the track starts at step 10, not at 0
    player.record(tmp_path / "beep.wav")
    game.run_steps(90)
    player.close()
    track = read_wav(tmp_path / "beep.wav")
    assert len(track) == offset(100, 10)
    at = offset(30, 10)  # 20 steps in: sample 7350
    assert at == 7350
    assert np.all(track[:at] == 0)
    expected = to_pcm16(voice(hop, 0.5) * np.float32(0.8))
    assert np.array_equal(track[at:at + len(hop)], expected)
    assert np.all(track[at + len(hop):] == 0)
    assert np.abs(track).max() == np.abs(expected).max() > 0.3 * 32767 * 0.5 * 0.8


def test_overlapping_sounds_add_and_one_step_plays_a_name_once(tmp_path):
    samples = np.full(4000, 0.1, np.float32)
    game, player = beeping_game([5, 10], {"beep": Sound(samples)})
    game.add_system(EmitAt(game.world, "beep", [10]), priority=-5)  # a second batch of the same name, same step
    player.record(tmp_path / "t.wav")
    game.run_steps(60)
    player.close()
    track = read_wav(tmp_path / "t.wav").astype(np.int32)
    one = int(to_pcm16(np.float32([0.1]))[0])
    a, b = offset(5), offset(10)
    assert np.all(track[a:b] == one)
    assert np.all(np.abs(track[b:a + 4000] - 2 * one) <= 1)  # two voices, not three
    assert np.all(track[a + 4000:b + 4000] == one) and np.all(track[b + 4000:] == 0)
    assert player.plays == 2


def test_pitch_variation_is_within_its_range_and_the_same_every_run(tmp_path):
    hop = decode(CONTENT / "hop.wav")
    sounds = {"beep": Sound(hop, gain=1.0, pitch=1.5, variation=0.2)}
    tracks, rates = [], []
    for k in range(2):
        game, player = beeping_game([3, 40, 80], sounds)
        played = []
        queue_of(game.world).subscribe(lambda batches, p=player, out=played: out.extend(p.played))  # after the player
        player.record(tmp_path / f"v{k}.wav")
        game.run_steps(120)
        player.close()
        tracks.append((tmp_path / f"v{k}.wav").read_bytes())
        rates.append([r for _, _, r in played])
    assert tracks[0] == tracks[1] and rates[0] == rates[1]
    assert len(set(rates[0])) == 3 and all(1.5 * 0.8 <= r < 1.5 * 1.2 for r in rates[0])
    track = read_wav(tmp_path / "v0.wav")
    first = track[offset(3):offset(40)]
    length = math.floor((len(hop) - 1) / rates[0][0]) + 1  # the voice is 1/rate as long
    assert np.any(first[length - 40:length] != 0) and np.all(first[length:] == 0)


def test_mute_records_silence_of_the_same_length(tmp_path):
    game, player = beeping_game([5], {"beep": Sound(np.full(500, 0.5, np.float32))}, muted=True)
    player.record(tmp_path / "m.wav")
    game.run_steps(30)
    player.close()
    track = read_wav(tmp_path / "m.wav")
    assert len(track) == offset(30) and not track.any()
    assert player.plays == 1  # it played, silently


def ballworld(cfg=None, hops=(), seed=None):
    cfg = cfg or load_config(BALLWORLD)
    script = ScriptedInput.steps([(s, "hop", 3) for s in hops])
    return ConfiguredGame(cfg, seed=seed, input_source=script)


def test_a_ballworld_hop_at_a_known_step_plays_the_hop_effect_there(tmp_path):
    game = ballworld(hops=[50])
    player = game.sound
    assert player is not None and player.sounds["hop"].variation > 0
    player.record(tmp_path / "bw.wav")
    game.run_steps(120)
    player.close()
    track = read_wav(tmp_path / "bw.wav")
    assert game.events.totals["hop"] == 1 and game.events.totals["jump"] == 1
    samples, _ = player.voice_for("hop", 50)
    at = offset(50)
    assert np.all(track[:at] == 0)
    expected = to_pcm16(samples * np.float32(player.volume))
    assert np.array_equal(track[at:at + len(samples)], expected)


PILOTS = {"ballworld": lambda world, step: {"right"} | ({"hop"} if step % 90 < 20 else set()),
          "arena": lambda world, step: {"up"} | ({"left"} if step % 200 < 40 else set())}


def digest_after(cfg, steps, record=None):
    game = ConfiguredGame(cfg, input_source=ScriptedInput.autopilot(PILOTS[cfg.game["name"]]))
    if record is not None:
        game.sound.record(record)
    game.run_steps(steps)
    if record is not None:
        game.sound.close()
    return state_digest(game.world), game


@pytest.mark.parametrize("config, steps", [("ballworld", 900), ("arena", 2400)])
def test_the_simulation_is_the_same_with_and_without_sound(tmp_path, config, steps):
    path = Path(BALLWORLD).parent.parent / config / "world.toml"
    with_sound = load_config(path)
    without = load_config(path)
    without.sounds, without.events = {}, {}
    a, game = digest_after(with_sound, steps, record=tmp_path / "s.wav")
    b, silent = digest_after(without, steps)
    assert silent.sound is None and silent.events is None
    assert a == b
    assert game.sound.plays > 0 and read_wav(tmp_path / "s.wav").any()  # it really made sound meanwhile
