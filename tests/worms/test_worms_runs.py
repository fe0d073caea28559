"""Worms plays itself: the autopilot (an input policy) scores, the same run gives the same digest, the contract."""
import json

from games.worms import CONFIG, CONTROLS, SUMMARY
from games.worms.autopilot import autopilot, keys_for
from popecs.config.game import ConfiguredGame
from popecs.input import ScriptedInput

STEPS = 1800  # 15 s of game time (the 3600-frame run of the README is checked by hand)


def run(steps=STEPS, seed=1):
    game = ConfiguredGame(CONFIG, seed=seed, input_source=ScriptedInput.autopilot(autopilot))
    game.run_steps(steps)
    return game.summary()


def test_the_autopilot_scores_and_a_run_is_reproducible():
    first, second = run(), run()
    assert first["score"] > 0 and first["eaten"] > 0
    assert first["segments_shot"] > 0, "the autopilot shoots segments"
    assert first["state_digest"] == second["state_digest"]
    assert not first["game_over"]


def test_keys_for_points_eight_ways():
    assert keys_for(1.0, 0.0) == {"right"} and keys_for(-1.0, -1.0) == {"left", "down"}
    assert keys_for(0.0, 0.0) == set() and keys_for(0.1, 1.0) == {"up"}


def test_the_game_contract(capsys):
    import games.worms.__main__ as worms_main
    assert CONFIG.exists() and SUMMARY and CONTROLS
    assert worms_main.main(["--headless", "--autopilot", "--frames", "120", "--seed", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("frames", "score", "health", "game_over", "state_digest", "worms", "eaten", "splits"):
        assert key in out


def test_a_saved_game_goes_on_as_the_original_and_a_restart_plays():
    def make():
        return ConfiguredGame(CONFIG, seed=1, input_source=ScriptedInput.autopilot(autopilot))
    game = make()
    game.run_steps(360)
    copy = make()
    copy.load_bytes(game.save_bytes())  # the columns the rules add, the chains and the composite looks
    game.run_steps(240)
    copy.run_steps(240)
    assert copy.summary()["state_digest"] == game.summary()["state_digest"]
    game.restart()
    game.run_steps(240)
    after = game.summary(digest=False)
    assert after["restarts"] == 1 and after["worms"] >= 3 and after["faces"] == 4
