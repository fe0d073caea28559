"""MD3 players in a configured game: load each distinct player once, index it, animate it.

:func:`md3_plugin` is called by :class:`~popecs.config.game.ConfiguredGame` and
does nothing unless some prefab's sprite is ``kind = "md3"``. Then it loads
every distinct (player folder, skin, weapon) once with
:func:`popecs.md3.load_player` into a :class:`PlayerEntry` (a
:class:`~popecs.render.md3_rig.PlayerRig` plus each surface's skin image),
gives each md3 prefab its player index in ``sprite_layer`` and its standing
animations, and adds the :class:`~popecs.render.md3_animation.MD3AnimationSystem`.
:func:`load_rig` is the same for one player outside a game (the CLI, tests).
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from popecs.render.md3_animation import TORSO_STATE, MD3AnimationSystem, add_md3_columns
from popecs.render.md3_rig import PlayerAnimation, PlayerAnimations, PlayerRig

if TYPE_CHECKING:
    from popecs.config.game import ConfiguredGame
    from popecs.render.md3_renderer import SkinImage


@dataclass
class PlayerEntry:
    """One loaded player: its rig, each part's surface -> skin image path (None: a checker), and its source."""

    rig: PlayerRig
    skins: dict[str, dict[str, Path | None]] = field(default_factory=dict)
    folder: str = ""
    skin: str = "default"
    weapon: str = ""

    def skin_images(self) -> dict[str, dict[str, SkinImage]]:
        """``skins`` typed as :meth:`MD3Renderer.upload_player` takes them."""
        return {part: dict(table) for part, table in self.skins.items()}


@dataclass
class MD3Players:
    """The players a game's sprites index (``sprite_layer``) and the system that animates them."""

    entries: list[PlayerEntry]
    system: MD3AnimationSystem


def player_animations(player: Any) -> PlayerAnimations:
    """The rig's animation table from an MD3Player's animation.cfg (legs frames already in lower.md3's numbering).

    Without an animation.cfg the player gets one looping animation per part over all its frames.
    """
    cfg = player.animations
    if cfg is None or not cfg.animations:
        last = min(player.lower.num_frames, player.upper.num_frames) - 1
        return PlayerAnimations([PlayerAnimation("BOTH_ALL", 0, max(last, 0), 10.0, True, "both")])
    from popecs.md3.animations import AnimationTable

    return PlayerAnimations([PlayerAnimation(a.name, int(a.first), int(a.last), float(a.fps), a.looping > 0, a.part)
                             for a in cfg.animations.values()], AnimationTable.from_config(cfg))


def load_rig(folder: str | os.PathLike[str], skin: str = "default",
             weapon: str | os.PathLike[str] | None = None) -> PlayerEntry:
    """Load the player in ``folder`` (MD3Error for a bad one) with its ``skin`` and an optional weapon .md3."""
    import popecs.md3 as md3
    from popecs.md3.textures import player_textures

    player = md3.load_player(folder, skin, weapon or None)
    root = Path(player.folder)
    rig = PlayerRig(player, player_animations(player), name=root.name)
    textures = player_textures(player)  # the skin's entry for each surface, else its own shader, as Quake III does
    skins = {part: {s.name: path for s, path in zip(model.surfaces, textures[part], strict=True)}
             for part, model in player.parts.items()}
    return PlayerEntry(rig, skins, str(root), skin, str(weapon or ""))


def md3_plugin(game: ConfiguredGame) -> MD3Players | None:
    """Load, index and animate the game's MD3 players; None when no prefab's sprite is ``kind = "md3"``."""
    wanted: dict[tuple[str, str, str], list[str]] = {}
    for name, p in game.config.prefabs.items():
        s = p["sprite"]
        if s and s["kind"] == "md3":
            wanted.setdefault((s["player"], s["skin"] or "default", s["weapon"]), []).append(name)
    if not wanted:
        return None
    world = game.world
    add_md3_columns(world)
    entries = []
    for index, ((folder, skin, weapon), prefabs) in enumerate(wanted.items()):  # bounded by the distinct players
        entry = load_rig(folder, skin, weapon or None)
        entries.append(entry)
        legs, torso = entry.rig.standing()
        for prefab in prefabs:
            game.prefabs.set_column(prefab, "sprite_layer", index)
            game.prefabs.set_column(prefab, "anim_state", legs)
            game.prefabs.set_column(prefab, TORSO_STATE, torso)
    system = game.add_system(MD3AnimationSystem(world, [e.rig.animations for e in entries]))
    return MD3Players(entries, system)
