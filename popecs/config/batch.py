"""BatchGame: K copies of one configured game stepped as one set of columns (issue 16, batched stepping).

The K worlds live in one :class:`~popecs.ecs.world.World`: every row has a
world index (the ``world`` column) and every per-world number is an array
indexed by world (:class:`~popecs.ecs.worlds.WorldBatch`). The systems are the
game's own (physics, collisions, listeners, spawners, rules, game state,
animation): each works on whole columns, and those that keep per-world
state work on arrays over the world axis; a single game runs the same code
over a one-element axis. Bodies of different worlds never collide.

Each world is reset on its own (:meth:`BatchGame.reset_worlds`): its
bodies go, its clock, ids, RNG and numbers start afresh from its new seed,
and it is populated as a new game with that seed would be. World ``k`` of a
batch then steps exactly as ``ConfiguredGame(config, seed=s)`` does with the
same actions: :func:`world_digest` of both is equal (tests/batch).

Only rules modules that say they are batch-ready (``BATCH_READY = True``:
their systems and handlers work per world) can be batched; others are
refused with a ConfigError naming what is missing.
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np

from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import GameConfig, load_config
from popecs.ecs.components import COMPONENT_TYPES, component_to_dict
from popecs.ecs.worlds import LOCAL, WORLD, WorldBatch, make_batched, worlds_of
from popecs.events.detect import EventDetector
from popecs.input.listeners import Hopper, HopperStates

#: the per-world numbers a world digest holds (path, default, kind); spawner paths are added per spawner
DIGEST_NUMBERS: tuple[tuple[tuple[str, ...], Any, type], ...] = (
    (("game_over",), False, bool), (("round_start",), 0.0, float))


class BatchInput:
    """The actions held in each world of a batch this step, as a (K, actions) bool array (set by the caller)."""

    def __init__(self, batch: WorldBatch, actions: tuple[str, ...]) -> None:
        self.batch = batch
        self.actions = actions
        self.held = np.zeros((batch.count, len(actions)), dtype=bool)

    def column(self, action: str) -> np.ndarray:
        """Whether ``action`` is held, per world (False for an action the batch does not know)."""
        if action not in self.actions:
            return np.zeros(self.batch.count, dtype=bool)
        found: np.ndarray = self.held[:, self.actions.index(action)]
        return found

    def hopper_inputs(self, hoppers: Any, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each hopper's walk direction and whether a hop action is held, from its row's world's actions."""
        first = hoppers[0]  # a batch's hoppers come from the same prefabs: their actions are alike
        w = self.batch.of_rows(rows)
        walk = self.column(first.right_action)[w].astype(np.float64) - self.column(first.left_action)[w]
        held = np.zeros(len(rows), dtype=bool)
        for action in first.hop_actions:  # bounded by the hop actions (one or two names)
            held |= self.column(action)[w]
        return np.ascontiguousarray(walk), held


class BatchGame(ConfiguredGame):
    """``num_worlds`` worlds of one configured game in one set of columns, each with its own seed.

    ``seeds`` gives each world's seed (default: ``seed, seed + 1, ...``).
    Set the actions of every world in :attr:`input` (``input.held``) before
    :meth:`step`; :meth:`reset_worlds` starts chosen worlds afresh.
    """

    def __init__(self, config: GameConfig | str | Path, num_worlds: int, *, seed: int | None = None,
                 seeds: Any = None) -> None:
        if not isinstance(config, GameConfig):
            config = load_config(config)
        if isinstance(num_worlds, bool) or not isinstance(num_worlds, (int, np.integer)) or num_worlds < 1:
            raise ValueError(f"num_worlds must be a whole number >= 1, got {num_worlds!r}")
        check_batch_ready(config)
        base = config.game["seed"] if seed is None else int(seed)
        self._seeds = [base + k for k in range(int(num_worlds))] if seeds is None else [int(s) for s in seeds]
        if len(self._seeds) != num_worlds:
            raise ValueError(f"seeds has {len(self._seeds)} entries for {num_worlds} worlds")
        self.batch: WorldBatch | None = None
        self.actions: BatchInput | None = None
        super().__init__(config, seed=base)

    # -- building -------------------------------------------------------------
    def populate(self) -> None:
        """At build time: make the World a batch, then populate every world (later resets: :meth:`reset_worlds`)."""
        if self.batch is None:
            self.batch = make_batched(self.world, self._seeds)
            self.remove_system(EventDetector)  # sound cues and [events] are for a played game, not a batch
            self.events, self.sound = None, None
            self.actions = BatchInput(self.batch, _player_actions(self))
            self.batch.input = self.actions
        self._populate_worlds(np.arange(self.batch.count))

    def _populate_worlds(self, worlds: np.ndarray) -> None:
        """Spawn the configuration's entries, the spawners' start counts and the rules' own in each of ``worlds``."""
        batch = self.batch
        assert batch is not None
        for entry in self.config.spawn:  # bounded by the configuration's entries
            if entry.get("chain"):
                raise ConfigError(self.config.file, "spawn.chain", "chains are not batch-ready")
            (x, y), (dx, dy) = entry["position"], entry.get("spacing", (0.0, 0.0))
            n = entry["count"]
            steps = np.arange(n, dtype=np.float64)
            one = np.column_stack([x + steps * dx, y + steps * dy])
            positions = np.tile(one, (len(worlds), 1))
            vel = (None if entry["velocity"] is None
                   else np.tile(np.asarray(entry["velocity"], float), (len(positions), 1)))
            index = np.repeat(worlds, n).astype(np.int32)
            p = self.prefabs
            # one own set of components per entity (players' Score and Health are read every step)
            comps = [p._make_components(entry["prefab"], self.config.prefabs[entry["prefab"]])
                     for _ in range(len(positions))]
            spec = p.body_spec(entry["prefab"])
            if vel is None:
                vel = np.broadcast_to(np.asarray(spec.velocity, dtype=np.float64), (len(positions), 2))
            made = self.world.spawn_many(len(positions), comps, body=spec, positions=positions, velocities=vel,
                                         columns={WORLD: index})
            if "Player" in self.config.prefabs[entry["prefab"]]["tags"]:  # each world's first player is its player
                first = np.unique(index, return_index=True)[1]
                fresh = batch.player_ids[index[first]] < 0
                batch.player_ids[index[first][fresh]] = made[first][fresh]
        if batch.hoppers is None or len(worlds) == batch.count:
            self._players_changed()
        else:
            batch.players_replaced(worlds)
            hoppers = [batch.player_components(Hopper)[k] for k in worlds.tolist()]  # bounded by these worlds
            if any(h is None for h in hoppers):
                raise ConfigError(self.config.file, "prefabs", "every world of a batch needs a player with a "
                                  "hopper listener (the batch's players are driven by its actions)")
            batch.hoppers.replace(worlds, hoppers)
        self.spawners.populate(worlds.tolist())
        if self.rules is not None and hasattr(self.rules, "populate"):
            self.rules.populate(self, worlds.tolist())

    # -- stepping ---------------------------------------------------------------
    def step(self) -> None:
        """One fixed step of every world (each world's clock and step count advance)."""
        super().step()
        batch = self.batch
        assert batch is not None
        batch.clock += self.clock.step
        batch.steps += 1

    @property
    def game_overs(self) -> np.ndarray:
        """Whether each world's game is over (a copy)."""
        assert self.batch is not None
        return self.batch.get(("game_over",), False).astype(bool)

    def reset_worlds(self, worlds: Any, seeds: Any = None) -> None:
        """Start ``worlds`` afresh (default seeds: each world's seed + 1, as a restart): a new game in each.

        Their bodies are deleted now, their clocks, per-world ids, RNG
        streams and numbers start over from the new seeds, and they are
        populated as ``ConfiguredGame(config, seed=...)`` would be.
        """
        batch = self.batch
        assert batch is not None
        worlds = np.unique(np.asarray(worlds, dtype=np.intp).reshape(-1))
        if not len(worlds):
            return
        if worlds[0] < 0 or worlds[-1] >= batch.count:
            raise IndexError(f"world {int(worlds[0] if worlds[0] < 0 else worlds[-1])} out of range "
                             f"0..{batch.count - 1}")
        new = batch.seeds[worlds] + 1 if seeds is None else np.asarray(seeds, dtype=np.int64).reshape(-1)
        if len(new) != len(worlds):
            raise ValueError(f"seeds has {len(new)} entries for {len(worlds)} worlds")
        world = self.world
        world.flush()
        if len(worlds) == batch.count:
            self.sync_components()
        batch.player_ids[worlds] = -1
        doomed = np.isin(world.columns.column(WORLD), worlds)
        world.delete_rows_later(np.flatnonzero(doomed))
        world.flush()
        batch.restart_worlds(worlds, new)
        self._forget_touching(worlds)
        self._populate_worlds(worlds)

    def _players_changed(self) -> None:
        """The players changed: what is derived from them is made again (their hoppers' arrays too)."""
        batch = self.batch
        assert batch is not None
        batch.version += 1
        hoppers = batch.player_components(Hopper)
        if any(h is None for h in hoppers):
            raise ConfigError(self.config.file, "prefabs", "every world of a batch needs a player with a hopper "
                              "listener (the batch's players are driven by its actions)")
        # a hopper that names no ground stands on the border's bottom (as the ListenerSystem sets it)
        batch.hoppers = HopperStates(hoppers, ground=float(self.world.border.ymin))

    def sync_components(self) -> None:
        """Write the state kept as arrays between steps (the players' hoppers) back into the components."""
        batch = self.batch
        if batch is not None and batch.hoppers is not None:
            batch.hoppers.write_back()

    def _forget_touching(self, worlds: np.ndarray) -> None:
        """Drop the touching pairs of the reset worlds' bodies (a fresh world touches nothing yet)."""
        keys = np.asarray(self.collisions._touching_state(), dtype=np.int64)
        if not len(keys):
            return
        alive = self.world.columns.entity
        body = keys >= 0
        wall_keys = -1 - keys
        first = np.where(body, keys >> 32, wall_keys >> 32)
        keep = np.isin(first, alive) & (~body | np.isin(keys & 0xFFFFFFFF, alive))
        self.collisions._restore_touching(keys[keep].tolist())

    def summary(self, digest: bool = True) -> dict[str, Any]:
        """Totals over the batch: worlds, steps, bodies, game overs (and a digest of world 0)."""
        batch = self.batch
        assert batch is not None
        out: dict[str, Any] = {"game": self.config.game["name"], "worlds": batch.count,
                               "steps": self.world.step_count, "entities": self.world.entity_count(),
                               "game_overs": int(self.game_overs.sum())}
        if digest:
            out["state_digest"] = world_digest(self, 0)
        return out


def _player_actions(game: ConfiguredGame) -> tuple[str, ...]:
    """The action names the players' listeners read (a hopper's walk and hop actions)."""
    for prefab in game.config.prefabs.values():
        listener = prefab.get("listener") or {}
        if "Player" in prefab["tags"] and listener.get("type") == "hopper":
            h = Hopper(**{k: v for k, v in listener.items() if k != "type"})
            return (h.left_action, h.right_action, *h.hop_actions)
    return tuple(game.config.actions)


def batch_problems(config: GameConfig) -> list[tuple[str, str]]:
    """What in ``config`` cannot run as a batch of worlds yet: (key path, why) pairs (empty: it can)."""
    found: list[tuple[str, str]] = []
    rules = config.rules_module
    if rules is not None and not getattr(rules, "BATCH_READY", False):
        found.append(("game.rules", f"{rules.__name__} is not batch-ready: its systems and collision handlers keep "
                      "one world's state (world.time, one player, spawns into world 0); batching needs them per "
                      "world (popecs.ecs.worlds), as games.ballworld.rules does (then BATCH_READY = True)"))
    for name, prefab in config.prefabs.items():
        listener = prefab.get("listener") or {}
        if listener and listener.get("type") != "hopper":
            found.append((f"prefabs.{name}.listener", f"a {listener.get('type')!r} listener is not batch-ready "
                          "(only 'hopper' reads each world's own actions)"))
        if listener and "Player" not in prefab["tags"]:
            found.append((f"prefabs.{name}.listener", "only players' listeners are batch-ready"))
        if prefab.get("health") and "Player" not in prefab["tags"]:
            found.append((f"prefabs.{name}.health", "only players' health is batch-ready"))
        if prefab.get("weapons"):
            found.append((f"prefabs.{name}.weapons", "combat is not batch-ready"))
        edges = prefab.get("edge")
        if edges == "wrap" or (isinstance(edges, list) and "wrap" in edges):
            found.append((f"prefabs.{name}.edge", "wrapping edges are not batch-ready (their ghost pairs are "
                          "not filtered by world)"))
        if prefab.get("solid", True):
            found.append((f"prefabs.{name}.solid", "solid bodies are not batch-ready (the contact solver works "
                          "through the contacts of the whole batch in one order, so a world's bounces would "
                          "differ in the last bits from the world alone)"))
    return found


def check_batch_ready(config: GameConfig) -> None:
    """Refuse a configuration that cannot run as a batch (ConfigError listing every piece that is not ready)."""
    found = batch_problems(config)
    if found:
        key = found[0][0]
        why = "; ".join(f"[{k}] {w}" for k, w in found)
        raise ConfigError(config.file, key, f"cannot run as a batch of worlds: {why}")


# -- per-world digests -----------------------------------------------------------------
def world_digest(game: ConfiguredGame, k: int = 0) -> str:
    """SHA-256 of world ``k``'s simulation state, the same for a batch's world and a single game's world.

    It hashes the world's clock, step count, seed, RNG state, per-world
    numbers (game over, the spawners' budgets, tuning and counts, the
    rules' round start), every entity's components by its id within its
    world, the touching pairs, and every column of its rows ordered by
    that id (ids as per-world ids). A single game (k = 0) gives the same
    hash as world ``k`` of a batch that stepped the same seed and actions.
    """
    world = game.world
    axis = worlds_of(world)
    sync = getattr(game, "sync_components", None)
    if sync is not None:
        sync()
    if not 0 <= k < axis.count:
        raise IndexError(f"world {k} out of range 0..{axis.count - 1}")
    cols = world.columns
    if isinstance(axis, WorldBatch):
        rows = np.flatnonzero(cols.column(WORLD) == k)
        local = cols.column(LOCAL)[rows]
        doc_head: dict[str, Any] = {"time": float(axis.clock[k]), "step_count": int(axis.steps[k]),
                                    "seed": int(axis.seeds[k]), "next_entity": int(axis.next_local[k])}
    else:
        from popecs.ecs.esper_internals import next_entity_id

        world.activate()
        rows = np.arange(len(cols))
        local = cols.entity.astype(np.int64)
        doc_head = {"time": float(world.time), "step_count": int(world.step_count), "seed": int(world.seed),
                    "next_entity": int(next_entity_id())}
    order = np.argsort(local, kind="stable")
    rows, local = rows[order], local[order]
    entities = cols.entity[rows]
    to_local = dict(zip(entities.tolist(), local.tolist(), strict=True))
    numbers = list(DIGEST_NUMBERS)
    for name, spec in game.config.spawners.items():
        numbers.append((("spawners", name), 0.0, float))
        numbers.extend((("spawner_tuning", name, what), 1.0, float) for what in ("rate", "max_alive", "speed"))
        numbers.append((("spawned", spec["prefab"]), 0, int))
    doc: dict[str, Any] = dict(doc_head)
    doc["rng"] = axis.rng(k).bit_generator.state
    doc["numbers"] = {"/".join(path): kind(axis.get(path, default)[k]) for path, default, kind in numbers}
    comps_of = dict(world._components_of_all())
    doc["entities"] = [[to_local[e], sorted([type(c).__name__, component_to_dict(c)] for c in comps_of.get(e, ())
                                            if COMPONENT_TYPES.get(type(c).__name__) is type(c))]
                       for e in entities.tolist()]
    doc["pending_deletes"] = sorted(to_local[e] for e in world.pending_delete_ids().tolist() if e in to_local)
    touching = []
    tracker = getattr(getattr(game, "collisions", None), "tracker", None)
    if tracker is not None:
        for key in np.asarray(tracker.active, dtype=np.int64).tolist():  # bounded by the touching pairs
            a, b = key >> 32, key & 0xFFFFFFFF
            if a in to_local and b in to_local:
                touching.append(sorted((to_local[a], to_local[b])))
    doc["touching"] = sorted(touching)
    h = hashlib.sha256(json.dumps(doc, sort_keys=True, separators=(",", ":"), allow_nan=True).encode())
    for name in sorted(n for n in cols.names if n not in (WORLD, LOCAL)):
        arr = np.ascontiguousarray(cols.column(name)[rows])
        h.update(name.encode())
        h.update(str(arr.dtype).encode())
        h.update(arr.tobytes())
    h.update(b"entity")
    h.update(np.ascontiguousarray(local).tobytes())
    return h.hexdigest()
