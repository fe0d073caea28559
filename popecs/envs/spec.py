"""What an environment observes, presses and is rewarded for, in bulk: functions over the rows of K worlds.

:class:`EnvSettings` is a game's ``[env]`` table resolved against its
configuration (which prefabs are observed, which actions the agent has,
which status fields the reward weighs). The functions below work on whole
arrays, for any number of worlds K at once, so one environment (K = 1) and
a batch of K worlds sharing one set of columns use the same code:

- :func:`observe` ``(settings, bodies, player_rows, health) -> (K, D)``:
  every world's observation vector, from the body columns of all worlds
  (:class:`Bodies`: one row per body with its world index), each world's
  player row and health fraction;
- :func:`reward` ``(settings, before, after, game_over) -> (K,)``: the
  weighted change of the tracked status fields (``(K, R)`` arrays, in the
  order of :attr:`EnvSettings.reward_fields`);
- :func:`episode_end` ``(settings, game_over, frames) -> (terminated, truncated)``;
- :func:`action_masks` ``(settings, actions) -> (K, n)``: which of the
  settings' actions each world's env action presses.

The one-world helpers (:func:`bodies_of`, :func:`player_rows_of`,
:func:`health_of`, :func:`tracked_of`) read a :class:`ConfiguredGame` into
those arrays (K = 1); a batch reads its own columns into the same shapes.
Nothing here imports Gymnasium; no per-body Python loop runs per step.
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from popecs.config.env_table import MAX_DISCRETE_ACTIONS
from popecs.config.errors import ConfigError
from popecs.config.spawners import PREFAB_COLUMN
from popecs.ecs.components import Health, Score

if TYPE_CHECKING:
    from popecs.config.game import ConfiguredGame
    from popecs.config.loader import GameConfig

#: width of each player feature in the observation vector
PLAYER_WIDTH = {"position": 2, "velocity": 2, "heading": 2, "health": 1}
#: width of each body feature (``kind`` is one slot per observed prefab)
BODY_WIDTH = {"offset": 2, "velocity": 2, "radius": 1}
#: listener types whose actions are fixed (no ``*_action`` settings): the actions they read
LISTENER_ACTIONS = {"arrow": ("left", "right", "up", "down"), "scooter": ("left", "right", "up", "down"),
                    "cursor": ()}
#: status fields read straight from the player's components (the others come from ``game.status()``)
FAST_FIELDS = ("score", "health")


@dataclass(frozen=True)
class EnvSettings:
    """A game's ``[env]`` table, resolved: the layout of its observation, its actions and its reward.

    Build it with :meth:`from_config`; ``overrides`` (the keyword options of
    :func:`popecs.envs.make`) replace keys of the table and are checked the
    same way.
    """

    observation: str
    player: tuple[str, ...]
    bodies: tuple[str, ...]
    nearest: int
    kinds: tuple[str, ...]          # observed prefabs, in one-hot order
    kind_index: tuple[int, ...]     # their indices in the configuration's prefabs (the prefab column's values)
    prefab_count: int               # how many prefabs the configuration has
    sight: float
    position_scale: float
    velocity_scale: float
    clip: float
    pixels: tuple[int, int]
    render_size: tuple[int, int]
    actions: tuple[str, ...]
    action_space: str
    frame_skip: int
    max_frames: int
    reward_weights: tuple[float, ...]
    reward_fields: tuple[str, ...]
    alive_reward: float
    origin: tuple[float, float]     # the world border's lower-left corner
    size: tuple[float, float]       # and its width and height
    wrap: tuple[bool, bool]         # whether the player's edges wrap (offsets go the short way round)

    @classmethod
    def from_config(cls, cfg: GameConfig, overrides: dict[str, Any] | None = None) -> EnvSettings:
        """Resolve ``cfg.env`` (plus ``overrides``) against the configuration; ConfigError on a bad value."""
        from popecs.config.env_table import check_env_table

        table = dict(cfg.env)
        if overrides:
            raw = {k: list(v) if isinstance(v, tuple) else v for k, v in {**table, **overrides}.items()}
            table = check_env_table(raw, cfg, where="env (with make()'s options)")
        players = [name for name, p in cfg.prefabs.items() if "Player" in p["tags"]]
        kinds = tuple(table["kinds"]) or tuple(name for name in cfg.prefabs if name not in players)
        names = list(cfg.prefabs)
        actions = tuple(table["actions"]) or default_actions(cfg)
        if not actions:
            raise ConfigError(cfg.file, "env.actions", "the player's listener reads no actions an agent can press "
                              "(a cursor, or no player); list them: [env] actions = [\"left\", ...]")
        if table["action_space"] == "discrete" and len(actions) > MAX_DISCRETE_ACTIONS:
            raise ConfigError(cfg.file, "env.actions", f"{len(actions)} actions ({', '.join(actions)}) are too many "
                              f"for a discrete action space (at most {MAX_DISCRETE_ACTIONS}); set [env] actions, or "
                              "action_space = \"multibinary\"")
        edge = cfg.prefabs[players[0]]["edge"] if players else "bounce"
        edges = (edge, edge) if isinstance(edge, str) else tuple(edge)
        w = cfg.world
        reward = table["reward"]
        return cls(
            observation=table["observation"], player=tuple(f for f in PLAYER_WIDTH if f in table["player"]),
            bodies=tuple(f for f in (*BODY_WIDTH, "kind") if f in table["bodies"]), nearest=int(table["nearest"]),
            kinds=kinds, kind_index=tuple(names.index(k) for k in kinds), prefab_count=len(names),
            sight=float(table["sight"]),
            position_scale=float(table["position_scale"]), velocity_scale=float(table["velocity_scale"]),
            clip=float(table["clip"]), pixels=(int(table["pixels"][0]), int(table["pixels"][1])),
            render_size=(int(table["render_size"][0]), int(table["render_size"][1])),
            actions=actions, action_space=table["action_space"], frame_skip=int(table["frame_skip"]),
            max_frames=int(table["max_frames"]), reward_fields=tuple(reward),
            reward_weights=tuple(float(v) for v in reward.values()), alive_reward=float(table["alive_reward"]),
            origin=(float(w["origin"][0]), float(w["origin"][1])), size=(float(w["width"]), float(w["height"])),
            wrap=(edges[0] == "wrap", edges[-1] == "wrap"))

    # -- derived arrays (made once per settings) ------------------------------------
    @cached_property
    def center(self) -> np.ndarray:
        """The world border's centre."""
        return np.array(self.origin) + 0.5 * np.array(self.size)

    @cached_property
    def half_size(self) -> np.ndarray:
        """Half the world border's width and height."""
        return 0.5 * np.array(self.size)

    @cached_property
    def kind_table(self) -> np.ndarray:
        """Prefab index -> one-hot slot (-1: not observed); index -1 (a body of no prefab) is the last entry."""
        table = np.full(self.prefab_count + 1, -1, np.int64)
        table[list(self.kind_index)] = np.arange(len(self.kind_index))
        table[-1] = -1
        return table

    @cached_property
    def body_columns(self) -> tuple[int, int, int, int]:
        """Where offset, velocity, radius and kind start inside a body slot (-1: not observed)."""
        starts, col = {}, 1
        for f in self.bodies:
            starts[f] = col
            col += BODY_WIDTH.get(f, len(self.kinds))
        return (starts.get("offset", -1), starts.get("velocity", -1), starts.get("radius", -1),
                starts.get("kind", -1))

    # -- sizes ------------------------------------------------------------------
    @cached_property
    def player_width(self) -> int:
        """How many numbers the player's features take."""
        return sum(PLAYER_WIDTH[f] for f in self.player)

    @cached_property
    def body_width(self) -> int:
        """How many numbers one near body takes (its present flag included)."""
        return 1 + sum(BODY_WIDTH.get(f, len(self.kinds)) for f in self.bodies)

    @cached_property
    def size_of_observation(self) -> int:
        """D, the length of the observation vector."""
        return self.player_width + self.nearest * self.body_width

    @cached_property
    def action_count(self) -> int:
        """How many discrete actions there are (every combination of :attr:`actions`)."""
        return 1 << len(self.actions)

    def feature_names(self) -> list[str]:
        """A name for each number of the observation vector (``player.velocity.x``, ``body3.kind.ball`` ...)."""
        axes = {"position": ("x", "y"), "velocity": ("x", "y"), "heading": ("cos", "sin"), "health": ("",),
                "offset": ("x", "y"), "radius": ("",)}
        out = [f"player.{f}" + (f".{a}" if a else "") for f in self.player for a in axes[f]]
        for i in range(self.nearest):
            out.append(f"body{i}.present")
            for f in self.bodies:
                out += [f"body{i}.{f}" + (f".{a}" if a else "") for a in (self.kinds if f == "kind" else axes[f])]
        return out

    def replace(self, **changes: Any) -> EnvSettings:
        """A copy with some fields changed."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return EnvSettings(**values)


def default_actions(cfg: GameConfig) -> tuple[str, ...]:
    """The actions an agent presses when ``[env].actions`` is empty: the player's listener's, fire, the game's own.

    A listener with ``*_action`` settings (hopper, car, spaceship) gives
    those actions (a hopper's first hop action only: they all hop alike);
    arrow and scooter listeners read left, right, up and down. Armed players
    add their weapons' fire actions; ``[input].actions`` are added last.
    """
    from popecs.input.listeners import listener_from_config

    found: list[str] = []
    for p in cfg.prefabs.values():
        if "Player" not in p["tags"]:
            continue
        if p["listener"]:
            kind = str(p["listener"]["type"]).lower()
            if kind in LISTENER_ACTIONS:
                found += LISTENER_ACTIONS[kind]
            else:
                listener = listener_from_config(p["listener"])
                for f in fields(listener):
                    value = getattr(listener, f.name)
                    if f.name.endswith("_action") and isinstance(value, str):
                        found.append(value)
                    elif f.name.endswith("_actions"):
                        found += [value] if isinstance(value, str) else list(value)[:1]
        for weapon in p.get("weapons") or ():
            if not weapon.get("auto") and weapon.get("fire"):
                found.append(str(weapon["fire"]))
    found += cfg.extra_actions
    return tuple(dict.fromkeys(found))


# -- the columns of K worlds ----------------------------------------------------
@dataclass(frozen=True)
class Bodies:
    """The body columns :func:`observe` reads: one row per body of any of K worlds, with its world index.

    ``world[i]`` is the index (0 .. K-1) of the world row ``i`` belongs to;
    rows of no world (``world < 0``) are ignored. ``prefab`` holds each
    row's index in the configuration's prefabs (-1: made by no prefab).
    """

    pos: np.ndarray      # (N, 2)
    vel: np.ndarray      # (N, 2)
    heading: np.ndarray  # (N,)
    radius: np.ndarray   # (N,)
    prefab: np.ndarray   # (N,) int
    world: np.ndarray    # (N,) int


def bodies_of(game: ConfiguredGame) -> Bodies:
    """The live rows of one game's world as :class:`Bodies` (every row in world 0); views, not copies."""
    cols = game.world.columns
    n = len(cols)
    return Bodies(cols.pos, cols.vel, cols.heading, cols.radius, cols.column(PREFAB_COLUMN), np.zeros(n, np.int64))


def player_rows_of(game: ConfiguredGame) -> np.ndarray:
    """(1,) the player's row in its world's columns, -1 when there is no player."""
    p = game.player
    return np.array([game.world.row_of(p) if p is not None and game.world.exists(p) else -1], np.int64)


def health_of(game: ConfiguredGame) -> np.ndarray:
    """(1,) the player's health as a fraction of its maximum (0 without a player or health)."""
    h = game.player_health()
    return np.array([h.value / h.maximum if h is not None else 0.0])


def tracked_of(game: ConfiguredGame, settings: EnvSettings) -> np.ndarray:
    """(1, R) the reward's status fields now, in :attr:`EnvSettings.reward_fields` order.

    Score and health are read from the player's components; any other field
    from ``game.status()`` (so only games whose reward weighs such a field
    pay for a status report per env step). A missing or non-numeric value counts as 0.
    """
    out = np.zeros((1, len(settings.reward_fields)))
    status: dict[str, Any] | None = None
    p = game.player
    for i, name in enumerate(settings.reward_fields):  # bounded by the reward's fields (a few)
        if name in FAST_FIELDS:
            kind = Score if name == "score" else Health
            c = game.world.try_component(p, kind) if p is not None else None
            value: Any = c.value if c is not None else 0
        else:
            status = status if status is not None else game.status()
            value = status.get(name, 0)
        out[0, i] = float(value) if isinstance(value, int | float) and not isinstance(value, bool) else 0.0
    return out


# -- the bulk functions -----------------------------------------------------------
def observe(settings: EnvSettings, bodies: Bodies, player_rows: np.ndarray, health: np.ndarray) -> np.ndarray:
    """(K, D) float32: each world's player features, then its ``nearest`` bodies, nearest first.

    ``player_rows`` (K,) is each world's player row in ``bodies`` (-1: no
    player: the world's vector is zeros); ``health`` (K,) its health fraction.
    Bodies are those of the observed prefabs (:attr:`EnvSettings.kinds`)
    within ``sight``, ordered by centre distance (ties: by row). A body slot
    is ``[1, features...]``, an empty one zeros. Every number is clipped to
    ``[-clip, clip]``. The body slots are two compiled passes over the rows
    (:mod:`popecs.envs._kernels`); :func:`observe_reference` is the same in numpy.
    """
    return _observe(settings, bodies, player_rows, health, compiled=True)


def observe_reference(settings: EnvSettings, bodies: Bodies, player_rows: np.ndarray,
                      health: np.ndarray) -> np.ndarray:
    """:func:`observe` in whole-array numpy only (the tests hold the compiled form to it)."""
    return _observe(settings, bodies, player_rows, health, compiled=False)


def _observe(s: EnvSettings, bodies: Bodies, player_rows: np.ndarray, health: np.ndarray, *,
             compiled: bool) -> np.ndarray:
    player_rows = np.asarray(player_rows, np.int64)
    k = len(player_rows)
    out = np.zeros((k, s.size_of_observation), np.float32)
    if len(bodies.pos) == 0:
        return out
    has_player = player_rows >= 0
    prow = np.where(has_player, player_rows, 0)
    col = 0
    for f in s.player:  # bounded by the feature kinds (four)
        if f == "position":
            value = (bodies.pos[prow] - s.center) / s.half_size
        elif f == "velocity":
            value = bodies.vel[prow] / s.velocity_scale
        elif f == "heading":
            h = bodies.heading[prow]
            value = np.stack([np.cos(h), np.sin(h)], axis=1)
        else:
            value = np.asarray(health, float).reshape(k, 1)
        width = PLAYER_WIDTH[f]
        out[:, col:col + width] = value
        col += width
    if s.nearest:
        kind = s.kind_table[np.asarray(bodies.prefab, np.int64)]
        if compiled:
            _write_bodies(s, bodies, kind, player_rows, out[:, col:])
        else:
            _observe_bodies(s, bodies, kind, player_rows, out[:, col:])
    if not has_player.all():
        out[~has_player] = 0.0
    np.clip(out, -s.clip, s.clip, out=out)
    return out


def _write_bodies(s: EnvSettings, bodies: Bodies, kind: np.ndarray, player_rows: np.ndarray,
                  out: np.ndarray) -> None:
    """The body slots of :func:`observe`, by the kernels (``out`` is a (K, nearest * width) view)."""
    from popecs.envs._kernels import write_bodies

    rows, offsets = nearest_rows(s, bodies, kind, player_rows)
    slots = np.zeros(out.shape, np.float32)
    write_bodies(rows, offsets, np.ascontiguousarray(bodies.vel, np.float64),
                 np.ascontiguousarray(bodies.radius, np.float64), kind, player_rows, s.position_scale,
                 s.velocity_scale, *s.body_columns, s.body_width, slots)
    out[:] = slots


def nearest_rows(settings: EnvSettings, bodies: Bodies, kind: np.ndarray,
                 player_rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rows (K, nearest), offsets (K, nearest, 2)): each world's nearest observed rows (-1: empty) and offsets.

    A row is observed when its ``kind`` (:attr:`EnvSettings.kind_table` of its prefab) is >= 0, it
    is not its world's player and it lies within ``sight``; nearest first by
    centre distance, ties by row. Offsets go the short way round a wrapping
    axis. The compiled form of :func:`nearest_rows_reference`.
    """
    from popecs.envs._kernels import nearest_rows as kernel

    s = settings
    k = len(player_rows)
    rows = np.empty((k, s.nearest), np.int64)
    offsets = np.empty((k, s.nearest, 2))
    sight2 = s.sight * s.sight if np.isfinite(s.sight) else np.inf
    kernel(np.ascontiguousarray(bodies.pos, np.float64), np.ascontiguousarray(kind, np.int64),
           np.ascontiguousarray(bodies.world, np.int64), np.ascontiguousarray(player_rows, np.int64), s.nearest,
           float(sight2), s.wrap[0], s.wrap[1], s.size[0], s.size[1], rows, offsets)
    return rows, offsets


def nearest_rows_reference(settings: EnvSettings, bodies: Bodies, kind: np.ndarray,
                           player_rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`nearest_rows` in whole-array numpy (a sort of every candidate by world, distance and row)."""
    s = settings
    k = len(player_rows)
    rows = np.full((k, s.nearest), -1, np.int64)
    offsets = np.zeros((k, s.nearest, 2))
    w = np.asarray(bodies.world, np.int64)
    in_world = (w >= 0) & (w < k)
    wc = np.where(in_world, w, 0)
    player_of_row = np.asarray(player_rows, np.int64)[wc]
    keep = in_world & (player_of_row >= 0) & (np.arange(len(w)) != player_of_row) & (np.asarray(kind) >= 0)
    idx = np.flatnonzero(keep)
    if len(idx) == 0 or s.nearest == 0:
        return rows, offsets
    owner = wc[idx]
    offset = bodies.pos[idx] - bodies.pos[player_of_row[idx]]
    for axis in (0, 1):  # the short way round a wrapping edge
        if s.wrap[axis]:
            size = s.size[axis]
            offset[:, axis] -= size * np.floor(offset[:, axis] / size + 0.5)
    d2 = offset[:, 0] * offset[:, 0] + offset[:, 1] * offset[:, 1]
    seen = d2 <= (s.sight * s.sight if np.isfinite(s.sight) else np.inf)
    idx, owner, offset, d2 = idx[seen], owner[seen], offset[seen], d2[seen]
    order = np.lexsort((idx, d2, owner))  # by world, then distance, then row
    owner_sorted = owner[order]
    rank = np.arange(len(order)) - np.searchsorted(owner_sorted, owner_sorted, side="left")
    take, slot = order[rank < s.nearest], rank[rank < s.nearest]
    rows[owner[take], slot] = idx[take]
    offsets[owner[take], slot] = offset[take]
    return rows, offsets


def _observe_bodies(s: EnvSettings, bodies: Bodies, kind: np.ndarray, player_rows: np.ndarray,
                    out: np.ndarray) -> None:
    """The body slots of :func:`observe_reference`, in numpy (``out`` is a (K, nearest * width) view)."""
    k = len(player_rows)
    rows, offsets = nearest_rows_reference(s, bodies, kind, player_rows)
    present = rows >= 0
    r = np.where(present, rows, 0)
    prow = np.where(player_rows >= 0, player_rows, 0)[:, None]
    width = s.body_width
    view = out.reshape(k, s.nearest, width)
    view[:, :, 0] = present
    col = 1
    for f in s.bodies:  # bounded by the feature kinds (four)
        if f == "offset":
            view[:, :, col:col + 2] = offsets / s.position_scale
        elif f == "velocity":
            view[:, :, col:col + 2] = (bodies.vel[r] - bodies.vel[prow]) / s.velocity_scale
        elif f == "radius":
            view[:, :, col] = bodies.radius[r] / s.position_scale
        else:
            wi, si = np.nonzero(present)
            view[wi, si, col + kind[r[wi, si]]] = 1.0
        col += BODY_WIDTH.get(f, len(s.kinds))
    view[~present] = 0.0


def reward(settings: EnvSettings, before: np.ndarray, after: np.ndarray, game_over: np.ndarray) -> np.ndarray:
    """(K,) float: sum over the reward fields of weight x (after - before), plus ``alive_reward`` while playing.

    ``before`` and ``after`` are (K, R) values of :attr:`EnvSettings.reward_fields`
    at the start and end of the env step; ``game_over`` (K,) whether the step ended the game.
    """
    weights = np.asarray(settings.reward_weights, float)
    out: np.ndarray = (np.asarray(after, float) - np.asarray(before, float)) @ weights
    if settings.alive_reward:
        out = out + settings.alive_reward * ~np.asarray(game_over, bool)
    return out


def episode_end(settings: EnvSettings, game_over: np.ndarray, frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(terminated, truncated), each (K,) bool: the game is over; or ``max_frames`` env steps ran (and it is not)."""
    terminated = np.asarray(game_over, bool)
    truncated = (np.asarray(frames) >= settings.max_frames) & ~terminated
    return terminated, truncated


def action_masks(settings: EnvSettings, actions: np.ndarray) -> np.ndarray:
    """(K, n) bool: which of :attr:`EnvSettings.actions` each env action presses.

    A discrete action ``a`` presses action ``j`` when bit ``j`` of ``a`` is
    set (0: nothing; 2**n - 1: everything); a multibinary action is its own mask.
    """
    n = len(settings.actions)
    a = np.asarray(actions)
    if settings.action_space == "multibinary":
        return a.reshape(-1, n).astype(bool)
    return ((a.reshape(-1, 1).astype(np.int64) >> np.arange(n)) & 1).astype(bool)


def action_of(settings: EnvSettings, pressed: Any) -> Any:
    """The env action that presses exactly ``pressed`` (names; those not in the settings' actions are dropped)."""
    mask = np.array([a in set(pressed) for a in settings.actions])
    if settings.action_space == "multibinary":
        return mask.astype(np.int8)
    return int((mask.astype(np.int64) << np.arange(len(mask))).sum())
