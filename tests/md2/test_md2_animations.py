"""Animation ranges derived from frame names, and the standard Quake II table."""
from __future__ import annotations

from popecs.md2 import DEFAULT_FPS, STANDARD_ANIMATIONS, animation_fps, derive_animations
from popecs.md2.animations import split_frame_name
import itertools


def names(prefix: str, numbers) -> list[str]:
    return [f"{prefix}{n}" for n in numbers]


def test_split_frame_name():
    assert split_frame_name("stand01") == ("stand", 1)
    assert split_frame_name("death308") == ("death", 308)
    assert split_frame_name("walk_12") == ("walk", 12)
    assert split_frame_name("skinref") == ("skinref", None)
    assert split_frame_name("") == ("", None)


def test_consecutive_prefixes():
    frames = names("stand", [f"{i:02d}" for i in range(1, 41)]) + names("run", range(1, 7))
    assert derive_animations(frames) == {"stand": (0, 39), "run": (40, 45)}


def test_hundreds_numbering_gives_whole_run_and_parts():
    frames = names("pain", [101, 102, 103, 104, 201, 202, 203, 204, 301, 302, 303, 304])
    anims = derive_animations(frames)
    assert anims == {"pain": (0, 11), "pain1": (0, 3), "pain2": (4, 7), "pain3": (8, 11)}


def test_plain_numbers_past_one_hundred_are_not_split():
    frames = names("idle", range(95, 120))
    assert derive_animations(frames) == {"idle": (0, 24)}


def test_letter_suffixes_and_lone_frames():
    frames = names("deatha", range(1, 4)) + names("deathb", range(0, 3)) + ["skinref"]
    assert derive_animations(frames) == {"deatha": (0, 2), "deathb": (3, 5), "skinref": (6, 6)}


def test_returning_prefix_and_unnamed_frames():
    frames = ["a1", "a2", "b1", "a3", "", "007"]
    assert derive_animations(frames) == {"a": (0, 1), "b": (2, 2), "a_2": (3, 3), "frames": (4, 5)}


def test_standard_table_and_fps():
    assert STANDARD_ANIMATIONS["stand"] == (0, 39, 9)
    assert STANDARD_ANIMATIONS["death_fallbackslow"] == (190, 197, 7)
    assert len(STANDARD_ANIMATIONS) == 20
    spans = sorted((a, b) for a, b, _ in STANDARD_ANIMATIONS.values())
    assert spans[0][0] == 0 and spans[-1][1] == 197
    assert all(b + 1 == c for (_, b), (c, _) in itertools.pairwise(spans))  # contiguous, no gaps
    assert animation_fps("run") == 10 and animation_fps("point") == 6
    assert animation_fps("crstnd") == 10 and animation_fps("crdeath") == 5  # names files use
    assert animation_fps("hover") == DEFAULT_FPS and animation_fps("hover", 12) == 12


def test_normal_table_is_the_packaged_data_file():
    from importlib import resources

    import numpy as np

    from popecs.md2 import NORMALS

    assert resources.files("popecs.md2").joinpath("anorms.txt").is_file()
    assert NORMALS.shape == (162, 3) and NORMALS.dtype == np.float32
    assert np.allclose(np.linalg.norm(NORMALS, axis=1), 1, atol=1e-4)
    assert np.allclose(NORMALS[0], [-0.525731, 0.0, 0.850651])
