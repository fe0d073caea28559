"""Worms' rules: what the world configuration can't say.

- **Worms** are chains of ``segment`` bodies (``target = "chain"`` springs,
  the ``target_entity`` column). A segment whose chain target is gone (none,
  or deleted) is a **leader**: each step, before the forces, :class:`WormSystem`
  finds the leaders of all worms at once, clears their chain target and
  gives them the ``lead_force`` (seek the player) in place of the spring; the
  followers get the spring back. Leaders also wander: a sideways push that
  swings with time (each leader its own phase), added after the forces.
- **Shooting a segment** takes one side off its polygon (its count is the
  ``segment_sides`` column). Each side count is a composite look of one
  polygon part, added to the game's sprite book at start-up, and a segment's
  ``sprite_layer`` is the look of its count: every composite of a frame is one
  instanced draw, so all segments, whatever their sides, are drawn in one
  call (with the faces and the player). Below ``min_sides`` the segment dies, and
  the worm **splits** there: the segment behind it has lost its target, so
  the next step makes it the leader of the rest (the chain column is re-linked
  in bulk, with no walk along the worm).
- **Touching a segment** costs the player ``touch_damage`` health, on the
  first step of the touch and again while it lasts (Pop's "sensitive"
  player), with the player's safe-wait (0.75 s in world.toml) between hits.
- **Faces** flee the player and every ``blow_every`` seconds blow a food
  bubble at right angles to the line to the player (alternately to either
  side), of radius ``bubble_ratio`` times their own: bigger faces blow bigger
  bubbles. A shot grows a face by ``face_grow``; past ``face_pop`` it pops. A
  worm segment bumping a face shrinks it by ``face_shrink`` (not below
  ``face_min``).
- **Eating a bubble** scores ``round(bubble_points * r**2)``, ``r`` its radius.
- **Waves**: when fewer than ``worm_floor`` segments are left, a new worm of
  ``worm_length`` comes in at a corner far from the player.
- The player's colour cycles through the hues (``hue_speed`` turns a second).
"""
from __future__ import annotations

import colorsys
import math
from typing import Any

import numpy as np

from popecs.collisions.handlers import ContactEvents
from popecs.combat.system import Shot
from popecs.config.errors import ConfigError
from popecs.config.schema import Field
from popecs.ecs import priorities
from popecs.ecs.columns import ColumnSpec
from popecs.ecs.components import Counters, Health, Player, Score, tag
from popecs.ecs.system import System
from popecs.ecs.world import World
from popecs.events import emit
from popecs.physics.targets import TARGET_COLUMN, TARGET_COLUMN_SPEC, link_chain
from popecs.render.sprite_book import Composite, Part

Segment = tag("Segment")
Face = tag("Face")
Bubble = tag("Bubble")

#: each face's seconds until it blows its next bubble
RELOAD_COLUMN = "blow_in"
#: which side (+1 / -1) a face blows its next bubble to
SIDE_COLUMN = "blow_side"
#: each segment's polygon side count
SIDES_COLUMN = "segment_sides"
#: the game's running counters, kept in world.resources (saved, and part of the digest)
COUNTERS = "worms"
COUNTER_NAMES = ("eaten", "segments_shot", "segments_killed", "splits", "faces_popped", "worms_spawned", "touches")

RULES_SCHEMA = {
    "bubble_points": Field("nonneg", 100.0, doc="a bubble of radius r scores round(bubble_points * r**2)"),
    "touch_damage": Field("nonneg", 1.0, doc="health a worm segment takes from the player it touches"),
    "min_sides": Field("int", 3, low=1, high=64, doc="a segment shot below this many sides dies (Pop: 3)"),
    "start_sides": Field("int", 5, low=1, high=64, doc="the sides of a new segment's polygon"),
    "lead_force": Field("str", "worm_lead", doc="the force a worm's leader moves by (a [forces] name)"),
    "follow_force": Field("str", "worm_link", doc="the spring force a follower moves by (a [forces] name)"),
    "wander": Field("nonneg", 6.0, doc="a leader's sideways wander acceleration (world units / s**2)"),
    "wander_rate": Field("nonneg", 0.7, doc="how fast a leader's wander swings from side to side (radians / s)"),
    "leader_color": Field("color", [1.0, 0.45, 0.25, 1.0], doc="a worm leader's colour (RGBA)"),
    "follower_color": Field("color", [0.35, 0.85, 0.35, 1.0], doc="a following segment's colour (RGBA)"),
    "blow_every": Field("positive", 2.2, doc="seconds between a face's bubbles"),
    "bubble_speed": Field("nonneg", 3.0, doc="how fast a bubble leaves its face (world units / s)"),
    "bubble_ratio": Field("positive", 0.45, doc="a bubble's radius as a fraction of its face's"),
    "max_bubbles": Field("int", 30, low=0, high=100_000, doc="no face blows while this many bubbles are out"),
    "face_grow": Field("nonneg", 0.15, doc="how much a shot grows a face's radius"),
    "face_pop": Field("positive", 1.6, doc="a face grown past this radius pops"),
    "face_shrink": Field("nonneg", 0.1, doc="how much a worm segment bumping a face shrinks its radius"),
    "face_min": Field("positive", 0.4, doc="the smallest a face shrinks to"),
    "worm_floor": Field("int", 12, low=0, high=100_000, doc="a new worm comes in when fewer segments are left"),
    "worm_length": Field("int", 8, low=1, high=10_000, doc="segments in a worm that comes in"),
    "hue_speed": Field("nonneg", 0.4, doc="the player's colour cycles this many times a second"),
}


def counters(world: World) -> dict[str, int]:
    """The game's running counters (created on first use)."""
    found: dict[str, int] = world.resources.setdefault(COUNTERS, {})
    for name in COUNTER_NAMES:
        found.setdefault(name, 0)
    return found


def leader_rows(world: World, rows: np.ndarray) -> np.ndarray:
    """Which of the segment ``rows`` lead a worm: their chain target is none or gone (a bool per row)."""
    targets = world.columns.column(TARGET_COLUMN)[rows]
    found = world.rows_of(targets, missing=-1)
    lead: np.ndarray = (targets < 0) | (found < 0)
    pending = world.pending_delete_ids()
    if len(pending):
        lead |= np.isin(targets, pending)
    return lead


def worm_count(world: World) -> int:
    """How many worms there are (their leaders)."""
    rows = world.rows_with(Segment)
    return int(leader_rows(world, rows).sum()) if len(rows) else 0


class WormSystem(System):
    """Before the forces: leaders (chain target gone) seek, followers spring; colours; worms come in; faces blow."""

    priority = priorities.FORCES + 5

    def __init__(self, world: World, game: Any) -> None:
        super().__init__(world)
        self.game = game
        bits = world.force_bits
        rules = game.config.rules
        self.lead_mask = np.uint32(1 << bits[rules["lead_force"]])
        self.looks = side_looks(game)
        self.follow_mask = np.uint32(1 << bits[rules["follow_force"]])

    def process(self, dt: float) -> None:
        world, rules = self.world, self.game.config.rules
        cols = world.columns
        rows = world.rows_with(Segment)
        if len(rows):
            lead = leader_rows(world, rows)
            cols.column(TARGET_COLUMN)[rows[lead]] = -1  # the split: the rest of the worm has its own leader now
            masks = cols.column("forces")
            both = self.lead_mask | self.follow_mask
            masks[rows] = (masks[rows] & ~both) | np.where(lead, self.lead_mask, self.follow_mask)
            cols.color[rows] = np.where(lead[:, None], np.asarray(rules["leader_color"], np.float32),
                                        np.asarray(rules["follower_color"], np.float32))
            sides = cols.column(SIDES_COLUMN)[rows]
            cols.sprite_layer[rows] = self.looks[np.clip(sides, 0, len(self.looks) - 1)]
        if len(rows) < rules["worm_floor"] and not self.game.game_over:
            spawn_worm(self.game, rules["worm_length"])
        self._cycle_player_colour()
        blow_bubbles(self.game, dt)

    def _cycle_player_colour(self) -> None:
        world = self.world
        rows = world.rows_with(Player)
        if len(rows):
            hue = (world.time * self.game.config.rules["hue_speed"]) % 1.0
            world.columns.color[rows, :3] = colorsys.hsv_to_rgb(hue, 0.75, 1.0)


class WanderSystem(System):
    """After the forces: each leader gets a sideways push that swings with time (its own phase per entity)."""

    priority = priorities.FORCES - 5

    def __init__(self, world: World, game: Any) -> None:
        super().__init__(world)
        self.game = game

    def process(self, dt: float) -> None:
        world, rules = self.world, self.game.config.rules
        rows = world.rows_with(Segment)
        if not len(rows) or rules["wander"] == 0:
            return
        cols = world.columns
        rows = rows[cols.column(TARGET_COLUMN)[rows] < 0]
        vel = cols.vel[rows]
        speed = np.hypot(vel[:, 0], vel[:, 1])
        moving = speed > 1e-6
        ux = np.where(moving, vel[:, 0] / np.where(moving, speed, 1.0), 1.0)
        uy = np.where(moving, vel[:, 1] / np.where(moving, speed, 1.0), 0.0)
        phase = cols.entity[rows].astype(np.float64) * 2.399963  # the golden angle: neighbours out of step
        push = rules["wander"] * np.sin(world.time * rules["wander_rate"] * 2.0 + phase)
        cols.force_acc[rows, 0] += -uy * push
        cols.force_acc[rows, 1] += ux * push


def side_looks(game: Any) -> np.ndarray:
    """The sprite-book layer of each side count 0..start_sides: a composite of one polygon part of that many sides.

    Counts below 3 (a dying segment's last frame) show the triangle.
    """
    book = game.prefabs.sprite_book
    top = game.config.rules["start_sides"]
    layers = [book.add(Composite((Part("polygon", sides=max(k, 3)),))) for k in range(top + 1)]
    return np.asarray(layers, dtype=np.int16)


def spawn_worm(game: Any, length: int) -> np.ndarray:
    """A new worm of ``length`` segments at the corner farthest from the player, in a row; returns its ids."""
    world = game.world
    b = world.border
    player = game.player
    px, py = world.body(player).position if player is not None else (0.0, 0.0)
    margin = 2.0
    corners = np.array([[b.xmin + margin, b.ymin + margin], [b.xmax - margin, b.ymin + margin],
                        [b.xmin + margin, b.ymax - margin], [b.xmax - margin, b.ymax - margin]])
    far = corners[int(np.argmax(np.hypot(corners[:, 0] - px, corners[:, 1] - py)))]
    step = 0.9 * (1.0 if far[0] < 0 else -1.0)   # the tail trails along the wall, toward the middle
    positions = far + np.column_stack([np.arange(length) * step, np.zeros(length)])
    ids = game.prefabs.spawn_many("segment", positions, later=False)
    link_chain(world, ids)
    counters(world)["worms_spawned"] += 1
    return np.asarray(ids)


def blow_bubbles(game: Any, dt: float) -> None:
    """Every face whose reload ran out blows a bubble at right angles to the line to the player (bulk)."""
    world, rules = game.world, game.config.rules
    rows = world.rows_with(Face)
    if not len(rows):
        return
    cols = world.columns
    reload = cols.column(RELOAD_COLUMN)
    fresh = rows[np.isnan(reload[rows])]  # a face just come in: a random first wait and side (the world's RNG)
    if len(fresh):
        u = world.rng.random((len(fresh), 2))
        reload[fresh] = u[:, 0] * rules["blow_every"]
        cols.column(SIDE_COLUMN)[fresh] = np.where(u[:, 1] < 0.5, -1.0, 1.0)
    reload[rows] -= dt
    ready = rows[reload[rows] <= 0.0]
    player = game.player
    if not len(ready) or player is None:
        return
    reload[ready] += rules["blow_every"]
    room = rules["max_bubbles"] - len(world.rows_with(Bubble))
    ready = ready[:max(room, 0)]
    if not len(ready):
        return
    to_player = np.asarray(world.body(player).position, dtype=np.float64) - cols.pos[ready]
    dist = np.maximum(np.hypot(to_player[:, 0], to_player[:, 1]), 1e-9)
    side = cols.column(SIDE_COLUMN)[ready]
    cols.column(SIDE_COLUMN)[ready] = -side
    # (x, y) turned a right angle, to the face's side of the moment
    perp = np.column_stack([-to_player[:, 1], to_player[:, 0]]) / dist[:, None] * side[:, None]
    radius = rules["bubble_ratio"] * cols.radius[ready]
    positions = cols.pos[ready] + perp * (cols.radius[ready] + radius)[:, None]
    velocities = cols.vel[ready] * 0.0 + perp * rules["bubble_speed"]
    game.prefabs.spawn_many("bubble", positions, velocities, columns={"radius": radius})


def first_per(keys: np.ndarray) -> np.ndarray:
    """Indices of the first event of each distinct key (the events are in the collision system's order)."""
    _, first = np.unique(keys, return_index=True)
    return np.sort(first)


def setup(game: Any) -> None:
    """Register the columns, systems and collision rules."""
    rules, world = game.config.rules, game.world
    for key in ("lead_force", "follow_force"):
        if rules[key] not in game.config.forces:
            raise ConfigError(game.config.file, f"rules.{key}",
                              f"must name a force in [forces] ({', '.join(game.config.forces)}), got {rules[key]!r}")
    for key in ("leader_color", "follower_color"):
        if len(rules[key]) != 4:
            raise ConfigError(game.config.file, f"rules.{key}", f"must be an RGBA list of 4 numbers, got {rules[key]}")
    if "segment" not in game.config.prefabs or "bubble" not in game.config.prefabs:
        raise ConfigError(game.config.file, "prefabs", "Worms' rules need a \"segment\" and a \"bubble\" prefab")
    world.add_column(TARGET_COLUMN, TARGET_COLUMN_SPEC)
    world.add_column(RELOAD_COLUMN, ColumnSpec(np.float64, (), math.nan))
    world.add_column(SIDE_COLUMN, ColumnSpec(np.float64, (), 1.0))
    world.add_column(SIDES_COLUMN, ColumnSpec(np.int16, (), rules["start_sides"]))
    game.add_system(WormSystem(world, game))
    game.add_system(WanderSystem(world, game))
    min_sides = rules["min_sides"]

    def shots_hit_segments(world: World, events: ContactEvents) -> None:
        """Each shot takes one side off the first segment it hit; below min_sides the segment dies (a split)."""
        first = first_per(events.row_a)
        seg_rows = events.row_b[first]
        sides = world.columns.column(SIDES_COLUMN)
        np.subtract.at(sides, seg_rows, 1)  # two shots on one segment in a step take two sides
        hit = np.unique(seg_rows)
        dead = hit[sides[hit] < min_sides]
        c = counters(world)
        c["segments_shot"] += len(first)
        if len(dead):
            cols = world.columns
            dead_ids = cols.entity[dead].astype(np.int64)
            seg = world.rows_with(Segment)
            targets = cols.column(TARGET_COLUMN)
            behind = seg[np.isin(targets[seg], dead_ids)]          # the segments that followed the dead ones
            followed = np.isin(dead_ids, targets[behind])
            was_follower = world.rows_of(targets[dead], missing=-1) >= 0
            c["splits"] += int((followed & was_follower & (targets[dead] >= 0)).sum())
            targets[behind] = -1                                   # they lead the rest of their worms now
            c["segments_killed"] += len(dead)
            world.delete_rows_later(dead)
            emit(world, "explode", len(dead), cols.pos[dead])

    def shots_hit_faces(world: World, events: ContactEvents) -> None:
        """Each shot grows the face it hit; a face grown past face_pop pops."""
        first = first_per(events.row_a)
        face_rows = events.row_b[first]
        cols = world.columns
        np.add.at(cols.radius, face_rows, rules["face_grow"])
        hit = np.unique(face_rows)
        popped = hit[cols.radius[hit] > rules["face_pop"]]
        if len(popped):
            counters(world)["faces_popped"] += len(popped)
            world.delete_rows_later(popped)
            emit(world, "explode", len(popped), cols.pos[popped])

    def segments_bump_faces(world: World, events: ContactEvents) -> None:
        """Each worm segment that starts touching a face shrinks it."""
        cols = world.columns
        np.subtract.at(cols.radius, events.row_b, rules["face_shrink"])
        hit = np.unique(events.row_b)
        cols.radius[hit] = np.maximum(cols.radius[hit], rules["face_min"])

    def player_touches_segments(world: World, events: ContactEvents) -> None:
        """A segment touching the player takes health (one event per player: bounded by the players)."""
        for player in np.unique(events.entity_a).tolist():  # bounded by the players
            if world.component(player, Health).damage(rules["touch_damage"], world.time):
                counters(world)["touches"] += 1

    def player_eats_bubbles(world: World, events: ContactEvents) -> None:
        """Every bubble the player touched is eaten: round(bubble_points * r**2) points each."""
        cols = world.columns
        eaten = np.unique(events.row_b)
        points = np.rint(rules["bubble_points"] * cols.radius[eaten] ** 2).astype(np.int64)
        player = int(events.entity_a[0])
        world.component(player, Score).add(int(points.sum()), world.component(player, Health))
        world.component(player, Counters).bump("eaten", len(eaten))
        counters(world)["eaten"] += len(eaten)
        world.delete_rows_later(eaten)
        emit(world, "pickup", len(eaten), cols.pos[eaten])

    game.collisions.on(Shot, Segment, shots_hit_segments, bulk=True)
    game.collisions.on(Shot, Face, shots_hit_faces, bulk=True)
    game.collisions.on(Segment, Face, segments_bump_faces, bulk=True)
    game.collisions.on(Player, Segment, player_touches_segments, bulk=True)
    game.collisions.on(Player, Segment, player_touches_segments, phase="stay", bulk=True)  # Pop's sensitive player
    game.collisions.on(Player, Bubble, player_eats_bubbles, bulk=True)


def summary(game: Any) -> dict[str, Any]:
    """Worms' report fields: the worms alive and the running counters."""
    world = game.world
    out: dict[str, Any] = {"worms": worm_count(world), "segments": len(world.rows_with(Segment)),
                           "faces": len(world.rows_with(Face)), "bubbles": len(world.rows_with(Bubble))}
    out.update(counters(world))
    return out
