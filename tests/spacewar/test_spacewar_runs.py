"""Spacewar headless: the autopilot scores, runs are reproducible, saves round-trip, and the two configurations
(world.toml and the sun variant, sun.toml) differ only where the sun says."""
from __future__ import annotations

import json
import tomllib

import numpy as np
import pytest

import games.spacewar.__main__ as spacewar_main
from games.spacewar import CONFIG, CONTROLS, SUMMARY, SUN_CONFIG
from games.spacewar.autopilot import autopilot
from popecs.config.game import ConfiguredGame
from popecs.input.sources import ScriptedInput

FRAMES = 600   # 10 s of game time: the test's bound (3600 frames checked by hand, see the README)


def run(capsys, *extra):
    code = spacewar_main.main(["--headless", "--autopilot", "--frames", str(FRAMES), "--seed", "1", "--json",
                               "--quiet", "--size", "320x180", *extra])
    out = capsys.readouterr().out
    assert code == 0, out
    return json.loads(out)


@pytest.mark.parametrize("variant", [(), ("--sun",)], ids=["plain", "sun"])
def test_the_autopilot_scores_and_the_run_repeats_exactly(capsys, variant):
    first = run(capsys, *variant)
    assert first["game"] == ("spacewar-sun" if variant else "spacewar")
    assert first["score"] > 0 and first["asteroids_shot"] > 0 and first["frames"] == FRAMES
    for key in ("health", "game_over", "state_digest", "wave", "splits", "ufos_shot", "waves_cleared"):
        assert key in first
    again = run(capsys, *variant)
    assert again["state_digest"] == first["state_digest"]


def test_a_saved_game_goes_on_as_the_original():
    game = ConfiguredGame(SUN_CONFIG, input_source=ScriptedInput.autopilot(autopilot))
    game.run_steps(300)
    saved = game.save_bytes()            # composite sprites (ship, UFO, sun) are plain data in a save
    game.run_steps(200)
    other = ConfiguredGame(SUN_CONFIG, input_source=ScriptedInput.autopilot(autopilot))
    other.load_bytes(saved)
    other.run_steps(200)
    assert other.summary()["state_digest"] == game.summary()["state_digest"]


def test_the_contract():
    assert CONFIG.name == "world.toml" and CONFIG.exists() and SUN_CONFIG.exists()
    assert SUMMARY and "\n" not in SUMMARY and CONTROLS and "\n" not in CONTROLS
    assert callable(spacewar_main.main)


def _flatten(table, where=""):
    out = {}
    for key, value in table.items():
        path = f"{where}.{key}" if where else key
        if isinstance(value, dict):
            out.update(_flatten(value, path))
        else:
            out[path] = value
    return out


def test_the_sun_variant_differs_only_where_the_sun_says():
    plain, sun = (_flatten(tomllib.loads(p.read_text())) for p in (CONFIG, SUN_CONFIG))
    changed = {k for k in plain.keys() | sun.keys() if plain.get(k) != sun.get(k)}
    prefixes = ("forces.sun_pull.", "prefabs.sun.")
    assert {k for k in changed if not k.startswith(prefixes)} == {
        "game.name", "game.title", "spawn", "rules.run_speed",
        "prefabs.ship.forces", "prefabs.asteroid.forces", "prefabs.ufo.forces",
        "prefabs.shot.collides_with", "prefabs.ufo_shot.collides_with", "prefabs.missile.collides_with"}
    assert sun["rules.run_speed"] < 1.0 and "sun_pull" in sun["prefabs.asteroid.forces"]


def test_the_sun_pulls_and_slows_the_clock():
    game = ConfiguredGame(SUN_CONFIG)
    assert game.clock.speed == pytest.approx(0.7)
    assert ConfiguredGame(CONFIG).clock.speed == 1.0
    player = game.player
    row = game.world.row_of(player)
    game.run_steps(1)
    acc = game.world.columns.force_acc[row]
    to_sun = -game.world.columns.pos[row]
    assert np.dot(acc, to_sun) > 0, "the ship is not pulled toward the sun"
