"""[collision] in a world.toml sets the collision response's options, checked like every other key."""
from __future__ import annotations

import pytest

from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import load_config

from test_config_errors import broken

LAYERS = 'layers = ["player", "ball", "hoop"]'


def test_the_solver_options_reach_the_collision_system(tmp_path):
    path = broken(tmp_path, LAYERS, LAYERS + '\nsolver = "jacobi"\nvelocity_iterations = 3\nposition_iterations = 4\n'
                  'rest_steps = 0.5\ncontact_margin = 0.02')
    game = ConfiguredGame(load_config(path))
    try:
        c = game.collisions
        assert (c.solver, c.velocity_iterations, c.position_iterations, c.rest_steps) == ("jacobi", 3, 4, 0.5)
        assert c.contact_margin == 0.0  # the one-pass response looks at touching pairs only
    finally:
        game.world.close()


def test_without_them_the_defaults_make_piles_rest(tmp_path):
    game = ConfiguredGame(load_config(broken(tmp_path, LAYERS, LAYERS)))
    try:
        c = game.collisions
        assert (c.solver, c.velocity_iterations, c.position_iterations, c.rest_steps, c.contact_margin) == (
            "iterated", 10, 10, 2.0, 0.05)
    finally:
        game.world.close()


@pytest.mark.parametrize("extra,key,expected", [
    ('solver = "gauss"', "collision.solver", "must be one of 'iterated', 'jacobi'"),
    ("velocity_iterations = 0", "collision.velocity_iterations", "must be at least 1"),
    ("position_iterations = 2.5", "collision.position_iterations", "must be an integer"),
    ("rest_steps = -1", "collision.rest_steps", "must be a finite number >= 0"),
    ("contact_margin = inf", "collision.contact_margin", "must be a finite number >= 0"),
])
def test_bad_options_name_the_key_and_what_was_expected(tmp_path, extra, key, expected):
    with pytest.raises(ConfigError) as info:
        load_config(broken(tmp_path, LAYERS, LAYERS + "\n" + extra))
    assert key in str(info.value) and expected in str(info.value), str(info.value)
