"""The fixed-step loop: accumulator, clamped frames, pause, speed, interpolation, system order, profiler."""
import pytest

from popecs.ecs import System, World, priorities
from popecs.ecs.validate import ComponentValueError
from popecs.loop import FixedStepClock, Game


def test_accumulator_turns_frame_time_into_whole_steps():
    clock = FixedStepClock(step=0.01)
    assert clock.steps_for(0.025) == 2
    assert clock.alpha == pytest.approx(0.5)
    assert clock.steps_for(0.005) == 1
    assert clock.alpha == pytest.approx(0.0, abs=1e-9)


def test_long_frames_are_clamped_no_spiral_of_death():
    clock = FixedStepClock(step=0.01, max_frame=0.25)
    assert clock.steps_for(10.0) == 25
    assert clock.steps_for(-1.0) == 0
    with pytest.raises(ComponentValueError, match="frame_dt must be finite"):
        clock.steps_for(float("nan"))


def test_pause_and_speed():
    clock = FixedStepClock(step=0.01)
    clock.paused = True
    assert clock.steps_for(0.1) == 0
    clock.paused = False
    clock.speed = 0.5
    assert clock.steps_for(0.1) == 5
    clock.speed = 2.0
    assert clock.steps_for(0.1) == 20


def test_game_advance_runs_systems_in_priority_order_and_profiles_them():
    world = World()
    order = []

    class Named(System):
        def process(self, dt):
            order.append((self.name, dt))

    late, early = Named(world), Named(world)
    late.name, late.priority = "late", priorities.CAMERA
    early.name, early.priority = "early", priorities.INPUT
    game = Game(world, [late, early], step=0.01, with_physics=False)
    alpha = game.advance(0.035)
    assert [name for name, _ in order] == ["early", "late"] * 3
    assert all(dt == 0.01 for _, dt in order)
    assert alpha == pytest.approx(0.5)
    assert world.step_count == 3 and world.time == pytest.approx(0.03)
    assert set(game.profiler.medians()) == {"early", "late"}
    game.paused = True
    assert game.advance(1.0) == pytest.approx(0.5) and world.step_count == 3


def test_game_over_freezes_time():
    world = World()
    game = Game(world, step=0.01)
    e = world.spawn(body=dict(velocity=(1.0, 0.0)))
    game.game_over = True
    game.run_steps(10)
    assert world.body(e).position.x == 0.0 and world.time == 0.0


def test_physics_systems_keep_pops_order():
    game = Game(World())
    names = [s.name for s in game.systems]
    assert names == ["ForceSystem", "IntegrateSystem", "AgeSystem", "LifecycleSystem"]
    with pytest.raises(ValueError, match="already added"):
        game.add_system(type(game.systems[0])(game.world))


def test_a_raising_system_still_closes_the_step():
    world = World()
    doomed = world.spawn(body=dict(position=(1, 1)))

    class Faulty(System):
        priority = priorities.RULES

        def process(self, dt):
            self.world.delete_later(doomed)
            raise RuntimeError("rule bug")

    game = Game(world, [Faulty(world)], step=0.01)
    with pytest.raises(RuntimeError, match="rule bug"):
        game.step()
    assert world.step_count == 1 and world.time == pytest.approx(0.01)
    assert not world.exists(doomed)  # the deferred delete was applied, not left half-done


def test_game_over_is_part_of_the_state():
    from popecs.ecs.persist import state_digest

    a, b = Game(World(seed=1)), Game(World(seed=1))
    a.game_over = True
    assert state_digest(a.world) != state_digest(b.world)
