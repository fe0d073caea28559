"""Record a session's inputs, replay them headless to the same digest; refuse foreign or damaged files."""
from __future__ import annotations

import json
import random

import pytest

from popecs.ecs.persist import state_digest
from popecs.input import Recorder, ReplayError, ReplaySource, ScriptedInput, replay

from tests.input.conftest import DT, make_rig


def make_pilot(seed=5):
    """A jittery autopilot with its own RNG (a source must never change the world, e.g. draw on world.rng)."""
    rng = random.Random(seed)
    return lambda world, step: pilot(world, step, rng)


def pilot(world, step, rng):
    r = rng.random()
    actions = set()
    if r < 0.4:
        actions.add("right")
    elif r < 0.55:
        actions.add("left")
    if step % 50 < 12:
        actions.add("up")
    return actions


def record_session(tmp_path, steps=400, game="hopper-test", seed=11):
    rig = make_rig(ScriptedInput.autopilot(make_pilot()), seed=seed, record=game)
    digests = []
    for _ in range(steps):
        rig.game.step()
        digests.append(state_digest(rig.world))
    recorder = rig.input.source
    assert isinstance(recorder, Recorder)
    path = recorder.save(tmp_path / "session.popin")
    rig.world.close()
    return path, digests


def test_record_then_replay_gives_identical_digests(tmp_path):
    path, digests = record_session(tmp_path)
    rig = make_rig(None, seed=11)
    source = replay(rig.game, path, game_name="hopper-test")
    assert source.steps == 400 and source.dt == DT and source.seed == 11
    replayed = []
    while not source.finished:
        rig.game.step()
        replayed.append(state_digest(rig.world))
    assert replayed == digests
    rig.world.close()


def test_replay_of_a_different_run_differs(tmp_path):
    _path, digests = record_session(tmp_path)
    rig = make_rig(ScriptedInput.steps([(0, "right", 400)]), seed=11)
    rig.game.run_steps(400)
    assert state_digest(rig.world) != digests[-1]
    rig.world.close()


def test_recording_is_run_length_encoded(tmp_path):
    rig = make_rig(ScriptedInput.steps([(0, "right", 3000), (100, "up", 20)]), record="g")
    rig.game.run_steps(6000)
    text = rig.input.source.dumps()
    header, body = (json.loads(line) for line in text.splitlines())
    assert header["steps"] == 6000 and header["format"] == "popecs-input" and header["game"] == "g"
    assert body["runs"] == [[100, ["right"]], [20, ["right", "up"]], [2880, ["right"]], [3000, []]]
    assert len(text) < 400
    rig.world.close()


def test_replay_outside_the_recording_is_silent(tmp_path):
    path, _ = record_session(tmp_path, steps=20)
    source = ReplaySource.load(path, game="hopper-test")
    from types import SimpleNamespace
    assert source.sample(SimpleNamespace(step_count=25)).actions == frozenset()
    assert source.finished


@pytest.fixture
def recording(tmp_path):
    path, _ = record_session(tmp_path, steps=60)
    return path


def test_wrong_game_version_step_or_seed_is_refused(recording):
    with pytest.raises(ReplayError, match=r"session.popin: this is a recording of game 'hopper-test', not 'ballworld'"):
        ReplaySource.load(recording, game="ballworld")
    with pytest.raises(ReplayError, match=r"version '1'; this is version '2'"):
        ReplaySource.load(recording, game="hopper-test", game_version="2")
    with pytest.raises(ReplayError, match=r"recorded with step .* but this game steps 0.01 s"):
        ReplaySource.load(recording, game="hopper-test", dt=0.01)
    with pytest.raises(ReplayError, match="recorded with seed 11, but the world has seed 12"):
        ReplaySource.load(recording, game="hopper-test", seed=12)
    rig = make_rig(None, seed=12)
    with pytest.raises(ReplayError, match="seed"):
        replay(rig.game, recording, game_name="hopper-test")
    rig.world.close()


def edit(path, fn):
    header, body = path.read_text().splitlines()
    header, body = fn(header, body)
    path.write_text(header + "\n" + body + "\n")


@pytest.mark.parametrize("damage, message", [
    (lambda h, b: (h, b.replace("right", "rigth", 1)), "checksum mismatch"),
    (lambda h, b: (h[:-5], b), "header line is not JSON"),
    (lambda h, b: (h.replace('"popecs-input"', '"popecs-save"'), b), "not a popecs input recording"),
    (lambda h, b: (h.replace('"version":1', '"version":9'), b), "format version 9; this popecs reads version 1"),
    (lambda h, b: (h.replace('"steps":60', '"steps":61'), b), "the runs hold 60 steps, the header says 61"),
    (lambda h, b: (h.replace('"seed":11', '"seed":"x"'), b), "corrupt header: 'seed'"),
])
def test_corrupt_recordings_are_refused(recording, damage, message):
    edit(recording, damage)
    with pytest.raises(ReplayError, match=message) as info:
        ReplaySource.load(recording, game="hopper-test")
    assert str(recording) in str(info.value)


def test_garbage_truncated_and_missing_files(tmp_path, recording):
    text = recording.read_text()
    recording.write_text(text.splitlines()[0] + "\n")
    with pytest.raises(ReplayError, match="expected 2 lines"):
        ReplaySource.load(recording, game="hopper-test")
    junk = tmp_path / "junk.popin"
    junk.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe")
    with pytest.raises(ReplayError, match=r"junk\.popin: not an input recording"):
        ReplaySource.load(junk, game="hopper-test")
    with pytest.raises(ReplayError, match=r"nothere\.popin: cannot read the input recording"):
        ReplaySource.load(tmp_path / "nothere.popin", game="hopper-test")


def test_recorder_refuses_skipped_steps():
    rig = make_rig(None, record="g")
    rig.game.run_steps(3)
    rig.world.step_count += 5
    with pytest.raises(ReplayError, match="expected step 3, got step 8"):
        rig.game.step()
    rig.world.close()


from hypothesis import given, settings, strategies as st  # noqa: E402

from popecs.input import InputSample  # noqa: E402

_samples = st.builds(
    InputSample.of,
    st.sets(st.sampled_from(["left", "right", "up", "hop", "fire"]), max_size=3),
    st.dictionaries(st.sampled_from(["move_x", "move_y"]),
                    st.floats(-1, 1, allow_nan=False).filter(lambda v: v != 0), max_size=2))


@settings(max_examples=60, deadline=None)
@given(st.lists(_samples, max_size=40), st.integers(0, 1000))
def test_any_sample_sequence_round_trips(samples, start):
    from types import SimpleNamespace

    class Feed:
        def __init__(self):
            self.i = 0

        def sample(self, world):
            s = samples[self.i]
            self.i += 1
            return s

    rec = Recorder(Feed(), game="g", dt=0.01, seed=1)
    for k in range(len(samples)):
        rec.sample(SimpleNamespace(step_count=start + k))
    back = ReplaySource.loads(rec.dumps(), game="g")
    assert [back.sample(SimpleNamespace(step_count=start + k)) for k in range(len(samples))] == samples
