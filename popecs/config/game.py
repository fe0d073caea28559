"""ConfiguredGame: a Game built from a world configuration, with Pop's game-over and restart.

Pop's cGame owned the border, critters, player, collider and viewer, seeded
the critters and reported status; a ConfiguredGame does the same from a
:class:`~popecs.config.loader.GameConfig`, then hands the rules module its
hooks: ``setup(game)`` once (register collision handlers, add systems),
``populate(game)`` after every (re)start, ``summary(game)`` for reports.
"""
from __future__ import annotations

import logging
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from popecs.audio.player import game_sound
from popecs.collisions.system import collision_plugin
from popecs.config.loader import GameConfig, check_collision_rules, load_config
from popecs.config.prefabs import Prefabs
from popecs.config.spawners import PREFAB_COLUMN, SpawnerSystem
from popecs.ecs import priorities
from popecs.ecs.columns import ColumnSpec
from popecs.ecs.components import Counters, Health, Player, Score
from popecs.ecs.persist import dumps, loads, state_digest
from popecs.ecs.system import System
from popecs.ecs.world import World
from popecs.ecs.worlds import worlds_of
from popecs.input.plugin import input_plugin
from popecs.input.state import InputState
from popecs.loop.game import Game
from popecs.physics.border import Border, WorldShape
from popecs.physics.forces import FORCE_TYPES
from popecs.physics.targets import link_chain
from popecs.render.animation import AnimationSet
from popecs.render.animation_system import MD2AnimationSystem
from popecs.render.components import add_sprite_columns

if TYPE_CHECKING:
    from popecs.combat.system import ArmedSystem

log = logging.getLogger("popecs.config")


class GameStateSystem(System):
    """Pop's game flow inside the step: game over at the player's zero health, restart on the restart action."""

    priority = priorities.RULES - 20

    def __init__(self, world: World, game: ConfiguredGame) -> None:
        super().__init__(world)
        self.game = game

    def process(self, dt: float) -> None:
        game = self.game
        batch = self.world.batch
        if batch is not None:  # a batch of worlds: each world's game over (its restart is the batch's reset)
            over = batch.get(("game_over",), False).astype(bool) | player_dead(self.world)
            batch.put(("game_over",), over, bool)
            return
        state = InputState.of(self.world)
        if game.game_over and state.pressed("restart"):
            game.restart()
            return
        health = game.player_health()
        if not game.game_over and health is not None and health.dead:
            game.game_over = True
            game.message = game.config.rules.get("game_over_message", "") or "Game over - press Enter to play again"


def player_dead(world: World) -> np.ndarray:
    """Whether each world's player is at zero health (False where a world has no player or no Health)."""
    return worlds_of(world).player_values(Health, "value", np.inf) <= 0


class ConfiguredGame(Game):
    """A Game made from a world configuration: prefabs, spawners, collisions, input, animation and rules."""

    def __init__(self, config: GameConfig | str | Path, *, seed: int | None = None, input_source: Any = None) -> None:
        if not isinstance(config, GameConfig):
            config = load_config(config)
        self.config = config
        g, w = config.game, config.world
        world = World(name=f"{g['name']}-{id(self)}", seed=g["seed"] if seed is None else seed,
                      border=Border.sized(w["width"], w["height"], tuple(w["origin"])),
                      shape=WorldShape.parse(w["shape"]))
        add_sprite_columns(world)
        world.add_column(PREFAB_COLUMN, ColumnSpec(np.int16, (), -1))
        for name, table in config.forces.items():
            params = {k: tuple(v) if isinstance(v, list) else v for k, v in table.items() if k != "type"}
            world.add_force(name, FORCE_TYPES[table["type"]](**params))
        super().__init__(world, step=g["step"], max_frame=g["max_frame"])
        self.prefabs = Prefabs(config, world)
        self.collisions = self.add_system(collision_plugin(world, **config.collision))  # [collision] options
        self.input = input_plugin(self, input_source)
        self.spawners = self.add_system(SpawnerSystem(world, config.spawners, self.prefabs))
        self.add_system(GameStateSystem(world, self))
        self.events, self.sound = game_sound(self)  # [events] and [sounds]; both None without them
        self.combat: ArmedSystem | None = None  # the ArmedSystem, when some prefab is armed (popecs.combat)
        if any(p.get("weapons") for p in config.prefabs.values()):
            from popecs.combat.config import combat_plugin
            self.combat = combat_plugin(self)
        self.models = self._load_models()
        self.animation = self.add_system(MD2AnimationSystem(world, [AnimationSet.for_model(m) for m in self.models]))
        from popecs.render.md3_plugin import md3_plugin
        self.md3 = md3_plugin(self)  # the MD3 players and their animation system; None unless a sprite is md3
        self.rules = config.rules_module
        if self.rules is not None and hasattr(self.rules, "setup"):
            self.rules.setup(self)
        self.check_collision_rules()
        self.populate()

    @classmethod
    def from_file(cls, path: str | Path, **kwargs: Any) -> ConfiguredGame:
        """Load the configuration at ``path`` and build its game."""
        return cls(load_config(path), **kwargs)

    def check_collision_rules(self) -> list[str]:
        """Refuse collision rules whose two kinds can never touch (ConfigError); warn about unchecked ones.

        Run once the rules' ``setup`` has registered its handlers; run it
        again after registering more. Returns the warnings (also logged).
        """
        warnings = check_collision_rules(self.config, self.collisions.rules)
        for line in warnings:
            log.warning(line)
        return warnings

    def prefab_rows(self, name: str) -> np.ndarray:
        """The column rows of every live entity made from prefab ``name``, as an index array.

        For systems that work on whole columns: ``cols.acc[game.prefab_rows("enemy")] = ...``
        touches every enemy at once, with no per-entity loop. Rows change when
        entities are deleted, so ask again each step rather than keeping them.
        """
        names = self.prefabs.names
        if name not in names:
            raise KeyError(f"unknown prefab {name!r}; {self.config.file} declares: {', '.join(names)}")
        return np.flatnonzero(self.world.columns.column(PREFAB_COLUMN) == names.index(name))

    # -- content --------------------------------------------------------------
    def _load_models(self) -> list[Any]:
        from popecs.md2 import load
        return [load(path) for path in self.prefabs.model_index]

    # -- the game's life ------------------------------------------------------
    def populate(self) -> None:
        """Spawn the configuration's ``[[spawn]]`` entries and spawners' start counts, then the rules' own."""
        before: list[int] = []  # the entity the previous entry made last: a chain's first link targets it
        for entry in self.config.spawn:
            (x, y), (dx, dy) = entry["position"], entry.get("spacing", (0.0, 0.0))
            made: list[Any] = []
            for i in range(entry["count"]):
                vel = tuple(entry["velocity"]) if entry["velocity"] is not None else None
                made.append(self.prefabs.spawn(entry["prefab"], (x + i * dx, y + i * dy), vel))
            if entry.get("chain"):
                link_chain(self.world, before + made)  # each one targets the one before it (target = "chain")
            before = made[-1:] or before
        self.spawners.populate()
        if self.rules is not None and hasattr(self.rules, "populate"):
            self.rules.populate(self)

    # -- game flow (kept in world.resources: saved, and part of the digest) -----
    @property
    def message(self) -> str:
        """The status message shown mid-screen (game over ...), empty for none."""
        return str(self.world.resources.get("message", ""))

    @message.setter
    def message(self, text: str) -> None:
        self.world.resources["message"] = str(text)

    @property
    def restarts(self) -> int:
        """How many times the game was restarted."""
        return int(self.world.resources.get("restarts", 0))

    def restart(self) -> None:
        """Start over (Pop: Enter after game over): a fresh world from the configuration, a new seed.

        The clock and step count run on (recordings and replays stay step-aligned),
        and the keys held now stay held.
        """
        w = self.world
        keep = {"input": w.resources.get("input", {}), "restarts": self.restarts + 1}
        clock = (w.time, w.step_count)
        w.reset(seed=w.seed + 1)
        w.time, w.step_count = clock
        w.resources.update(keep)
        self.populate()

    @property
    def player(self) -> int | None:
        """The player entity (lowest id with Player), or None (from the cached index: no scan of the entities)."""
        return self.world.first(Player)

    def player_health(self) -> Health | None:
        """The player's Health component, if any."""
        p = self.player
        return None if p is None else self.world.try_component(p, Health)

    def summary(self, digest: bool = True) -> dict[str, Any]:
        """A JSON-ready report of the run: :meth:`status` plus (``digest``) the state digest.

        The digest hashes the whole state (seconds at a million bodies): the
        command line asks for it only when it prints the JSON summary.
        """
        out = self.status()
        if digest:
            out["state_digest"] = state_digest(self.world)
        return out

    def status(self) -> dict[str, Any]:
        """Cheap per-frame figures (score, health, counters, game over), for the HUD and reports."""
        p = self.player
        score = self.world.try_component(p, Score) if p is not None else None
        counters = self.world.try_component(p, Counters) if p is not None else None
        health = self.player_health()
        out: dict[str, Any] = {
            "game": self.config.game["name"],
            "steps": self.world.step_count,
            "time": round(self.world.time, 6),
            "score": score.value if score else 0,
            "health": health.value if health else None,
            "game_over": self.game_over,
            "restarts": self.restarts,
            "entities": self.world.entity_count(),
        }
        if p is not None and self.world.exists(p):
            x, y = self.world.body(p).position
            out["player"] = [round(x, 6), round(y, 6)]
        if self.combat is not None:  # shooting's running totals: shots, hits, kills, stopped (HUD fields too)
            totals = self.world.resources.get("combat", {})
            out.update({k: int(totals.get(k, 0)) for k in ("shots", "hits", "kills", "stopped")})
        if counters is not None:
            out.update({k: int(v) for k, v in sorted(counters.values.items())})
        if self.rules is not None and hasattr(self.rules, "summary"):
            out.update(self.rules.summary(self))
        return out

    # -- save / load ----------------------------------------------------------
    def save_bytes(self) -> bytes:
        """The whole game as save-file bytes."""
        return dumps(self.world, game=self.config.game["name"])

    def save(self, path: str | Path) -> None:
        """Save the game to ``path``."""
        Path(path).write_bytes(self.save_bytes())

    def load(self, path: str | Path) -> None:
        """Load a save made by :meth:`save` for this game (SaveFileError otherwise, the game untouched)."""
        from popecs.ecs.persist import load
        load(self.world, path, game=self.config.game["name"])

    def load_bytes(self, data: bytes) -> None:
        """Load save-file bytes made by :meth:`save_bytes`."""
        loads(self.world, data, game=self.config.game["name"])
