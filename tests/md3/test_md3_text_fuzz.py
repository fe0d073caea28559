"""The text formats never fail on odd input: any animation.cfg, .skin or .shader text parses (with warnings)."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from popecs.md3 import AnimationTable, parse_animation_cfg, parse_skin
from popecs.md3.shaders import parse_shader_script

WORDS = st.sampled_from(["sex", "m", "headoffset", "footsteps", "fixedlegs", "LEGS_WALK", "TORSO_GESTURE",
                         "LEGS_WALKCR", "BOTH_DEATH1", "//", "/*", "*/", "{", "}", ",", "0", "1", "-5", "12", "3.5",
                         "99999999999999999999999", "-0", ".5", "map", "tag_head", "\n", "\t", " "])
TEXT = st.one_of(st.text(max_size=300), st.lists(WORDS, max_size=120).map(" ".join))


@settings(max_examples=300)
@given(TEXT)
def test_any_animation_cfg_text_parses(text):
    cfg = parse_animation_cfg(text)
    for a in cfg.animations.values():
        assert a.count >= 0 and a.fps > 0 and a.looping >= 0 and -2**31 < a.first < 2**31
    table = AnimationTable.from_config(cfg)
    if table.names:
        frames, blend = table.frames_at(np.arange(len(table.names)), np.full(len(table.names), 1.25))
        assert frames.shape == (len(table.names), 2) and np.isfinite(blend).all()


@settings(max_examples=200)
@given(TEXT)
def test_any_skin_or_shader_text_parses(text):
    skin = parse_skin(text)
    assert all(k == k.lower() for k in skin.surfaces)
    assert isinstance(parse_shader_script(text), dict)
