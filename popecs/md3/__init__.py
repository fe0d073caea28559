"""popecs.md3: a fast, strict-but-forgiving Quake III MD3 model library, with players, skins and animation.cfg.

Independent of any GL code. The main entry points::

    model = popecs.md3.load("lower.md3")           # MD3Model, MD3Error on bad input
    surface = model.surfaces[0]                      # MD3Surface: positions (F,V,3), normals, triangles
    popecs.md3.save(model, "copy.md3")
    player = popecs.md3.load_player("models/players/major")   # lower + upper + head, animation.cfg, skins
    pose = player.pose(legs_frames, legs_blend, torso_frames, torso_blend)   # N players' part transforms
"""
from __future__ import annotations

from popecs.md3.animations import (
    PLAYER_ANIMATIONS, TEAM_ARENA_ANIMATIONS, Animation, AnimationConfig, AnimationTable, load_animation_cfg,
    parse_animation_cfg,
)
from popecs.md3.builder import SurfaceSpec, build_model, build_surface, vertex_normals
from popecs.md3.errors import MD3Error, TextureError
from popecs.md3.model import MD3Model, MD3Surface
from popecs.md3.normals import decode_normals, encode_normals
from popecs.md3.player import MD3Player, PartTransforms, PlayerPose, lerp_tag, load_player, pose_players
from popecs.md3.reader import load, parse
from popecs.md3.skins import Skin, load_skin_file, parse_skin
from popecs.md3.textures import (
    find_texture, load_texture, load_texture_or_fallback, missing_texture, player_textures, surface_textures,
)
from popecs.md3.writer import save, to_bytes

__all__ = [
    "PLAYER_ANIMATIONS", "TEAM_ARENA_ANIMATIONS", "Animation", "AnimationConfig", "AnimationTable",
    "load_animation_cfg", "parse_animation_cfg", "SurfaceSpec", "build_model", "build_surface", "vertex_normals",
    "MD3Error", "TextureError", "MD3Model", "MD3Surface", "decode_normals", "encode_normals", "MD3Player",
    "PartTransforms", "PlayerPose", "lerp_tag", "load_player", "pose_players", "load", "parse", "Skin",
    "load_skin_file", "parse_skin", "find_texture", "load_texture", "load_texture_or_fallback", "missing_texture",
    "player_textures", "surface_textures", "save", "to_bytes",
]
