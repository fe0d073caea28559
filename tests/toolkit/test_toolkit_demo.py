"""The toolkit demo (issue #13): one world using every new piece of Pop's toolkit, playable and reproducible."""
import pytest

from games.toolkit import CONFIG
from games.toolkit.autopilot import autopilot
from games.toolkit.rules import Coin, Enemy
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.ecs import Counters, Health, Score
from popecs.ecs.persist import state_digest
from popecs.input import ScriptedInput

NEW_FORCES = {"seek", "evade", "spring", "vortex", "object_gravity"}
NEW_LISTENERS = {"spaceship", "car", "cursor"}
NEW_SPRITES = {"composite", "image", "bubble"}
SHOT_KINDS = {"plain", "rubber", "missile"}


def make(policy=autopilot, seed=None):
    return ConfiguredGame(CONFIG, seed=seed, input_source=ScriptedInput.autopilot(policy))


def test_the_demo_uses_every_new_piece_of_the_toolkit():
    cfg = load_config(CONFIG)
    forces = {f["type"] for f in cfg.forces.values()}
    assert forces >= NEW_FORCES
    assert any(f["type"] == "drag" and any(f.get("wind", (0, 0))) for f in cfg.forces.values()), "drag with wind"
    prefabs = cfg.prefabs.values()
    assert {p["listener"].get("type") for p in prefabs if p["listener"]} >= NEW_LISTENERS
    assert {p["sprite"].get("kind") for p in prefabs if p["sprite"]} >= NEW_SPRITES
    assert any(p["sprite"].get("rotate") for p in prefabs if p["sprite"]), "a rotate = true sprite"
    kinds = {w.get("kind", "plain") for p in prefabs for w in (p.get("weapons") or [])}
    assert kinds >= SHOT_KINDS
    aims = {w.get("aim", "heading") for p in prefabs for w in (p.get("weapons") or [])}
    assert {"heading", "cursor", "nearest"} <= aims
    assert {"fire", "explode", "pickup", "hit", "game_over"} <= set(cfg.sounds["play"])


def test_the_autopilot_scores_kills_and_the_run_is_reproducible():
    digests = []
    for _ in range(2):
        game = make(seed=1)
        game.run_steps(2400)
        summary = game.summary()
        assert summary["score"] > 0 and summary["kills"] > 0 and summary["shots"] > 0
        digests.append(summary["state_digest"])
    assert digests[0] == digests[1]


def test_a_coin_scores_and_comes_back_elsewhere():
    game = make(policy=lambda w, s: set())
    w, ship = game.world, game.player
    coins = sorted(w.ids_with(Coin).tolist())
    w.body(ship).position = tuple(w.body(coins[0]).position)
    game.step()
    assert not w.exists(coins[0])
    assert w.component(ship, Score).value == 1 and w.component(ship, Counters)["coins"] == 1
    assert len(w.ids_with(Coin)) == len(coins)


def test_an_enemy_touch_hurts_the_ship_once_per_safe_wait():
    game = make(policy=lambda w, s: set())
    w, ship = game.world, game.player
    enemy = int(w.ids_with(Enemy)[0])
    before = w.component(ship, Health).value
    for _ in range(6):  # 6 steps (0.05 s) inside the 0.3 s safe-wait
        w.body(enemy).position = tuple(w.body(ship).position)
        game.step()
    assert w.component(ship, Health).value == pytest.approx(before - 1.0)


def test_a_saved_demo_with_composite_sprites_continues_to_the_same_digest():
    game = make(seed=2)
    game.run_steps(300)
    data = game.save_bytes()
    game.run_steps(300)
    straight = state_digest(game.world)
    other = make(seed=2)
    other.load_bytes(data)
    other.run_steps(300)
    assert state_digest(other.world) == straight
