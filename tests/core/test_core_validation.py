"""Bad component values are rejected where they enter, naming the field and the value."""
import math

import numpy as np
import pytest

from popecs.ecs import ComponentValueError, Health, World
from popecs.loop import Game
from popecs.physics import Border, Gravity


@pytest.mark.parametrize("field,value,pattern", [
    ("radius", -1.0, r"radius must be > 0, got -1.0"),
    ("radius", 0, r"radius must be > 0"),
    ("mass", -2.0, r"mass must be > 0, got -2.0"),
    ("position", (math.nan, 0), r"position.x must be finite, got nan"),
    ("position", (0, math.inf), r"position.y must be finite, got inf"),
    ("velocity", (math.inf, 0), r"velocity.x must be finite"),
    ("bounciness", 1.5, r"bounciness must be in \[0, 1\], got 1.5"),
    ("bounciness", -0.1, r"bounciness must be in \[0, 1\]"),
    ("edge", "sticky", r"edge must be one of bounce, wrap, clamp, die, got 'sticky'"),
    ("position", "ab", r"position must be a pair"),
])
def test_spawn_rejects_bad_values(field, value, pattern):
    world = World()
    with pytest.raises(ComponentValueError, match=pattern):
        world.spawn(body={field: value})
    with pytest.raises(ComponentValueError, match=pattern):
        world.spawn_later(body={field: value})
    assert len(world.columns) == 0 and world.entities() == []


def test_handle_setters_reject_bad_values_and_keep_old():
    world = World()
    e = world.spawn(body=dict(position=(1, 2), radius=0.5))
    b = world.body(e)
    for attr, bad in [("radius", -1), ("mass", float("nan")), ("bounciness", 2.0), ("edge_x", "glue")]:
        with pytest.raises(ComponentValueError, match=attr.split("_")[0]):
            setattr(b, attr, bad)
    with pytest.raises(ComponentValueError, match=r"vel.x must be finite, got nan"):
        b.velocity.x = float("nan")
    with pytest.raises(ComponentValueError, match="pos"):
        b.position = (float("inf"), 0)
    assert b.radius == 0.5 and tuple(b.position) == (1.0, 2.0) and tuple(b.velocity) == (0.0, 0.0)


def test_bad_forces_border_health():
    with pytest.raises(ComponentValueError, match=r"Gravity\.direction must be a non-zero vector"):
        Gravity(25, (0, 0))
    with pytest.raises(ComponentValueError, match="Border needs xmax > xmin"):
        Border(5, 0, 1, 1)
    with pytest.raises(ComponentValueError, match=r"Health\.value must be >= 0"):
        Health(value=-1)
    world = World()
    with pytest.raises(ComponentValueError, match="unknown force 'wind'"):
        world.spawn(body=dict(forces=("wind",)))
    with pytest.raises(ComponentValueError, match="unknown column 'glow'"):
        world.spawn(body=dict(extra={"glow": 1.0}))


def test_extreme_values_never_spread_nan():
    world = World(border=Border(-1e3, -1e3, 1e3, 1e3))
    world.add_force("gravity", Gravity(1e300, (0.3, -1)))
    rng = np.random.default_rng(7)
    for i in range(300):
        world.spawn(body=dict(position=rng.uniform(-900, 900, 2), velocity=rng.normal(size=2) * 1e300,
                              radius=float(10.0 ** rng.uniform(-300, 2)), mass=float(10.0 ** rng.uniform(-300, 300)),
                              max_speed=[math.inf, 1e308, 0.0, 3.0][i % 4], bounciness=float(rng.uniform()),
                              edge=["bounce", "wrap", "clamp", "die"][i % 4], forces=("gravity",)))
    game = Game(world)
    with np.errstate(over="ignore", invalid="ignore"):
        for _ in range(100):
            game.step()
            for name in ("pos", "vel", "acc", "force_acc", "radius", "mass", "heading"):
                col = world.columns.column(name)
                assert not np.isnan(col).any(), name
            assert np.isfinite(world.columns.pos).all()


def test_overflowing_mass_and_bool_edges_are_named_errors():
    world = World()
    with pytest.raises(ComponentValueError, match=r"body.mass = density \* radius\*\*3"):
        world.spawn(body=dict(radius=1e200))
    with pytest.raises(ComponentValueError, match="edge must be one of"):
        world.spawn(body=dict(edge=True))


def test_stiff_drag_and_huge_speeds_stay_finite_and_clamped():
    from popecs.physics import Drag
    world = World(border=Border(-1e6, -1e6, 1e6, 1e6))
    world.add_force("drag", Drag(1e3, wind=(2.0, 0.0)))
    feather = world.spawn(body=dict(velocity=(50.0, 0.0), mass=1e-3, max_speed=math.inf, forces=("drag",)))
    rocket = world.spawn(body=dict(velocity=(1e200, 1e200), max_speed=3.0))
    Game(world).run_steps(300)
    assert world.body(feather).velocity.x == pytest.approx(2.0)  # relaxed to the wind, no blow-up
    assert world.body(rocket).speed == pytest.approx(3.0)     # clamped, not overflowed to zero
    assert np.isfinite(world.columns.pos).all() and np.isfinite(world.columns.vel).all()
