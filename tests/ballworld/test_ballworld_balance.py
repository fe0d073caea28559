"""Ballworld's balance, played by scripted players through the engine's own input (issue #11, "Balance").

Each test bounds its work in game steps (a few seconds of game time, a few
seeds), never in wall-clock time.
"""
import numpy as np
import pytest

from games.ballworld import CONFIG
from games.ballworld.balance import main as balance_main
from games.ballworld.balance import play
from games.ballworld.policies import ChainHopper, Idle, ReactiveHuman, RhythmTapper
from games.ballworld.rules import difficulty
from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config
from popecs.ecs import Counters, Health, Score
from popecs.ecs.validate import ComponentValueError
from popecs.input import Hopper, ScriptedInput

from ballworld_helpers import balls, clear_balls, make_game




def hopper(game):
    return game.world.component(game.player, Hopper)


def closest_ball_gap(game):
    """The smallest gap between the player's edge and any ball's edge (inf: no balls)."""
    w = game.world
    p = w.body(game.player)
    gaps = [np.hypot(*(np.subtract(w.body(e).position, p.position))) - w.body(e).radius - p.radius
            for e in balls(game)]
    return min(gaps, default=np.inf)


# -- the grace period ---------------------------------------------------------------------------

@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_no_ball_reaches_a_player_standing_still_during_the_grace_period(seed):
    game = make_game(Idle(seed), seed=seed)
    grace = game.config.rules["grace"]
    assert grace >= 3.0  # a few seconds to look at the world before the first ball arrives
    spawned_at_start = game.world.resources["spawned"]["ball"]
    closest = np.inf
    for _ in range(int(grace / game.dt)):
        game.step()
        closest = min(closest, closest_ball_gap(game))
    assert closest > 0.5, f"a ball came within {closest:.2f} of a standing player during the grace period"
    assert game.world.resources["spawned"]["ball"] == spawned_at_start  # no new balls in the grace period
    counters = game.world.component(game.player, Counters)
    assert counters["bumps"] == 0 and game.world.component(game.player, Health).value == 5
    # after it, balls come in again
    game.run_steps(int(3.0 / game.dt))
    assert game.world.resources["spawned"]["ball"] > spawned_at_start


def test_the_grace_period_starts_again_after_a_restart():
    game = make_game(Idle(0), seed=3)
    game.run_steps(int(20 / game.dt))  # the balls are well under way (and an idle player is hit)
    game.restart()
    spawned = game.world.resources["spawned"]["ball"]
    closest = np.inf
    for _ in range(int(game.config.rules["grace"] / game.dt)):
        game.step()
        closest = min(closest, closest_ball_gap(game))
    assert closest > 0.5
    assert game.world.resources["spawned"]["ball"] == spawned
    assert game.world.component(game.player, Counters)["bumps"] == 0


def test_first_balls_too_close_for_the_grace_period_stop_at_start_up():
    cfg = load_config(CONFIG)
    cfg.rules["first_balls_x"] = [10.0, 20.0]
    with pytest.raises(ConfigError) as info:
        ConfiguredGame(cfg)
    message = str(info.value)
    assert str(CONFIG) in message and "[rules.first_balls_x]" in message
    assert "grace period" in message and "start at" in message


def test_a_grace_period_the_first_balls_cannot_keep_is_one_line_at_the_command_line(tmp_path, capsys):
    from pathlib import Path

    from popecs.loop.cli import game_main

    folder = tmp_path / "games" / "ballworld"
    folder.mkdir(parents=True)
    (tmp_path / "content").symlink_to(Path(CONFIG).resolve().parents[2] / "content")
    text = Path(CONFIG).read_text()
    assert "grace = 4.0\n" in text
    path = folder / "world.toml"
    path.write_text(text.replace("grace = 4.0\n", "grace = 9.0\n"))
    assert game_main(path, ["--headless", "--frames", "1"], prog="ballworld") == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(path) in err[0] and "[rules.first_balls_x]" in err[0] and "9 s grace period" in err[0]


# -- a short tap clears a ball -----------------------------------------------------------------

@pytest.mark.parametrize("lead", [0.2, 0.3, 0.4])
@pytest.mark.parametrize("radius", [0.5, 0.65])
def test_a_short_tap_clears_a_rolling_ball(lead, radius):
    """Walking right into a ball rolling on the ground at full speed.

    A 0.1 s tap ``lead`` s before touching jumps it.
    """
    tap_steps = round(0.1 / (1 / 120))
    plan = {"press": None}

    def actions(world, step):
        held = {"right"}
        if plan["press"] is not None and plan["press"] <= step < plan["press"] + tap_steps:
            held.add("hop")
        return held

    game = make_game(actions)
    clear_balls(game)
    w, p = game.world, game.player
    w.body(p).position = (30.0, 0.4)
    game.run_steps(2)  # standing, walking right
    ball = game.prefabs.spawn("ball", (45.0, radius), (-7.0, 0.0), radius=radius)
    b = w.body(ball)
    while plan["press"] is None:
        gap = b.position.x - w.body(p).position.x - b.radius - w.body(p).radius
        closing = w.body(p).velocity.x - b.velocity.x
        if gap / closing <= lead:
            plan["press"] = w.step_count
        game.step()
    game.run_steps(int(1.0 / game.dt))
    counters = w.component(p, Counters)
    assert counters["bumps"] == 0 and w.component(p, Health).value == 5, f"tap {lead} s ahead of a r={radius} ball"
    # cleared: jumped (touched from above, +1) or sailed over it clean, the ball now behind
    if w.exists(ball):
        assert counters["jumps"] == 0 and b.position.x < w.body(p).position.x - 2
    else:
        assert counters["jumps"] == 1 and w.component(p, Score).value == 1


def test_a_one_step_tap_hops_as_high_as_the_minimum_thrust():
    def height(press_steps):
        game = make_game(lambda world, step: {"hop"} if step < press_steps else set())
        clear_balls(game)
        top = 0.0
        for _ in range(int(1.0 / game.dt)):
            game.step()
            top = max(top, game.world.body(game.player).bottom)
        return top

    h = hopper(make_game())
    one, at_min, full = height(1), height(round(h.hop_min_time * 120)), height(round(h.hop_time * 120))
    assert one == pytest.approx(at_min, abs=1e-9)  # releasing early still gives the minimum hop
    assert one > 1.4  # clears the centre of the biggest ball (0.8) with room to spare
    assert full > one + 0.3  # holding still hops higher


# -- chained hops ------------------------------------------------------------------------------

def test_the_chain_hop_abuser_never_rises_above_the_ceiling_and_keeps_coming_down():
    game = make_game(ChainHopper(0))
    clear_balls(game)
    h = hopper(game)
    border = game.world.border
    assert h.ceiling <= border.ymax - 4 * game.world.body(game.player).radius  # well below the world's top
    tops, standing = [], []
    for _ in range(int(8 / game.dt)):
        game.step()
        body = game.world.body(game.player)
        tops.append(body.position.y + body.radius)
        standing.append(body.bottom <= border.ymin + 1e-6)
    assert max(tops) <= h.ceiling + 1e-6
    assert max(tops) > h.ceiling - 0.5  # it does get up there: chained hops still add up
    # it lands again and again: no endless flight
    flights, run = [], 0
    for s in standing:
        run = 0 if s else run + 1
        flights.append(run)
    assert max(flights) * game.dt < 2.0
    assert h.hops > 10


def _heights(taps, max_chain=None, steps=200):
    """The player's height each step with hop taps (start step, 6 steps long) on an empty Ballworld."""
    game = make_game()
    clear_balls(game)
    if max_chain is not None:
        hopper(game).max_chain = max_chain
    game.input.source = ScriptedInput.steps([(start, "hop", 6) for start in taps])
    heights = []
    for _ in range(steps):
        game.step()
        heights.append(game.world.body(game.player).position.y)
    return heights, hopper(game)


def test_a_mid_air_hop_adds_to_the_first_then_the_chain_limit_holds_until_landing():
    one, _ = _heights([0])
    two, h2 = _heights([0, 50])
    three, h3 = _heights([0, 50, 100])
    unlimited, _ = _heights([0, 50, 100], max_chain=0)
    assert h2.max_chain == 2
    assert max(two) > max(one) + 0.3 and all(y > 0.4 for y in one[:100])  # the second tap, in mid-air, adds
    assert h3.hops == 2 and three == two  # the third (still in the air) is over the limit: nothing changes
    assert max(unlimited[100:]) > max(three[100:]) + 0.1  # without the limit it would have added (Pop's rule)
    landed = next(k for k in range(100, 200) if three[k] <= 0.4 + 1e-9)
    after, h = _heights([0, 50, 100, landed + 2], steps=landed + 30)
    assert h.hops == 3 and max(after[landed + 2:]) > 1.0  # standing again, the count starts over


def test_hopper_settings_are_checked():
    with pytest.raises(ComponentValueError, match=r"Hopper.hop_min_time must be at most hop_time \(0.2\), got 0.5"):
        Hopper(hop_min_time=0.5)
    with pytest.raises(ComponentValueError, match=r"Hopper.max_chain must be a whole number >= 0"):
        Hopper(max_chain=-1)
    with pytest.raises(ComponentValueError, match=r"Hopper.ceiling must be a number"):
        Hopper(ceiling="high")
    with pytest.raises(ComponentValueError, match=r"Hopper.ground must be a finite world height or None"):
        Hopper(ground=float("nan"))


# -- difficulty rises with the score -----------------------------------------------------------

def test_difficulty_factors_rise_with_the_score_up_to_the_cap():
    rules = load_config(CONFIG).rules
    easy, hard = difficulty(rules, 0), difficulty(rules, 20)
    assert easy == {"rate": 1.0, "max_alive": 1.0, "speed": 1.0}
    for key in easy:
        assert hard[key] > easy[key]
    cap = rules["difficulty_cap"]
    assert difficulty(rules, cap) == difficulty(rules, cap + 100)


def _balls_after(score, seconds=10.0):
    """A player high up out of the way with ``score``: how many balls came, and how fast the fastest may go."""
    game = make_game(seed=7)
    w, p = game.world, game.player
    w.component(p, Score).value = score
    spawned = w.resources["spawned"]["ball"]
    speeds = []
    for _ in range(int(seconds / game.dt)):
        w.body(p).position = (50.0, 11.0)  # above every ball: nothing is consumed
        w.body(p).velocity = (0.0, 0.0)
        game.step()
        speeds.extend(w.body(e).max_speed for e in balls(game))
    return w.resources["spawned"]["ball"] - spawned, max(speeds)


def test_at_score_20_balls_come_faster_and_more_of_them_than_at_score_0():
    spawned0, speed0 = _balls_after(0)
    spawned20, speed20 = _balls_after(20)
    assert spawned20 > spawned0
    assert speed20 > speed0 * 1.1


# -- scripted human-like players --------------------------------------------------------------

def test_a_reactive_human_survives_much_longer_than_on_the_old_balance():
    """Walk right, tap Up when a ball comes (0.2 s reaction, taps 0.4-0.6 s apart).

    The old balance killed this in ~5 s.
    """
    survived = [play("reactive human", seed, cap=25.0).survived for seed in range(1, 7)]
    assert np.median(survived) >= 18.0, survived


def test_a_blind_rhythm_tapper_is_not_dead_in_seconds():
    survived = [play("rhythm tapper", seed, cap=15.0).survived for seed in range(1, 5)]
    assert np.median(survived) >= 10.0, survived


def test_policies_are_reproducible_and_drive_the_game_through_its_input():
    a = make_game(ReactiveHuman(5), seed=5)
    b = make_game(ReactiveHuman(5), seed=5)
    a.run_steps(600)
    b.run_steps(600)
    assert a.summary()["state_digest"] == b.summary()["state_digest"]
    assert hopper(a).hops > 0  # it pressed hop through the InputState
    tapper = RhythmTapper(1)
    game = make_game(tapper, seed=1)
    game.run_steps(240)
    assert game.world.body(game.player).position.x > 10  # walking right


def test_balance_script_prints_the_table(capsys):
    args = ["--seeds", "2", "--cap", "2", "--policy", "idle", "--policy", "chain hopper", "--markdown"]
    assert balance_main(args) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("| policy | games | median survival (s) | reached hoop | median score")
    assert out[2].startswith("| idle | 2 | 2.0 | 0% | 0 | 100%")
    assert out[3].startswith("| chain hopper | 2 |")


def test_balance_script_refuses_a_bad_count(capsys):
    with pytest.raises(SystemExit) as info:
        balance_main(["--seeds", "0"])
    assert info.value.code == 2
    assert "must be a whole number >= 1, got '0'" in capsys.readouterr().err


def test_spawner_tuning_is_checked_and_saved_with_the_game():
    game = make_game(seed=2)
    with pytest.raises(KeyError, match=r"no spawner 'coins'; spawners: balls"):
        game.spawners.tune("coins", rate=2.0)
    with pytest.raises(ValueError, match=r"spawner 'balls': the speed factor must be >= 0, got -1"):
        game.spawners.tune("balls", speed=-1.0)
    game.world.component(game.player, Score).value = 30
    game.run_steps(int(5 / game.dt))  # past the grace period: tuned from the score
    assert game.spawners.tuning("balls") == difficulty(game.config.rules, 30)
    saved = game.save_bytes()
    other = make_game(seed=2)
    other.load_bytes(saved)
    assert other.spawners.tuning("balls") == game.spawners.tuning("balls")
    game.run_steps(240)
    other.run_steps(240)
    assert other.summary()["state_digest"] == game.summary()["state_digest"]
