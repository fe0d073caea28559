"""animation.cfg: both layouts, Quake III's legs offset, reversed and fps-0 animations, Team Arena's copies,
and every real file read as ../shared/md3/README.md says."""
from __future__ import annotations

import re

import numpy as np
import pytest

from md3_testdata import PLAYERS, RAPH, SHARED, real_path, require_shared
from popecs.md3 import (
    PLAYER_ANIMATIONS, TEAM_ARENA_ANIMATIONS, AnimationTable, MD3Error, load, parse_animation_cfg,
)
from popecs.md3.animations import load_animation_cfg

WEAPON_SLOTS = ("IDLE", "LOWER", "RELOAD", "RAISE", *(f"ATTACK{i}" for i in range(1, 9)))


def positional(numbers: list[tuple[int, int, int, float]], header: str = "") -> str:
    lines = [header] + [f"{a}\t{b}\t{c}\t{d}\t\t// {name}" for (a, b, c, d), name in
                        zip(numbers, (*PLAYER_ANIMATIONS, *TEAM_ARENA_ANIMATIONS), strict=False)]
    return "\n".join(lines) + "\n"


def contiguous(count: int = 25) -> list[tuple[int, int, int, float]]:
    """Animations of 4 frames each, numbered in one run (as exporters write them)."""
    return [(4 * i, 4, 4 if i >= 13 else 0, 15) for i in range(count)]


def test_legs_are_offset_past_the_torso_only_animations():
    cfg = parse_animation_cfg(positional(contiguous(), "sex f\nheadoffset 1 2 3\nfootsteps boot\nfixedtorso\n"))
    assert cfg.layout == "positional" and cfg.warnings == [] and cfg.missing == []
    assert (cfg.sex, cfg.footsteps, cfg.headoffset) == ("f", "boot", (1, 2, 3))
    assert (cfg.fixedtorso, cfg.fixedlegs) == (True, False)
    # TORSO_GESTURE starts at 24, LEGS_WALKCR at 52: the legs skip the 28 frames of the 7 torso-only animations
    assert cfg.legs_skip == 52 - 24
    assert cfg["LEGS_WALKCR"].first == 24 and cfg["LEGS_TURN"].first == 4 * 24 - 28
    assert cfg["TORSO_STAND2"].first == 48 and cfg["BOTH_DEATH1"].first == 0  # the others are untouched
    assert cfg["LEGS_WALK"].part == "legs" and cfg["TORSO_ATTACK"].part == "torso" and cfg["BOTH_DEAD1"].part == "both"
    assert cfg.last_frames() == {"legs": 4 * 25 - 28 - 1, "torso": 51}
    # Team Arena's six are TORSO_GESTURE when the file lacks them
    assert cfg.copied == list(TEAM_ARENA_ANIMATIONS)
    assert all(cfg[n].first == cfg["TORSO_GESTURE"].first for n in TEAM_ARENA_ANIMATIONS)


def test_team_arena_animations_are_read_and_not_offset():
    cfg = parse_animation_cfg(positional(contiguous(31)))
    assert cfg.copied == [] and cfg["TORSO_NEGATIVE"].first == 4 * 30  # not a LEGS_ animation: no offset


def test_reversed_and_zero_fps():
    numbers = contiguous()
    numbers[14] = (56, -8, 8, 0)  # LEGS_WALK backwards at fps 0
    cfg = parse_animation_cfg(positional(numbers))
    walk = cfg["LEGS_WALK"]
    assert (walk.count, walk.reversed, walk.fps, walk.first, walk.last) == (8, True, 1.0, 56 - 28, 56 - 28 + 7)


def test_named_layout():
    text = """sex m
speed 320 // a Spearmint keyword
TORSO_GESTURE 10 5 0 20
BOTH_DEATH1 0 10 0 20
LEGS_WALKCR 20 4 4 10
LEGS_WALK 24 6 6 15
BOTH_LADDER_UP 30 2 2 30
"""
    cfg = parse_animation_cfg(text)
    assert cfg.layout == "named" and cfg.keywords == {"speed": ["320"]}
    assert cfg.legs_skip == 10 and cfg["LEGS_WALK"].first == 14 and cfg["BOTH_LADDER_UP"].first == 30
    assert cfg.extra == ["BOTH_LADDER_UP"] and "LEGS_TURN" in cfg.missing and "TORSO_GESTURE" not in cfg.missing


def test_forgiven_problems_become_warnings():
    text = positional(contiguous(24)) + "1 2\n"  # 24 animations then half of one
    cfg = parse_animation_cfg(text.replace("// TORSO_DROP", "// UPPER_DROP"))
    assert cfg.missing == ["LEGS_TURN"]
    assert any("comment names UPPER_DROP, the slot is TORSO_DROP" in w for w in cfg.warnings)
    assert any("2 number(s) left over" in w for w in cfg.warnings)
    assert any("1 animation(s) missing: LEGS_TURN" in w for w in cfg.warnings)
    cfg = parse_animation_cfg("headoffset a b c\nsex\n/* block\ncomment */" + positional(contiguous(26))[1:])
    assert cfg.headoffset is None and cfg.sex is None
    assert sum("ignored" in w for w in cfg.warnings) == 2 and cfg.copied == list(TEAM_ARENA_ANIMATIONS[1:])


def readme_cfg_lines() -> dict[str, str]:
    text = (require_shared() / "README.md").read_text()
    section = text.split("## animation.cfg as read by `parse_animation_cfg`", 1)[1].split("\n## ", 1)[0]
    return {m.group(1): m.group(2) for m in re.finditer(r"^- `([^`]+animation\.cfg)`: (.*)$", section, flags=re.M)}


def test_every_real_animation_cfg_reads_as_the_readme_says():
    lines = readme_cfg_lines()
    assert len(lines) == 6
    for relative, line in lines.items():
        cfg = load_animation_cfg(real_path(relative), WEAPON_SLOTS if "portalgun" in relative else None)
        read = len(cfg.animations) - len(cfg.copied)
        assert f"{cfg.layout}" in line and f"{read} animations" in line, relative
        assert f"sex {cfg.sex}" in line and f"footsteps {cfg.footsteps}" in line, relative
        assert f"headoffset {cfg.headoffset}" in line and f"legs_skip **{cfg.legs_skip}**" in line, relative
        assert (f"{len(cfg.warnings)} warnings" in line) == (len(cfg.warnings) > 1) or "missing" in line, relative
        if cfg.keywords:
            assert f"other keywords {cfg.keywords}" in line
        if cfg.missing:
            assert f"missing {cfg.missing}" in line and f"{len(cfg.extra)} extra names" in line
        last = cfg.last_frames()
        folder = (SHARED / relative).parent
        for part, model in (("legs", "lower"), ("torso", "upper")):
            if f"{model}.md3 has" in line or f"{model}.md3 not here" in line:
                assert f"last frame the cfg uses {last[part]}" in line.split(f"{model}.md3", 1)[1], (relative, part)
            if (folder / f"{model}.md3").is_file():
                frames = load(folder / f"{model}.md3").num_frames
                assert f"{model}.md3 has {frames} frames" in line
                assert last[part] < frames  # every animation fits its model
    bugger = load_animation_cfg(real_path("q3shafe+trepidation/game-media/pak1-ccdata/models/players/bugger/"
                                          "animation.cfg"))
    assert len(bugger.warnings) == 19
    assert bugger.warnings[0] == "line 10: comment names UPPER_GESTURE, the slot is TORSO_GESTURE"


@pytest.mark.parametrize("player", [*PLAYERS, "raph"])
def test_each_players_animations_fit_its_models(player):
    folder = real_path(PLAYERS.get(player, RAPH))
    cfg = load_animation_cfg(folder / "animation.cfg")
    legs = load(folder / "lower.md3").num_frames
    torso = load(folder / "upper.md3").num_frames if (folder / "upper.md3").is_file() else None
    assert cfg.check_frames(legs, torso) == []
    assert cfg.check_frames(cfg.last_frames()["legs"], None) != []  # and the check can fail


def table_of(*animations: tuple[str, int, int, int, float, bool]) -> AnimationTable:
    text = "\n".join(f"{name} {first} {-count if rev else count} {loop} {fps}"
                     for name, first, count, loop, fps, rev in animations)
    return AnimationTable.from_config(parse_animation_cfg(text))


def test_frames_at_plays_like_cg_runlerpframe():
    table = table_of(("BOTH_WALK", 10, 4, 4, 10, False), ("BOTH_DEATH", 0, 3, 0, 10, False),
                     ("BOTH_BACK", 5, 3, 3, 10, True), ("BOTH_IDLE", 0, 5, 2, 10, False))
    walk, death, back, idle = (table.index(n) for n in ("BOTH_WALK", "BOTH_DEATH", "BOTH_BACK", "BOTH_IDLE"))
    steps = np.arange(9)
    assert table.frame_of(np.full(9, walk), steps).tolist() == [10, 11, 12, 13, 10, 11, 12, 13, 10]  # loops
    assert table.frame_of(np.full(9, death), steps).tolist() == [0, 1, 2, 2, 2, 2, 2, 2, 2]  # holds the last
    assert table.frame_of(np.full(9, back), steps).tolist() == [7, 6, 5, 7, 6, 5, 7, 6, 5]  # backwards
    assert table.frame_of(np.full(9, idle), steps).tolist() == [0, 1, 2, 3, 4, 3, 4, 3, 4]  # loops its last 2
    ids = np.array([walk, walk, death, back])
    frames, blend = table.frames_at(ids, np.array([0.0, 0.35, 10.0, 0.15]))
    assert frames.tolist() == [[10, 11], [13, 10], [2, 2], [6, 5]]
    assert np.allclose(blend, [0.0, 0.5, 0.0, 0.5])
    with pytest.raises(MD3Error, match="no animation 'LEGS_FLY'"):
        table.index("LEGS_FLY")


def test_a_real_players_table_stays_inside_its_models():
    folder = real_path(PLAYERS["major"])
    cfg = load_animation_cfg(folder / "animation.cfg")
    legs_names = [n for n, a in cfg.animations.items() if a.part != "torso"]
    table = AnimationTable.from_config(cfg, legs_names)
    n = len(legs_names) * 50
    ids = np.repeat(np.arange(len(legs_names)), 50)
    frames, blend = table.frames_at(ids, np.tile(np.linspace(0, 20, 50), len(legs_names)))
    frames_in_lower = load(folder / "lower.md3").num_frames
    assert frames.shape == (n, 2) and frames.min() >= 0 and frames.max() < frames_in_lower
    assert ((blend >= 0) & (blend < 1)).all()
    with pytest.raises(MD3Error, match="has no NOPE"):
        AnimationTable.from_config(cfg, ["NOPE"])


def test_a_short_named_line_is_skipped_with_a_warning():
    cfg = parse_animation_cfg("LEGS_WALK 1 2 3\nTORSO_GESTURE 0 4 0 10\n")
    assert "LEGS_WALK" not in cfg and cfg["TORSO_GESTURE"].count == 4
    assert "line 1: LEGS_WALK needs four numbers (first, count, looping, fps), has 3 (ignored)" in cfg.warnings


def readme_players() -> list[list[str]]:
    text = (require_shared() / "README.md").read_text()
    section = text.split("## Players", 1)[1].split("\n## ", 1)[0]
    rows = [[c.strip() for c in line.strip().strip("|").split("|")] for line in section.splitlines()
            if line.startswith("| `")]
    return rows


def test_the_readmes_players_table_agrees():
    rows = readme_players()
    assert len(rows) == 5
    for path, _parts, _cfg, legs_rule, frames, tags in rows:
        folder = real_path(path.strip("`"))
        cfg = load_animation_cfg(folder / "animation.cfg")
        assert int(re.match(r"\**(\d+)", legs_rule).group(1)) == cfg.legs_skip, path
        if frames == "-":
            continue
        for part, want_frames, want_tags in zip(("lower", "upper", "head"), frames.split(" / "), tags.split(" / "),
                                                strict=True):
            if want_frames == "-":
                assert not (folder / f"{part}.md3").exists()
                continue
            model = load(folder / f"{part}.md3")
            assert model.num_frames == int(re.match(r"\**(\d+)", want_frames).group(1)), (path, part)
            assert model.tag_names == ([] if want_tags == "none" else want_tags.split(", ")), (path, part)
