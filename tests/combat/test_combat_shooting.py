"""Pop's cCritterArmed in bulk: fire rate, muzzle velocity, aims, teams, plain / rubber / missile shots, damage."""
from __future__ import annotations

import math

import numpy as np
import pytest

from popecs.collisions.teams import teammates
from popecs.combat import Armed, ArmedSystem, Shot, Weapon
from popecs.combat.system import MUZZLE_FACTOR
from popecs.combat.weapons import MISSILE, PLAIN, RUBBER
from popecs.ecs import BodySpec
from popecs.ecs.components import Health, Player, Score, tag
from popecs.input.sources import ScriptedInput
from popecs.input.state import InputSample
from tests.combat.conftest import DT, Range, held

Enemy = tag("Enemy")


def expected_shots(steps: int, wait: float) -> int:
    """Shots in ``steps`` steps of held fire: one now, then one each time another ``wait`` has passed (<= 1 a step)."""
    if wait <= DT:
        return steps
    return math.floor((steps - 1) * DT / wait + 1e-9) + 1


@pytest.mark.parametrize("wait,steps", [(0.06, 120), (0.25, 300), (0.5, 61), (0.0, 40), (0.01, 90)])
def test_fire_rate_gives_n_shots_in_t_seconds_of_held_fire(make_range, wait, steps):
    r = make_range(Weapon("b", wait=wait, max_bullets=0, lifetime=math.inf), source=held("fire", steps))
    r.shooter((100.0, 100.0))
    r.game.run_steps(steps + 30)  # then released: no more shots
    assert r.world.resources["combat"]["shots"] == expected_shots(steps, wait)
    assert len(r.shots()) == expected_shots(steps, wait)


def test_no_shots_without_the_fire_action(make_range):
    r = make_range(Weapon("b", fire="fire"), source=held("left", 50))
    r.shooter((100.0, 100.0))
    r.game.run_steps(50)
    assert len(r.shots()) == 0 and r.armed.counts.shots == 0


@pytest.mark.parametrize("heading", [0.0, 0.7, 2.5, -1.9])
def test_muzzle_velocity_is_shooter_velocity_plus_muzzle_speed_along_the_aim(make_range, heading):
    r = make_range(Weapon("b", muzzle_speed=7.5), source=held("fire", 1))
    vel = (1.25, -0.5)
    s = r.shooter((100.0, 100.0), heading=heading, velocity=vel, radius=0.4)
    r.game.run_steps(1)  # fired at this step's rules, made at its flush: not moved yet
    (row,) = r.shots()
    cols = r.world.columns
    aim = np.array([math.cos(heading), math.sin(heading)])
    np.testing.assert_allclose(cols.vel[row], np.array(vel) + 7.5 * aim, atol=1e-12)
    shooter_pos = cols.pos[r.world.row_of(s)]
    reach = max(MUZZLE_FACTOR * 0.4, 0.4 + 1.5 * 0.125)
    np.testing.assert_allclose(cols.pos[row], shooter_pos + reach * aim, atol=1e-12)
    assert cols.heading[row] == pytest.approx(math.atan2(aim[1], aim[0]))
    assert cols.column("shooter")[row] == s and cols.column("shot")[row] == PLAIN


def test_aim_at_the_cursor_while_it_is_over_the_window(make_range):
    def mouse(world, step):
        inside = step < 1
        return InputSample.of({"fire"}, {"mouse_x": 104.0, "mouse_y": 97.0, "mouse_in": 1.0 if inside else 0.0})
    r = make_range(Weapon("b", aim="cursor", wait=0.0, muzzle_speed=5.0), source=ScriptedInput.autopilot(mouse))
    r.shooter((100.0, 100.0), heading=math.pi / 2)
    r.game.run_steps(2)
    first, second = r.shots()
    cols = r.world.columns
    np.testing.assert_allclose(cols.vel[first], 5.0 * np.array([0.8, -0.6]), atol=1e-12)  # toward (104, 97)
    np.testing.assert_allclose(cols.vel[second], [0.0, 5.0], atol=1e-12)  # mouse outside: along the heading


def test_aim_at_the_nearest_of_a_tag(make_range):
    r = make_range(Weapon("b", aim="nearest", target="Enemy", muzzle_speed=2.0), source=held("fire", 1))
    r.body((130.0, 100.0), Enemy())
    r.body((100.0, 110.0), Enemy())  # the nearer: straight up
    r.body((100.0, 101.0), tag("Rock")())  # nearer still but not an Enemy
    r.shooter((100.0, 100.0), heading=0.0)
    r.game.run_steps(1)
    (row,) = r.shots()
    np.testing.assert_allclose(r.world.columns.vel[row], [0.0, 2.0], atol=1e-12)


def test_nearest_aim_out_of_range_falls_back_to_the_heading(make_range):
    r = make_range(Weapon("b", aim="nearest", target="Enemy", range=5.0, muzzle_speed=2.0), source=held("fire", 1))
    r.body((100.0, 110.0), Enemy())
    r.shooter((100.0, 100.0), heading=math.pi)
    r.game.run_steps(1)
    (row,) = r.shots()
    np.testing.assert_allclose(r.world.columns.vel[row], [-2.0, 0.0], atol=1e-12)


def test_max_bullets_removes_the_oldest(make_range):
    r = make_range(Weapon("b", wait=0.0, max_bullets=3, lifetime=math.inf), source=held("fire", 20))
    r.shooter((100.0, 100.0))
    r.game.run_steps(20)
    rows = r.shots()
    assert len(rows) == 3
    assert sorted(np.round(r.world.columns.age[rows] / DT).astype(int)) == [0, 1, 2]  # the three youngest


def test_auto_shooters_fire_on_their_own_from_random_phases(make_range):
    r = make_range(Weapon("b", auto=True, wait=0.5, max_bullets=0))
    shooters = [r.shooter((20.0 + 10 * k, 100.0)) for k in range(6)]
    r.game.run_steps(60)  # half a second: each fires exactly once, at its own phase
    rows = r.shots()
    owners = r.world.columns.column("shooter")[rows]
    assert sorted(owners.tolist()) == sorted(shooters)
    assert len(np.unique(r.world.columns.age[rows])) > 1  # not all at the same step
    r.game.run_steps(120)
    assert len(r.shots()) == 6 * 3


# -- teams -----------------------------------------------------------------------------------------------------
def test_team_rule_pairs():
    team = np.array([0, 1, 1, -1, -1, 2, -2, 0])
    i = np.array([1, 0, 1, 3, 1, 5, 3, 6, 3])
    j = np.array([2, 3, 3, 4, 6, 6, 5, 7, 7])
    # members bump; no team meets all; a shot skips its team's members and shots, but not another team's
    assert teammates(team, i, j).tolist() == [False, False, True, True, False, True, False, False, False]


def test_shots_never_touch_their_shooter_or_its_team(make_range):
    r = make_range(Weapon("b", wait=0.0, max_bullets=0, muzzle_speed=3.0, damage=1.0), team=4,
                   source=held("fire", 200))
    mate = r.body((104.0, 100.0), Health(5.0, 5.0, safe_wait=0.0), team=4, fixed=True)
    enemy = r.body((107.0, 100.0), Health(500.0, 500.0, safe_wait=0.0), fixed=True)
    shooter = r.shooter((100.0, 100.0), components=(Health(5.0, 5.0, safe_wait=0.0),))
    shooter_row = r.world.row_of(shooter)
    r.world.columns.vel[shooter_row] = (2.0, 0.0)  # and it runs into its own stream of shots
    seen = []
    for _ in range(200):
        r.game.run_steps(1)
        c = r.collisions.last_contacts
        ent = r.world.columns.entity
        pair = {frozenset((int(a), int(b))) for a, b in zip(ent[c.i], ent[c.j], strict=True)}
        seen.append(any(frozenset((x, y)) in pair for x in (shooter, mate) for y in ent[r.shots()].tolist()))
    assert not any(seen)
    assert r.world.component(mate, Health).value == 5.0
    assert r.world.component(shooter, Health).value == 5.0
    assert r.world.component(enemy, Health).value < 500.0  # the same shots do hit the other side
    assert r.world.columns.column("team")[r.world.row_of(shooter)] == 4


def test_a_shooter_on_no_team_joins_its_loadouts_team(make_range):
    r = make_range(Weapon("b"), team=9, source=held("fire", 1))
    s = r.shooter((100.0, 100.0), team=0)
    r.game.run_steps(1)
    cols = r.world.columns
    assert cols.column("team")[r.world.row_of(s)] == 9
    assert cols.column("team")[r.shots()].tolist() == [-9]


# -- bullet kinds ------------------------------------------------------------------------------------------------
def test_plain_shot_dies_on_its_first_hit(make_range):
    r = make_range(Weapon("b", muzzle_speed=10.0, damage=1.0), source=held("fire", 1))
    block = r.body((106.0, 100.0), fixed=True, radius=1.0)  # no health: still stops it
    r.shooter((100.0, 100.0))
    r.game.run_steps(1)
    (row,) = r.shots()
    shot = int(r.world.columns.entity[row])
    stopped = 0
    for _ in range(120):
        r.game.run_steps(1)
        stopped += r.armed.counts.stopped
        if not r.world.exists(shot):
            break
    assert not r.world.exists(shot) and stopped == 1
    x = r.world.body(block).position.x
    assert x == 106.0


def test_plain_shot_damages_once_and_dies(make_range):
    r = make_range(Weapon("b", muzzle_speed=10.0, damage=2.0), source=held("fire", 1))
    target = r.body((106.0, 100.0), Health(5.0, 5.0, safe_wait=0.0), fixed=True, radius=1.0)
    r.shooter((100.0, 100.0))
    r.game.run_steps(120)
    assert r.world.component(target, Health).value == 3.0
    assert len(r.shots()) == 0
    assert r.world.resources["combat"] == {"shots": 1, "hits": 1, "kills": 0, "stopped": 1}


def test_plain_shot_dies_at_the_edge(make_range):
    r = make_range(Weapon("b", muzzle_speed=50.0, lifetime=math.inf), source=held("fire", 1), size=20.0)
    r.shooter((10.0, 10.0))
    r.game.run_steps(1)
    assert len(r.shots()) == 1
    r.game.run_steps(60)
    assert len(r.shots()) == 0


def test_rubber_shot_bounces_off_the_edge_and_lives_its_lifetime(make_range):
    r = make_range(Weapon("b", kind="rubber", muzzle_speed=20.0, lifetime=2.0), source=held("fire", 1), size=20.0)
    r.shooter((10.0, 10.0))
    r.game.run_steps(1)
    (row,) = r.shots()
    shot = int(r.world.columns.entity[row])
    r.game.run_steps(60)  # 0.5 s at 20: past the right edge (9.4 away) and back
    assert r.world.exists(shot)
    assert r.world.velocity(shot).x == pytest.approx(-20.0)
    assert r.world.columns.column("shot")[r.world.row_of(shot)] == RUBBER
    r.game.run_steps(200)
    assert not r.world.exists(shot)  # its 2 s are up


def test_rubber_shot_bounces_off_walls_and_bodies(make_range):
    r = make_range(Weapon("b", kind="rubber", muzzle_speed=10.0, lifetime=3.0, damage=1.0),
                   source=held("fire", 1))
    r.collisions.add_wall(105.0, 95.0, 106.0, 105.0)
    r.shooter((100.0, 100.0))
    r.game.run_steps(1)
    (row,) = r.shots()
    shot = int(r.world.columns.entity[row])
    r.game.run_steps(90)
    assert r.world.exists(shot) and r.world.velocity(shot).x < -9.0  # back off the wall, alive
    # and off a body, hurting it once per touch
    r2 = make_range(Weapon("b", kind="rubber", muzzle_speed=10.0, lifetime=3.0, damage=1.0),
                    source=held("fire", 1))
    target = r2.body((106.0, 100.0), Health(5.0, 5.0, safe_wait=0.0), fixed=True, radius=1.0)
    r2.shooter((100.0, 100.0))
    r2.game.run_steps(90)
    (row,) = r2.shots()
    assert r2.world.columns.vel[row, 0] < -9.0
    assert r2.world.component(target, Health).value == 4.0


def missile_chase(kind: str) -> tuple[float, float, bool]:
    """A shot fired straight up at a target passing at speed 3; (first distance, least distance, target hit)."""
    weapon = Weapon("b", kind=kind, target="Enemy", muzzle_speed=4.0, homing=20.0, lifetime=6.0)
    r = Range([Armed((weapon,), 1)], {"b": BodySpec(radius=0.25, max_speed=10.0)}, source=held("fire", 1))
    target = r.body((80.0, 110.0), Enemy(), Health(5.0, 5.0), velocity=(3.0, 0.0), radius=0.5)
    r.shooter((100.0, 100.0), heading=math.pi / 2)
    r.game.run_steps(1)
    (row,) = r.shots()
    shot = int(r.world.columns.entity[row])
    assert r.world.columns.column("shot")[row] == (MISSILE if kind == "missile" else PLAIN)
    distances = []
    for _ in range(600):
        if not r.world.exists(shot):
            break
        d = np.subtract(r.world.body(shot).position, r.world.body(target).position)
        distances.append(float(np.hypot(*d)))
        r.game.run_steps(1)
    return distances[0], min(distances), r.world.component(target, Health).value < 5.0


def test_missile_homes_on_a_moving_target():
    first, least, hit = missile_chase("missile")
    assert hit and least < 1.0 < first
    _, plain_least, plain_hit = missile_chase("plain")  # the same shot unguided misses by far
    assert not plain_hit and plain_least > 5.0


def test_a_kill_deletes_the_target_and_scores_the_shooter(make_range):
    r = make_range(Weapon("b", damage=1.0, wait=0.1, kill_score=5), source=held("fire", 60))
    target = r.body((106.0, 100.0), Health(2.0, 2.0, safe_wait=0.0), fixed=True, radius=1.0)
    score = Score()
    r.shooter((100.0, 100.0), components=(score,))
    kills = 0
    for _ in range(120):
        r.game.run_steps(1)
        kills += r.armed.counts.kills
    assert not r.world.exists(target)
    assert kills == 1 and score.value == 5


def test_a_player_at_zero_health_stays_for_the_game_over(make_range):
    r = make_range(Weapon("b", damage=5.0), source=held("fire", 1))
    player = r.body((106.0, 100.0), Player(), Health(5.0, 5.0), fixed=True, radius=1.0)
    r.shooter((100.0, 100.0))
    r.game.run_steps(60)
    assert r.world.exists(player) and r.world.component(player, Health).dead


def test_safe_wait_limits_damage(make_range):
    r = make_range(Weapon("b", damage=1.0, wait=0.05, max_bullets=0), source=held("fire", 120))
    target = r.body((103.0, 100.0), Health(100.0, 100.0, safe_wait=0.3), fixed=True, radius=1.0)
    r.shooter((100.0, 100.0))
    r.game.run_steps(121)
    hits = r.world.resources["combat"]["hits"]
    assert 3 <= hits <= 4 and r.world.component(target, Health).value == 100.0 - hits  # 1 s / 0.3 s safe-wait


# -- bulk is one-by-one ------------------------------------------------------------------------------------------------
def test_many_shooters_in_one_step_match_each_alone():
    rng = np.random.default_rng(5)
    n = 40
    place = rng.uniform(10, 190, (n, 2))
    heading = rng.uniform(-math.pi, math.pi, n)
    vel = rng.normal(0, 2, (n, 2))
    radius = rng.uniform(0.3, 0.8, n)
    weapons = (Weapon("b", muzzle_speed=6.0, damage=0.5), Weapon("c", kind="rubber", muzzle_speed=2.0))
    bullets = {"b": BodySpec(radius=0.125, max_speed=math.inf), "c": BodySpec(radius=0.2, max_speed=math.inf)}
    both = ScriptedInput.steps([(0, "fire", 1)])

    def state(r: Range) -> np.ndarray:
        cols = r.world.columns
        rows = r.shots()
        return np.column_stack([cols.pos[rows], cols.vel[rows], cols.heading[rows], cols.column("shot")[rows],
                                cols.column("shot_damage")[rows], cols.radius[rows], cols.edge_x[rows]])

    together = Range([Armed(weapons, 1)], bullets, source=both)
    for k in range(n):
        together.shooter(tuple(place[k]), heading=float(heading[k]), velocity=tuple(vel[k]), radius=float(radius[k]))
    together.game.run_steps(1)
    bulk = state(together)
    alone = []
    for k in range(n):
        r = Range([Armed(weapons, 1)], bullets, source=ScriptedInput.steps([(0, "fire", 1)]))
        r.shooter(tuple(place[k]), heading=float(heading[k]), velocity=tuple(vel[k]), radius=float(radius[k]))
        r.game.run_steps(1)
        alone.append(state(r))
    one_by_one = np.concatenate(alone)
    key = np.lexsort((one_by_one[:, 0], one_by_one[:, 7]))
    bulk_key = np.lexsort((bulk[:, 0], bulk[:, 7]))
    np.testing.assert_array_equal(bulk[bulk_key], one_by_one[key])
    assert len(bulk) == 2 * n


def test_python_weapon_values_are_checked():
    with pytest.raises(ValueError, match="kind must be one of plain, rubber, missile"):
        Weapon("b", kind="laser")
    with pytest.raises(ValueError, match="target must name the tag"):
        Weapon("b", kind="missile")
    with pytest.raises(ValueError, match="wait must be a finite number >= 0"):
        Weapon("b", wait=-1.0)
    with pytest.raises(ValueError, match="lifetime must be a number > 0"):
        Weapon("b", lifetime=0.0)
    with pytest.raises(ValueError, match="1 to 4 weapons"):
        Armed((), 1)


def test_body_spawner_bullets_are_shots(make_range):
    r = make_range(Weapon("b"), source=held("fire", 1))
    r.shooter((100.0, 100.0))
    r.game.run_steps(1)
    assert r.world.has(Shot, r.world.columns.entity[r.shots()]).all()
    assert isinstance(r.armed, ArmedSystem)


def test_damage_in_one_batch_matches_each_hit_alone(make_range):
    rng = np.random.default_rng(11)
    n = 30
    damage = rng.uniform(0.5, 3.0, n)
    kinds = rng.choice([PLAIN, RUBBER, MISSILE], n)

    def hit(r: Range, k: int) -> int:
        target = r.body((10.0 + 6 * k, 50.0), Health(10.0, 10.0, safe_wait=0.0), fixed=True, radius=1.0)
        r.world.spawn(Shot(), body=BodySpec(position=(10.0 + 6 * k - 1.05, 50.0), velocity=(5.0, 0.0), radius=0.125,
                                            max_speed=math.inf, extra={"shot": int(kinds[k]), "team": -1,
                                                                       "shot_damage": float(damage[k]),
                                                                       "solid": bool(kinds[k] == RUBBER)}))
        return target

    together = make_range(Weapon("b"))
    targets = [hit(together, k) for k in range(n)]
    together.game.run_steps(5)
    bulk = [together.world.component(t, Health).value for t in targets]
    alone = []
    for k in range(n):
        r = make_range(Weapon("b"))
        t = hit(r, k)
        r.game.run_steps(5)
        alone.append(r.world.component(t, Health).value)
    assert bulk == alone
    np.testing.assert_allclose(bulk, 10.0 - damage)  # each shot hurt its target once
    assert together.world.resources["combat"]["hits"] == n


def test_a_team_column_of_zeros_changes_no_contact():
    from popecs.collisions import collision_plugin
    from popecs.collisions.teams import add_team_column
    from popecs.ecs import World
    from popecs.physics import Border

    def contacts(with_teams: bool) -> list[tuple[int, int]]:
        rng = np.random.default_rng(4)
        world = World(seed=1, border=Border.sized(30, 30))
        system = collision_plugin(world)
        if with_teams:
            add_team_column(world)
        world.spawn_many(400, body=BodySpec(radius=0.5), positions=rng.uniform(1, 29, (400, 2)))
        system.process(DT)
        c = system.last_contacts
        return sorted(zip(c.i.tolist(), c.j.tolist(), strict=True))

    assert contacts(True) == contacts(False) and len(contacts(False)) > 50


def test_one_bullet_prefab_fired_as_plain_and_rubber_in_one_step(make_range):
    r = make_range([Weapon("b", kind="plain", muzzle_speed=1.0), Weapon("b", kind="rubber", muzzle_speed=2.0)],
                   source=held("fire", 1))
    r.shooter((100.0, 100.0))
    r.game.run_steps(1)
    cols = r.world.columns
    rows = r.shots()
    assert sorted(cols.column("shot")[rows].tolist()) == [PLAIN, RUBBER]
    plain, rubber = (rows[cols.column("shot")[rows] == k][0] for k in (PLAIN, RUBBER))
    assert not cols.column("solid")[plain] and cols.column("solid")[rubber]
    assert cols.vel[plain, 0] == 1.0 and cols.vel[rubber, 0] == 2.0


@pytest.mark.parametrize("m", [1, 5, 32])
def test_nearest_few_agrees_with_the_sorted_sweep(m):
    from popecs.combat import _kernels
    from popecs.physics.targets import nearest
    rng = np.random.default_rng(m)
    pos = np.round(rng.uniform(0, 20, (300, 2)), 1)  # rounded: ties happen
    targets = np.round(rng.uniform(0, 20, (m, 2)), 1)
    rows = np.arange(0, 300, 2, dtype=np.intp)
    skip = rng.integers(-1, m, len(rows)).astype(np.intp)
    for reach in (math.inf, 3.0):
        want, _ = nearest(pos[rows], targets, reach)
        np.testing.assert_array_equal(_kernels.nearest_few(rows, pos, targets, reach**2, np.empty(0, np.intp)), want)
        want, _ = nearest(pos[rows], targets, reach, exclude=skip)
        np.testing.assert_array_equal(_kernels.nearest_few(rows, pos, targets, reach**2, skip), want)
