"""Sound: a ``[sounds]`` table maps events (hop, score, bump, game_over ...) to sound files, mixed with numpy.

From a configuration::

    [sounds]
    volume = 0.8
    hop = "content:sounds/hop.wav"                       # one of the effects popecs makes
    score = { sound = "coin.ogg", gain = 0.7, variation = 0.05 }

From Python::

    from popecs.audio import Sound, decode, sound_plugin
    player = sound_plugin(game, {"hop": Sound(decode("hop.wav"), gain=0.6)})
    player.record("run.wav")        # the mix, step-aligned, as a WAV file
    player.open_device()            # and / or live (silence and one notice without a device)
    ...
    player.close()

Files are decoded by miniaudio (.wav, .ogg, .flac, .mp3); the mixer and the
pitch variation are numpy; events come from :mod:`popecs.events`.
"""
from popecs.audio.device import LiveOutput, open_device
from popecs.audio.mixer import Mixer, MixSettings, SoundTrack, voice
from popecs.audio.player import Sound, SoundPlayer, sound_plugin, sounds_from_config
from popecs.audio.sounds import SUPPORTED, SoundFileError, decode
from popecs.audio.synth import EFFECTS, RATE, write_effects, write_wav

__all__ = ["EFFECTS", "LiveOutput", "MixSettings", "Mixer", "RATE", "SUPPORTED", "Sound", "SoundFileError",
           "SoundPlayer", "SoundTrack", "decode", "open_device", "sound_plugin", "sounds_from_config", "voice",
           "write_effects", "write_wav"]
