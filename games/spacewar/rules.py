"""Spacewar's rules: what the world configuration can't say.

- A shot asteroid splits into two smaller ones (``split_factor`` times its
  radius, flying apart sideways at ``split_speed``), unless they would be
  smaller than ``min_radius``: then it just dies. Each kill scores by size
  (``asteroid_score``: big, middle, small) and a UFO kill ``ufo_score``.
  The shooting plugin deals the damage (every asteroid has 1 health, a UFO
  3); :class:`SpacewarSystem` sees the step's kills as the asteroids and
  UFOs queued for deletion, right after the shooting plugin.
- Waves: when no asteroid is left a fresh wave comes in, ``wave_growth``
  bigger (up to ``max_wave``), at least ``spawn_clearance`` from the ship;
  UFOs (spawner ``ufos``) come from wave ``ufo_first_wave`` on, one more at
  a time every ``ufo_per_waves`` waves, up to ``ufo_max``.
- An asteroid or UFO (and the sun, in the sun variant) touching the ship
  costs ``touch_damage`` health, with Pop's 0.3 s safe-wait; enemy shots
  hurt through the shooting plugin; health 0 ends the game (Enter restarts).
- A left click turns the ship to the cursor before it fires
  (:class:`ShipAimSystem`): Pop's shoot cursor.
- Asteroids spin (``spin``, each its own rate and way round, from its id).
- ``run_speed`` scales game time against real time (Pop's runspeed: the sun
  variant runs at 0.7).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from popecs.collisions.handlers import ContactEvents
from popecs.config.errors import ConfigError
from popecs.config.schema import Field
from popecs.config.spawners import PREFAB_COLUMN
from popecs.ecs import priorities
from popecs.ecs.components import Counters, Health, Player, Score, tag
from popecs.ecs.system import System
from popecs.ecs.world import World
from popecs.events import emit
from popecs.input.state import InputState

Asteroid = tag("Asteroid")
Ufo = tag("Ufo")
Sun = tag("Sun")

RULES_SCHEMA = {
    "first_wave": Field("int", 4, low=1, high=1000, doc="asteroids in the first wave"),
    "wave_growth": Field("int", 1, low=0, high=1000, doc="each wave has this many more asteroids than the last"),
    "max_wave": Field("int", 12, low=1, high=1000, doc="the most asteroids a wave starts with"),
    "split_factor": Field("positive", 0.65, high=0.99, doc="a shot asteroid's pieces have this times its radius"),
    "min_radius": Field("positive", 0.35, doc="pieces smaller than this are not made: the asteroid just dies"),
    "split_speed": Field("nonneg", 1.2, doc="speed the two pieces fly apart at, sideways to the parent's motion"),
    "split_speed_up": Field("positive", 1.25, doc="a piece's top speed is this times its parent's"),
    "asteroid_score": Field("any", [1, 2, 3], doc="points per asteroid killed, by generation: [first wave size, "
                                                  "its pieces, ...]; later generations score the last entry"),
    "ufo_score": Field("int", 5, low=0, doc="points per UFO killed"),
    "touch_damage": Field("nonneg", 1.0, doc="health an asteroid, UFO or sun touching the ship takes"),
    "ufo_first_wave": Field("int", 2, low=1, doc="the first wave with UFOs"),
    "ufo_per_waves": Field("int", 2, low=1, doc="one more UFO at a time every this many waves"),
    "ufo_max": Field("int", 3, low=0, high=1000, doc="the most UFOs at a time"),
    "spawn_clearance": Field("nonneg", 4.0, doc="a new wave's asteroids start at least this far from the ship "
                                                "(at most a quarter of the world's longer side)"),
    "spin": Field("vec2", [0.3, 1.2], low=0.0, doc="asteroids turn at a rate in this range, rad/s"),
    "start_speed": Field("vec2", [0.3, 1.0], low=0.0,
                         doc="a new wave's asteroids start at this fraction of their top speed (a range)"),
    "run_speed": Field("positive", 1.0, high=10.0, doc="game seconds per real second (Pop's runspeed)"),
    "game_over_message": Field("str", "Game over - press Enter to play again", doc="the HUD line at game over"),
}

#: where the wave number lives in world.resources (saved, and part of the digest)
WAVE = "spacewar_wave"
#: the player's counters (Counters), in the --json summary
COUNTERS = ("asteroids_shot", "splits", "ufos_shot", "waves_cleared")
#: the prefabs the rules need
ASTEROID, UFO = "asteroid", "ufo"


def _check(game: Any) -> None:
    """Refuse rules the game cannot keep, with the key and what was expected."""
    cfg, rules = game.config, game.config.rules
    scores = rules["asteroid_score"]
    if not (isinstance(scores, list) and scores and all(isinstance(s, int) and not isinstance(s, bool) and s >= 0
                                                        for s in scores)):
        raise ConfigError(cfg.file, "rules.asteroid_score", f"must be a non-empty list of whole numbers >= 0, "
                                                            f"got {scores!r}")
    for name in (ASTEROID, UFO):
        if name not in cfg.prefabs:
            raise ConfigError(cfg.file, f"prefabs.{name}", "is required: Spacewar's rules spawn and score it")
    if "ufos" not in cfg.spawners:
        raise ConfigError(cfg.file, "spawners.ufos", "is required: Spacewar's rules send the UFOs in from it")
    w = cfg.world
    if rules["spawn_clearance"] > max(w["width"], w["height"]) / 4:
        raise ConfigError(cfg.file, "rules.spawn_clearance",
                          f"must be at most a quarter of the world's longer side "
                          f"({max(w['width'], w['height']) / 4:g}), got {rules['spawn_clearance']:g}")
    if rules["min_radius"] > cfg.prefabs[ASTEROID]["radius"]:
        raise ConfigError(cfg.file, "rules.min_radius",
                          f"is larger than an asteroid ({cfg.prefabs[ASTEROID]['radius']:g}): no asteroid could exist")
    lo, hi = rules["spin"]
    if lo > hi:
        raise ConfigError(cfg.file, "rules.spin", f"must be [min, max] with min <= max, got {[lo, hi]!r}")


def wave_size(rules: dict[str, Any], wave: int) -> int:
    """How many asteroids wave ``wave`` (1, 2, ...) starts with."""
    return int(min(rules["first_wave"] + rules["wave_growth"] * (wave - 1), rules["max_wave"]))


def ufo_limit(rules: dict[str, Any], wave: int) -> int:
    """How many UFOs may be out at once in wave ``wave``."""
    if wave < rules["ufo_first_wave"]:
        return 0
    return int(min(rules["ufo_max"], 1 + (wave - rules["ufo_first_wave"]) // rules["ufo_per_waves"]))


def generation(rules: dict[str, Any], radius: np.ndarray, first_radius: float) -> np.ndarray:
    """How many splits made each asteroid of ``radius`` (0: a first-wave one), from its size."""
    ratio = np.maximum(np.asarray(radius, dtype=np.float64) / first_radius, 1e-12)
    gen: np.ndarray = np.maximum(np.rint(np.log(ratio) / math.log(rules["split_factor"])), 0).astype(np.int64)
    return gen


def wrapped(d: np.ndarray, size: np.ndarray) -> np.ndarray:
    """Displacements ``d`` the short way round a wrapping world of ``size`` (each axis in [-size/2, size/2))."""
    out: np.ndarray = np.remainder(d + size / 2, size) - size / 2
    return out


def player_position(world: World) -> np.ndarray | None:
    """The ship's position, or None when there is none."""
    player = world.first(Player)
    if player is None or not world.exists(player):
        return None
    return np.array(world.body(player).position, dtype=np.float64)


def place_wave(world: World, count: int, clearance: float, ship: np.ndarray | None) -> np.ndarray:
    """``count`` positions anywhere in the world, each at least ``clearance`` from ``ship`` (the short way round).

    A position drawn too near the ship is moved half the world along both
    axes: then its distance along the longer axis is at least half that
    side less ``clearance``, which is at least ``clearance`` (the rules
    check ``clearance`` is at most a quarter of the longer side).
    """
    b = world.border
    lo = np.array([b.xmin, b.ymin])
    size = np.array([b.xmax - b.xmin, b.ymax - b.ymin])
    pos: np.ndarray = lo + world.rng.random((count, 2)) * size
    if ship is not None and count:
        near = np.hypot(*wrapped(pos - ship, size).T) < clearance
        pos[near] = lo + np.remainder(pos[near] + size / 2 - lo, size)
    return pos


def spawn_wave(game: Any, wave: int, *, later: bool) -> None:
    """Wave ``wave``'s asteroids: far enough from the ship, in random directions, spinning; UFOs as the wave says."""
    world, rules = game.world, game.config.rules
    prefab = game.config.prefabs[ASTEROID]
    count = wave_size(rules, wave)
    pos = place_wave(world, count, rules["spawn_clearance"], player_position(world))
    u = world.rng.random((count, 3))
    angle = 2 * math.pi * u[:, 0]
    lo, hi = rules["start_speed"]
    speed = prefab["max_speed"] * (lo + (hi - lo) * u[:, 1])
    vel = np.column_stack([np.cos(angle), np.sin(angle)]) * speed[:, None]
    game.prefabs.spawn_many(ASTEROID, pos, vel, later=later, columns={"heading": 2 * math.pi * u[:, 2]})
    world.resources[WAVE] = int(wave)
    game.spawners.tune("ufos", rate=1.0 if ufo_limit(rules, wave) else 0.0,
                       max_alive=ufo_limit(rules, wave) / max(game.config.spawners["ufos"]["max_alive"], 1))


def split(game: Any, rows: np.ndarray) -> int:
    """The pieces of the asteroids at column ``rows`` (shot this step), made at the next flush; how many."""
    world, rules = game.world, game.config.rules
    cols = world.columns
    child_r = cols.radius[rows] * rules["split_factor"]
    keep = child_r >= rules["min_radius"] - 1e-12
    rows, child_r = rows[keep], child_r[keep]
    if not len(rows):
        return 0
    pos, vel = cols.pos[rows], cols.vel[rows]
    speed = np.hypot(vel[:, 0], vel[:, 1])
    # sideways to the parent's motion (a still parent: sideways to its heading)
    heading = np.where(speed > 1e-9, np.arctan2(vel[:, 1], vel[:, 0]), cols.heading[rows])
    side = np.column_stack([-np.sin(heading), np.cos(heading)])
    n = len(rows)
    # two pieces per parent, side by side just touching: parent k gives rows k and k + n
    c_pos = np.concatenate([pos + side * child_r[:, None], pos - side * child_r[:, None]])
    kick = rules["split_speed"] * side
    c_vel = np.concatenate([vel + kick, vel - kick])
    radius = np.concatenate([child_r, child_r])
    density = game.config.prefabs[ASTEROID]["density"]
    max_speed = np.concatenate([cols.max_speed[rows], cols.max_speed[rows]]) * rules["split_speed_up"]
    headings = np.concatenate([cols.heading[rows], cols.heading[rows] + math.pi / 3])
    b = world.border
    lo, size = np.array([b.xmin, b.ymin]), np.array([b.xmax - b.xmin, b.ymax - b.ymin])
    c_pos = lo + np.remainder(c_pos - lo, size)  # the world wraps
    game.prefabs.spawn_many(ASTEROID, c_pos, c_vel, later=True,
                            columns={"radius": radius, "mass": density * radius ** 3, "max_speed": max_speed,
                                     "heading": headings})
    return 2 * n


def spin_rates(rules: dict[str, Any], entities: np.ndarray) -> np.ndarray:
    """Each asteroid's turn rate, rad/s, from its entity id (so it needs no column and survives saves)."""
    lo, hi = rules["spin"]
    e = np.asarray(entities, dtype=np.int64)
    frac = np.remainder(e * 0.6180339887498949, 1.0)
    rates: np.ndarray = (lo + (hi - lo) * frac) * np.where(e % 2 == 0, 1.0, -1.0)
    return rates


class SpacewarSystem(System):
    """Right after the shooting plugin: split and score the shot asteroids, score UFOs, bring waves, spin rocks."""

    priority = priorities.RULES + 5  # after ArmedSystem (RULES + 10) has dealt the step's kills

    def __init__(self, world: World, game: Any) -> None:
        super().__init__(world)
        self.game = game
        names = game.prefabs.names
        self._asteroid, self._ufo = names.index(ASTEROID), names.index(UFO)

    def process(self, dt: float) -> None:
        game, world = self.game, self.world
        rules = game.config.rules
        cols = world.columns
        prefab = cols.column(PREFAB_COLUMN)
        rocks = np.flatnonzero(prefab == self._asteroid)
        ufos = np.flatnonzero(prefab == self._ufo)
        pending = world.pending_delete_ids()
        going = np.isin(cols.entity[rocks], pending) if len(pending) else np.zeros(len(rocks), bool)
        dead_rocks = self._killed(rocks[going])
        dead_ufos = self._killed(ufos[np.isin(cols.entity[ufos], pending)] if len(pending) else ufos[:0])
        pieces = split(game, dead_rocks) if len(dead_rocks) else 0
        player = game.player
        if player is not None and (len(dead_rocks) or len(dead_ufos)):
            scores = np.asarray(rules["asteroid_score"], dtype=np.int64)
            first_r = float(game.config.prefabs[ASTEROID]["radius"])
            gen = np.minimum(generation(rules, cols.radius[dead_rocks], first_r), len(scores) - 1)
            points = int(scores[gen].sum()) + rules["ufo_score"] * len(dead_ufos)
            score = world.try_component(player, Score)
            if score is not None and points:
                score.add(points, world.try_component(player, Health))
            counters = world.try_component(player, Counters)
            if counters is not None:
                counters.bump("asteroids_shot", len(dead_rocks))
                counters.bump("splits", int(pieces // 2))
                counters.bump("ufos_shot", len(dead_ufos))
        if len(rocks) - int(going.sum()) + pieces == 0 and not game.game_over:
            wave = int(world.resources.get(WAVE, 1)) + 1
            spawn_wave(game, wave, later=True)
            emit(world, "wave")
            if player is not None and (counters := world.try_component(player, Counters)) is not None:
                counters.bump("waves_cleared")
        alive = rocks[~going]
        if len(alive):
            cols.heading[alive] += spin_rates(rules, cols.entity[alive]) * dt


    def _killed(self, rows: np.ndarray) -> np.ndarray:
        """Those of ``rows`` (queued for deletion) that a shot killed (zero health), not removed otherwise."""
        if not len(rows):
            return rows
        world = self.world
        # bounded by this step's deletions of asteroids and UFOs
        dead = [(h := world.try_component(int(e), Health)) is not None and h.dead
                for e in world.columns.entity[rows].tolist()]
        out: np.ndarray = rows[np.asarray(dead, dtype=bool)]
        return out


class ShipAimSystem(System):
    """Pop's shoot cursor: while the left button is held over the window, the ship faces the cursor.

    After the listeners (which turn it by the keys) and before the shooting
    plugin fires along the heading (``fire`` is bound to the left button too).
    """

    priority = priorities.LISTENERS - 10

    def process(self, dt: float) -> None:
        world = self.world
        state = InputState.of(world)
        mouse = state.mouse
        if mouse is None or not state.is_down("mouse_left"):
            return
        rows = world.rows_of(world.ids_with(Player), missing=-1)
        rows = rows[rows >= 0]
        if not len(rows):
            return
        cols = world.columns
        d = np.asarray(mouse, dtype=np.float64) - cols.pos[rows]
        aim = np.hypot(d[:, 0], d[:, 1]) > 1e-9
        cols.heading[rows[aim]] = np.arctan2(d[aim, 1], d[aim, 0])


def setup(game: Any) -> None:
    """Check the rules, set the run speed, and register the touch rules and the systems."""
    _check(game)
    rules = game.config.rules
    game.clock.speed = float(rules["run_speed"])
    game.add_system(SpacewarSystem(game.world, game))
    game.add_system(ShipAimSystem(game.world))

    def touches_hurt(world: World, events: ContactEvents) -> None:
        """Each body that started touching the ship this step hurts it (Pop's safe-wait keeps one hit in 0.3 s)."""
        # one event per asteroid, UFO or sun on the ship this step: bounded by the bodies around the ship
        for ship in events.entity_a.tolist():
            world.component(ship, Health).damage(rules["touch_damage"], world.time)

    game.collisions.on(Player, Asteroid, touches_hurt, bulk=True)
    game.collisions.on(Player, Ufo, touches_hurt, bulk=True)
    if any("Sun" in p["tags"] for p in game.config.prefabs.values()):
        game.collisions.on(Player, Sun, touches_hurt, bulk=True)


def populate(game: Any) -> None:
    """After (re)start: the first wave."""
    spawn_wave(game, 1, later=False)


def summary(game: Any) -> dict[str, Any]:
    """Spacewar's report fields: the wave, asteroids alive, and the kill counters."""
    player = game.player
    counters = game.world.try_component(player, Counters) if player is not None else None
    out: dict[str, Any] = {"wave": int(game.world.resources.get(WAVE, 1)),
                           "asteroids": int(game.spawners.alive(ASTEROID)),
                           "ufos_alive": int(game.spawners.alive(UFO))}
    for key in COUNTERS:
        out[key] = int(counters[key]) if counters is not None else 0
    return out
