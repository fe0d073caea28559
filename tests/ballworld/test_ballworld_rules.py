"""Ballworld's rules, through its configuration (not hand-built worlds)."""
import numpy as np
import pytest

from games.ballworld.rules import Hoop, is_jump
from popecs.ecs import Counters, Health, Score

from ballworld_helpers import balls, clear_balls, make_game


@pytest.fixture
def game():
    return make_game()




def place_ball(game, x, y, vx=0.0, vy=0.0):
    return game.prefabs.spawn("ball", (x, y), (vx, vy))


def test_configuration_builds_the_lecture_world(game):
    w = game.world
    assert (w.border.width, w.border.height) == (100.0, 12.0)
    assert w.shape.name == "XSCROLLER"
    assert game.config.camera["zoom"] == 3.5
    p = game.player
    assert w.body(p).position.x < 5  # starts at the left
    assert w.body(p).radius == 0.4
    (hoop,) = [e for e, _ in w.query(Hoop)]
    assert w.body(hoop).position.x > 90  # the hoop at the right end
    assert w.component(p, Health).value == 5
    assert len(balls(game)) == 3
    for e in balls(game):
        b = w.body(e)
        assert b.bounciness == 0.9 and 0.3 <= b.radius <= 0.8
        assert b.position.x > w.body(p).position.x  # they come from the right


def test_lowest_point_test():
    assert is_jump(1.01, 1.0) and not is_jump(0.99, 1.0) and not is_jump(1.0, 1.0)


def test_jump_scores_and_ball_goes_and_a_new_one_comes_right_of_player(game):
    clear_balls(game)
    w, p = game.world, game.player
    w.body(p).position = (30.0, 2.2)  # in the air, bottom at 1.8
    ball = place_ball(game, 30.0, 1.5)  # centre below the player's lowest point, overlapping
    game.step()
    assert not w.exists(ball)
    assert w.component(p, Score).value == 1
    assert w.component(p, Counters)["jumps"] == 1
    assert w.component(p, Health).value == 5
    (new,) = balls(game)
    assert w.body(new).position.x >= 30.0 + 10.0 - 1e-9


def test_bump_costs_health_with_safe_wait(game):
    clear_balls(game)
    w, p = game.world, game.player
    w.body(p).position = (30.0, 0.4)
    place_ball(game, 30.5, 0.6)
    game.step()
    assert w.component(p, Health).value == 4
    assert w.component(p, Counters)["bumps"] == 1
    assert w.component(p, Score).value == 0
    # a second bump within 0.3 s is ignored (Pop's SAFEWAIT) but the ball still goes
    for e in balls(game):
        w.delete(e)
    place_ball(game, 30.4, 0.6)
    game.step()
    assert w.component(p, Health).value == 4
    assert w.component(p, Counters)["bumps"] == 2
    assert len(balls(game)) == 1  # the consumed one replaced
    game.run_steps(int(0.35 / game.dt))
    for e in balls(game):
        w.delete(e)
    w.body(p).position = (30.0, 0.4)
    place_ball(game, 30.4, 0.6)
    game.step()
    assert w.component(p, Health).value == 3


def test_hoop_scores_and_sends_player_back_to_the_left(game):
    clear_balls(game)
    w, p = game.world, game.player
    (hoop,) = [e for e, _ in w.query(Hoop)]
    hx, hy = w.body(hoop).position
    w.body(p).position = (hx - 0.5, hy - 0.5)
    game.step()
    assert w.component(p, Counters)["hoops"] == 1
    assert w.component(p, Score).value == game.config.rules["hoop_score"]
    assert tuple(w.body(p).position) == pytest.approx(tuple(game.config.rules["start"]), abs=0.1)


def test_balls_roll_left_and_leave_at_the_left_edge(game):
    clear_balls(game)
    w = game.world
    ball = place_ball(game, 6.0, 6.0)
    w.body(game.player).position = (60.0, 0.4)  # out of the way
    xs = []
    for _ in range(int(8 / game.dt)):
        game.step()
        if not w.exists(ball):
            break
        xs.append(w.body(ball).position.x)
    assert not w.exists(ball), "the ball should have left at the left edge"
    assert xs[-1] < xs[0]
    assert min(xs) >= w.border.xmin


def test_balls_bounce_on_the_ground_with_0_9(game):
    clear_balls(game)
    w = game.world
    ball = place_ball(game, 90.0, 6.0)
    b = w.body(ball)
    vy_prev = 0.0
    for _ in range(int(3 / game.dt)):
        game.step()
        vy = b.velocity.y
        if vy_prev < -1 and vy > 0:
            assert vy == pytest.approx(0.9 * abs(vy_prev), rel=0.05)
            break
        vy_prev = vy
    else:
        pytest.fail("the ball never bounced")


def test_new_balls_keep_arriving_at_the_configured_rate():
    game = make_game()
    rate = game.config.spawners["balls"]["rate"]
    game.world.body(game.player).position = (50, 0.4)
    start = game.world.resources.get("spawned", {}).get("ball", 0)
    game.run_steps(int(10 / game.dt))
    spawned = game.world.resources["spawned"]["ball"] - start
    cap = game.config.spawners["balls"]["max_alive"]
    assert 1 <= spawned <= rate * 10 + 1 + 10  # rate-limited (plus replacements)
    assert len(balls(game)) <= cap


def test_game_over_at_zero_health_then_enter_restarts():
    pressed = {"restart_at": None}

    def actions(world, step):
        at = pressed["restart_at"]
        return {"restart"} if at is not None and step >= at else set()

    game = make_game(actions)
    w, p = game.world, game.player
    w.component(p, Health).value = 1
    clear_balls(game)
    w.body(p).position = (30.0, 0.4)
    place_ball(game, 30.3, 0.5)
    game.run_steps(3)
    assert game.game_over and "Game over" in game.message
    frozen = w.body(p).position.x
    game.run_steps(50)
    assert w.body(p).position.x == frozen  # the simulation stands still
    pressed["restart_at"] = w.step_count
    game.run_steps(2)
    assert not game.game_over and game.restarts == 1
    p2 = game.player
    assert w.component(p2, Health).value == 5
    assert w.component(p2, Score).value == 0
    assert w.body(p2).position.x < 5
    assert len(balls(game)) == 3


def test_extra_balls_stay_correct_at_10000():
    """--balls 10000: that many more balls, spread over the whole world.

    Each one rolls, falls and leaves by the rules.
    """
    game = make_game(extra_balls=10_000)
    w, cols = game.world, game.world.columns
    ball_index = game.prefabs.names.index("ball")
    is_ball = cols.column("prefab") == ball_index
    first = game.config.rules["first_balls"]
    assert int(is_ball.sum()) == 10_000 + first == len(balls(game))
    b = w.border
    x, y, r = cols.pos[is_ball, 0], cols.pos[is_ball, 1], cols.radius[is_ball]
    # spread over the whole world, not bunched near the player like the spawner's own balls
    counts, _ = np.histogram(x, bins=10, range=(b.xmin, b.xmax))
    assert counts.min() > 700 and counts.max() < 1300, counts
    assert (y >= b.ymin + 1.0 - 1e-9).all() and (y <= b.ymax - 1.0 + 1e-9).all()
    lo, hi = game.config.spawners["balls"]["radius"]
    assert (r >= lo).all() and (r <= hi).all() and r.std() > 0.1  # the spawner's radius range, varied
    start_ids = cols.entity[is_ball].copy()
    start_x = dict(zip(start_ids.tolist(), x.tolist(), strict=True))
    high = set(start_ids[y > 6.5].tolist())  # these cannot reach the ground in 0.5 s (at most 7/s)

    game.run_steps(60)  # 0.5 s, inside the grace period: no new balls from the spawner
    is_ball = cols.column("prefab") == ball_index
    ids = cols.entity[is_ball]
    vel, pos, max_speed = cols.vel[is_ball], cols.pos[is_ball], cols.max_speed[is_ball]
    assert np.isfinite(cols.pos).all()
    # every ball is pulled by the roll force: falling at full speed unless it reached the ground, always leftward
    up_high = np.isin(ids, list(high))
    assert up_high.sum() > 3000
    assert (vel[up_high, 1] < -6.0).all()
    assert (vel[:, 0] < 0.0).all()
    assert (np.hypot(vel[:, 0], vel[:, 1]) <= max_speed + 1e-9).all()
    assert (pos[:, 1] - cols.radius[is_ball] >= b.ymin - 1e-9).all()  # bounced off the ground, none below it
    # the only balls gone are the ones that rolled out at the left edge or met the player (each replaced)
    gone = set(start_ids.tolist()) - set(ids.tolist())
    counters = w.component(game.player, Counters)
    met = counters["jumps"] + counters["bumps"]
    assert len([e for e in gone if start_x[e] >= b.xmin + 5.0]) <= met
    new = set(ids.tolist()) - set(start_ids.tolist())
    assert len(new) == met
    assert len(gone) >= 1  # some balls did leave at the left edge


def test_death_plays_out_and_holds_while_the_game_is_over():
    game = make_game()
    w, p = game.world, game.player
    w.component(p, Health).value = 0
    game.run_steps(2)
    assert game.game_over
    row = w.row_of(p)
    anims = game.animation.animation_sets[int(w.columns.sprite_layer[row])]
    assert anims.names[int(w.columns.anim_state[row])] == "death"
    game.run_steps(int(3 / game.dt))
    fa, fb, blend = anims.frames(w.columns.anim_state[[row]], w.columns.anim_time[[row]])
    assert w.columns.anim_time[row] > 2.9
    assert fa[0] == fb[0] == anims["death"].last and blend[0] == 0  # held on the last frame


def test_restart_forgets_the_old_world_but_keeps_the_clock():
    game = make_game()
    game.run_steps(100)
    w = game.world
    w.resources["spawned"]["ball"] = 999
    # contacts the collision system remembers, between entity ids 1 and 2 (which the new world will reuse)
    game.collisions.tracker.active = np.array([(1 << 32) | 2], dtype=np.int64)
    steps = w.step_count
    game.restart()
    assert w.step_count == steps and w.resources["restarts"] == 1
    assert w.resources.get("spawned", {}).get("ball", 0) < 999
    assert game.collisions.tracker.active.size == 0


def test_replacing_balls_in_bulk_makes_the_balls_one_at_a_time_makes():
    """replace_balls(game, 5) queues the same five balls (same RNG draws, ids, rows) as five replace_ball calls."""
    from games.ballworld.rules import replace_ball, replace_balls
    from popecs.ecs.persist import state_digest

    digests = []
    for bulk in (True, False):
        game = make_game(seed=4)
        try:
            game.run_steps(10)
            if bulk:
                replace_balls(game, 5)
            else:
                for _ in range(5):
                    replace_ball(game)
            assert len(game.world._spawn_queue) == (1 if bulk else 5)
            game.world.flush()
            digests.append(state_digest(game.world))
        finally:
            game.world.close()
    assert digests[0] == digests[1]


def test_many_balls_met_in_one_step_are_replaced_by_one_spawn(monkeypatch):
    """Balls met in one step go and come back through one bulk spawner call, whatever their number."""
    game = make_game(seed=2)
    try:
        clear_balls(game)
        world = game.world
        p = world.body(game.player)
        game.spawners.spawn_many(game.config.spawners["balls"], 3, later=False)  # three balls, put on the player
        cols = world.columns
        ball_rows = np.flatnonzero(cols.entity != game.player)
        ball_rows = ball_rows[~cols.fixed[ball_rows]]
        cols.pos[ball_rows, 0] = p.position.x + np.array([-0.3, 0.0, 0.3])
        cols.pos[ball_rows, 1] = p.position.y
        cols.vel[ball_rows] = 0.0
        calls = []
        real = game.spawners.spawn_many
        monkeypatch.setattr(game.spawners, "spawn_many", lambda spec, n, **kw: calls.append(n) or real(spec, n, **kw))
        game.step()
        assert calls == [3]
        counters = world.component(game.player, Counters)
        assert counters["jumps"] + counters["bumps"] == 3
        assert len(balls(game)) == 3  # the three came back
    finally:
        game.world.close()
