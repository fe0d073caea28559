"""The armed system: shooters fire, shots hit, missiles home, all over whole columns.

Columns (added by :func:`add_combat_columns`):

- ``armed`` (int16): which :class:`~popecs.combat.weapons.Armed` loadout a
  body carries, 1-based (0: unarmed); ``reload`` (float64 x MAX_WEAPONS):
  seconds until each of its weapons may fire again (NaN: not yet seen);
- ``team`` (int32, :mod:`popecs.collisions.teams`): +k a member of team k,
  -k a shot of team k; the collision system never lets a shot meet its team;
- ``shot`` (int8): the bullet kind of a shot (0: not a shot), ``shot_damage``,
  ``shooter`` (the entity that fired it) and ``shot_weapon`` (the index of
  its weapon in :attr:`ArmedSystem.weapons`).

Each step (at ``priorities.RULES + 10``, after the collisions):

1. the shots touching a body with Health deal their damage (one bulk pass
   over the collision step's contacts; a rubber shot only when it comes to
   touch), then plain shots and missiles that overlap a solid body or
   another shot, or reach a wall, are deleted;
2. every weapon of every shooter whose trigger is held (or ``auto``) and
   whose wait is over fires one shot: all of a step's shots of one bullet
   kind are made in one bulk spawn call, appearing at the step's flush;
3. missiles steer toward the nearest body of their target tag.

Per-step counts for sounds and HUDs are in :attr:`ArmedSystem.counts`
(shots, hits, kills, stopped), running totals in ``world.resources["combat"]``.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING

import numpy as np

from popecs.collisions.handlers import ContactTracker
from popecs.collisions.system import SOLID, CollisionSystem, collision_plugin
from popecs.collisions.teams import TEAM, add_team_column
from popecs.combat import _kernels
from popecs.combat.weapons import MAX_WEAPONS, MISSILE, PLAIN, RUBBER, Armed, Weapon
from popecs.ecs import priorities
from popecs.ecs import validate as v
from popecs.ecs.body import BodySpec
from popecs.ecs.columns import ColumnSpec
from popecs.ecs.components import Health, Player, Score, component, tag
from popecs.ecs.system import System
from popecs.input.state import InputState
from popecs.physics.targets import nearest

if TYPE_CHECKING:
    from popecs.ecs.world import World

ARMED, RELOAD, SHOT, SHOT_DAMAGE, SHOOTER, SHOT_WEAPON = \
    "armed", "reload", "shot", "shot_damage", "shooter", "shot_weapon"
COLUMNS: dict[str, ColumnSpec] = {
    ARMED: ColumnSpec(np.int16, (), 0),
    RELOAD: ColumnSpec(np.float64, (MAX_WEAPONS,), np.nan),
    SHOT: ColumnSpec(np.int8, (), 0),
    SHOT_DAMAGE: ColumnSpec(np.float64, (), 0.0),
    SHOOTER: ColumnSpec(np.int64, (), -1),
    SHOT_WEAPON: ColumnSpec(np.int16, (), -1),
}
#: the muzzle: a shot starts max(MUZZLE_FACTOR * r, r + MUZZLE_GAP * r_bullet) from the shooter's centre (Pop)
MUZZLE_FACTOR, MUZZLE_GAP = 1.3, 1.5
_EDGE_DIE, _EDGE_BOUNCE = v.EDGE_CODES["die"], v.EDGE_CODES["bounce"]
_NO_ROWS = np.empty(0, dtype=np.intp)
#: up to this many targets, missiles find theirs by comparing every pair (faster than the sorted sweep)
FEW_TARGETS = 32


@component
@dataclass
class Shot:
    """Marks a bullet (its kind, damage and shooter are in the ``shot`` columns)."""


@dataclass
class ShotCounts:
    """What shooting did in one step: shots fired, damaging hits, kills, and shots stopped by a hit."""

    shots: int = 0
    hits: int = 0
    kills: int = 0
    stopped: int = 0

    def as_dict(self) -> dict[str, int]:
        """The counts as a plain dict."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


#: ``spawn(bullet, positions, velocities, columns)``: make the shots of one bullet kind, at the next flush
ShotSpawner = Callable[[str, np.ndarray, np.ndarray, dict[str, np.ndarray]], None]


def add_combat_columns(world: World) -> None:
    """Give ``world`` the armed system's columns (and the team column); harmless to call again."""
    add_team_column(world)
    for name, spec in COLUMNS.items():
        world.add_column(name, spec)


def body_spawner(world: World, bullets: Mapping[str, BodySpec]) -> tuple[ShotSpawner, Callable[[str], float]]:
    """A :data:`ShotSpawner` making bullets from plain body specs (for games without prefabs), and their radii."""
    def spawn(bullet: str, positions: np.ndarray, velocities: np.ndarray, columns: dict[str, np.ndarray]) -> None:
        world.spawn_many_later(len(positions), lambda: (Shot(),), body=bullets[bullet], positions=positions,
                               velocities=velocities, columns=columns)
    return spawn, lambda bullet: float(bullets[bullet].radius)


class ArmedSystem(System):
    """Fires every shooter's weapons, ends the shots that hit, steers missiles (see the module docstring).

    ``loadouts[k - 1]`` is the :class:`Armed` of bodies whose ``armed``
    column holds ``k``. ``spawn`` makes a step's shots of one bullet in
    bulk and ``bullet_radius`` gives a bullet's radius (for the muzzle);
    :func:`body_spawner` makes both from body specs, a configured game
    from its prefabs. ``collisions`` is the world's collision system: its
    contacts (which never pair a shot with its own team) say what the shots
    hit. Shots carry the :class:`Shot` marker, so a game's own collision
    rules can name them too (``collisions.on(Shot, Wall, ...)``).
    """

    priority = priorities.RULES + 10

    def __init__(self, world: World, loadouts: Sequence[Armed], spawn: ShotSpawner,
                 bullet_radius: Callable[[str], float], collisions: CollisionSystem | None = None) -> None:
        super().__init__(world)
        add_combat_columns(world)
        self.loadouts = tuple(loadouts)
        self.weapons: tuple[Weapon, ...] = tuple(w for a in self.loadouts for w in a.weapons)
        self.spawn = spawn
        self.bullet_radius = bullet_radius
        self.collisions = collisions if collisions is not None else collision_plugin(world)
        self.counts = ShotCounts()
        self._pending = ShotCounts()
        self._touching = ContactTracker()  # rubber shot - Health pairs touching last step ((shot << 32) | body)
        world.add_state_hook("combat.touching", lambda: self._touching.active.tolist(), self._restore_touching)
        self._targets: dict[str, tuple[np.ndarray, np.ndarray]] = {}  # this step's target rows and positions
        firsts, k = [], 0
        for a in self.loadouts:
            firsts.append(k)
            k += len(a.weapons)
        self._first_weapon = firsts
        # the loadouts as arrays, for the compiled reload pass (_kernels.tick_reload)
        self._loadout_teams = np.array([a.team for a in self.loadouts], dtype=np.int64)
        self._first_weapons = np.array(firsts, dtype=np.int64)
        self._n_weapons = np.array([len(a.weapons) for a in self.loadouts], dtype=np.int64)
        self._waits = np.array([float(w.wait) for w in self.weapons], dtype=np.float64)
        self._missile_weapons = [i for i, w in enumerate(self.weapons) if w.kind == "missile"]

    def _restore_touching(self, keys: list[int] | None) -> None:
        self._touching = ContactTracker()
        self._touching.active = np.array(sorted(keys or []), dtype=np.int64)

    # -- the step -------------------------------------------------------------------
    def process(self, dt: float) -> None:
        """Deal the step's hits, stop the shots that hit, fire, then steer the missiles."""
        counts = self._pending = ShotCounts()
        self._targets = {}
        cols = self.world.columns
        if len(cols):
            a, b, stops = self._shot_contacts()
            self._damage(a, b)
            counts.stopped = self._stop_hits(stops)
            counts.shots = self._fire(float(dt))
            self._steer()
        self.counts = counts
        totals = self.world.resources.setdefault("combat", {})
        for key, value in counts.as_dict().items():
            totals[key] = int(totals.get(key, 0)) + value

    def _shot_contacts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """This step's touching contacts with a shot, as (shot rows, other rows), and the shot rows they stop.

        One compiled pass over the collision step's contacts (after the team
        filter, so never a teammate): see :func:`_kernels.shot_contacts`.
        """
        contacts = self.collisions.last_contacts
        if not len(contacts):
            return _NO_ROWS, _NO_ROWS, _NO_ROWS
        cols = self.world.columns
        return _kernels.shot_contacts(contacts.i, contacts.j, contacts.depth, cols.raw(SHOT), cols.raw(SOLID),
                                      PLAIN, MISSILE)

    def _stop_hits(self, stops: np.ndarray) -> int:
        """Delete the plain shots and missiles that overlap a solid body or another shot, or reach a wall, this step.

        ``stops`` are the shots whose contacts stop them (from
        :meth:`_shot_contacts`). They are sensors (they push nothing, as
        Pop's bullets), so walls do not stop them in the response: their
        swept box (from the step's start to now) is tested against the walls here.
        """
        cols = self.world.columns
        rows = [stops] if len(stops) else []
        walls = self.collisions.walls
        if len(walls):
            shot = cols.column(SHOT)
            ending = np.flatnonzero((shot == PLAIN) | (shot == MISSILE))
            if len(ending):
                body, _ = walls._candidates(ending, cols.prev_pos, cols.pos, cols.radius, cols.layer, cols.mask)
                rows.append(np.asarray(body, dtype=np.intp))
        if not rows:
            return 0
        stopped = np.unique(np.concatenate(rows).astype(np.intp))
        if len(stopped):
            self.world.delete_rows_later(stopped)
        return len(stopped)

    def _fire(self, dt: float) -> int:
        """Fire every ready weapon whose trigger is held, one bulk spawn per bullet prefab and kind; the shots fired."""
        world = self.world
        cols = world.columns
        armed = cols.column(ARMED)
        shooters = np.flatnonzero(armed > 0)
        if len(shooters) == 0:
            return 0
        state = InputState.of(world)
        reload = cols.column(RELOAD)
        batches: dict[tuple[str, str], list[dict[str, np.ndarray]]] = {}  # (bullet, kind): the parts of one spawn
        triggers = np.array([w.auto or state.is_down(w.fire) for w in self.weapons], dtype=np.bool_)  # bounded: weapons
        done, ready_rows, ready_weapons = _kernels.tick_reload(
            armed, shooters, reload, cols.column(TEAM), self._loadout_teams, self._first_weapons, self._n_weapons,
            self._waits, triggers, float(dt))
        if done:  # every wait was set: one compiled pass did them all
            starts = np.flatnonzero(np.r_[True, ready_weapons[1:] != ready_weapons[:-1]]).tolist()
            ends = [*starts[1:], len(ready_weapons)]
            for start, end in zip(starts, ends, strict=True) if len(ready_weapons) else ():  # bounded by the weapons
                index = int(ready_weapons[start])
                weapon = self.weapons[index]
                batches.setdefault((weapon.bullet, weapon.kind), []).append(
                    self._shots(index, weapon, ready_rows[start:end]))
            return self._spawn_batches(batches)
        for k, loadout in enumerate(self.loadouts, start=1):  # bounded by the configured loadouts
            rows = shooters[armed[shooters] == k]
            if len(rows) == 0:
                continue
            team = cols.column(TEAM)
            unset = rows[team[rows] == 0]
            team[unset] = loadout.team  # a shooter on no team joins its loadout's
            for slot, weapon in enumerate(loadout.weapons):  # bounded by MAX_WEAPONS
                index = self._first_weapon[k - 1] + slot
                r = reload[rows, slot]
                fresh = np.isnan(r)
                if fresh.any():  # first sight: robots start at a random phase of their wait (Pop), players ready
                    r[fresh] = world.rng.random(int(fresh.sum())) * weapon.wait if weapon.auto else 0.0
                firing = weapon.auto or state.is_down(weapon.fire)
                if firing:
                    ready = r <= 1e-9
                    r[ready] += weapon.wait
                    if ready.any():
                        batches.setdefault((weapon.bullet, weapon.kind), []).append(
                            self._shots(index, weapon, rows[ready]))
                    r = np.maximum(r - dt, -dt)
                else:
                    r = np.maximum(r - dt, 0.0)
                reload[rows, slot] = r
        return self._spawn_batches(batches)

    def _spawn_batches(self, batches: dict[tuple[str, str], list[dict[str, np.ndarray]]]) -> int:
        """Make each (bullet, kind)'s shots in one bulk spawn; how many."""
        fired = 0
        for (bullet, _), parts in batches.items():  # bounded by the bullet prefabs and kinds
            columns = {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
            pos, vel = columns.pop("_pos"), columns.pop("_vel")
            self.spawn(bullet, pos, vel, columns)
            fired += len(pos)
        return fired

    def _shots(self, index: int, weapon: Weapon, rows: np.ndarray) -> dict[str, np.ndarray]:
        """The new shots of ``weapon`` from shooter ``rows``: positions, velocities and column values."""
        world = self.world
        cols = world.columns
        pos, vel, radius = cols.pos[rows], cols.vel[rows], cols.radius[rows]
        aim = self._aim(weapon, rows, pos)
        reach = np.maximum(MUZZLE_FACTOR * radius, radius + MUZZLE_GAP * self.bullet_radius(weapon.bullet))
        n = len(rows)
        entity = cols.entity[rows]
        if weapon.max_bullets:
            self._cap(index, weapon.max_bullets, entity)
        edge = {"plain": _EDGE_DIE, "rubber": _EDGE_BOUNCE}.get(weapon.kind)
        heading = np.arctan2(aim[:, 1], aim[:, 0])
        out = {
            "_pos": pos + aim * reach[:, None],
            "_vel": vel + weapon.muzzle_speed * aim,
            "heading": heading,
            "prev_heading": heading,
            "lifetime": np.full(n, float(weapon.lifetime)),
            SHOT: np.full(n, weapon.code, dtype=np.int8),
            SHOT_DAMAGE: np.full(n, float(weapon.damage)),
            SHOOTER: entity.astype(np.int64),
            SHOT_WEAPON: np.full(n, index, dtype=np.int16),
            TEAM: -np.abs(cols.column(TEAM)[rows]).astype(np.int32),
        }
        if edge is not None:
            out["edge_x"] = out["edge_y"] = np.full(n, edge, dtype=np.int8)
        if weapon.kind != "rubber":  # plain shots and missiles are sensors: they hit, they do not push
            out[SOLID] = np.zeros(n, dtype=np.bool_)
        return out

    def _aim(self, weapon: Weapon, rows: np.ndarray, pos: np.ndarray) -> np.ndarray:
        """Unit aim vectors: along the heading, or toward the cursor / the nearest target where there is one."""
        heading = self.world.columns.heading[rows]
        aim = np.column_stack([np.cos(heading), np.sin(heading)])
        if weapon.aim == "cursor":
            state = InputState.of(self.world)
            if state.axis("mouse_in") >= 0.5:
                cursor = np.array([state.axis("mouse_x"), state.axis("mouse_y")])
                _toward(aim, cursor[None, :] - pos, np.ones(len(rows), dtype=bool))
        elif weapon.aim == "nearest":
            found, target_pos = self._nearest(weapon, rows, pos)
            _toward(aim, target_pos - pos, found)
        return aim

    def _nearest(self, weapon: Weapon, rows: np.ndarray, pos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """For each of ``rows`` whether a ``target`` body lies within range (never itself), and where."""
        targets, where = self._targets_of(weapon.target)
        if len(targets) == 0:
            return np.zeros(len(rows), dtype=bool), pos
        at = np.minimum(np.searchsorted(targets, rows), len(targets) - 1)
        exclude = np.where(targets[at] == rows, at, -1).astype(np.intp)
        if len(targets) <= FEW_TARGETS:
            index = _kernels.nearest_few(rows, self.world.columns.raw("pos"), where, float(weapon.range) ** 2,
                                         exclude)
        else:
            index, _ = nearest(pos, where, weapon.range, exclude=exclude)
        found = index >= 0
        target_pos = pos.copy()
        target_pos[found] = where[index[found]]
        return found, target_pos

    def _targets_of(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """The rows (ascending) and positions of the bodies tagged ``name``, looked up once a step."""
        found = self._targets.get(name)
        if found is None:
            rows = self.world.rows_with(tag(name))
            found = self._targets[name] = (rows, np.ascontiguousarray(self.world.columns.pos[rows]))
        return found

    def _cap(self, index: int, cap: int, shooters: np.ndarray) -> None:
        """Delete the oldest live shots of weapon ``index`` so each of ``shooters`` keeps at most ``cap - 1``."""
        world = self.world
        cols = world.columns
        owner_col = cols.column(SHOOTER)
        mine = _kernels.shots_of(owner_col, cols.column(SHOT_WEAPON), index, np.sort(shooters).astype(np.int64))
        if len(mine) < cap:
            return
        pending = np.sort(world.pending_delete_ids())
        old = _kernels.oldest_shots(mine, cols.entity, pending, owner_col, cols.age, int(cap))  # past the youngest
        if len(old):
            world.delete_rows_later(old)

    def _steer(self) -> None:
        """Missiles accelerate toward the nearest body of their target (Pop's seek: (vmax dir - v) at ``homing``)."""
        if not self._missile_weapons:
            return
        cols = self.world.columns
        raw = cols.raw
        shot, shot_weapon = cols.column(SHOT), cols.column(SHOT_WEAPON)  # the live rows only
        several = len(self._missile_weapons) > 1  # else every missile is of the one missile weapon
        for index in self._missile_weapons:  # bounded by the configured missile weapons
            weapon = self.weapons[index]
            _, target_pos = self._targets_of(weapon.target)
            if len(target_pos) <= FEW_TARGETS:  # a handful: find and steer toward them in one compiled pass
                _kernels.steer_nearest(shot, shot_weapon, MISSILE, index if several else -1, target_pos,
                                       float(weapon.range) ** 2, raw("pos"), raw("vel"), raw("acc"), raw("heading"),
                                       raw("max_speed"), float(weapon.muzzle_speed), float(weapon.homing))
                continue
            missiles = np.flatnonzero(shot == MISSILE)
            rows = missiles[shot_weapon[missiles] == index] if several else missiles
            if len(rows) == 0:
                continue
            found, _ = nearest(cols.pos[rows], target_pos, weapon.range)
            _kernels.steer(rows, found, target_pos, raw("pos"), raw("vel"), raw("acc"), raw("heading"),
                           raw("max_speed"), float(weapon.muzzle_speed), float(weapon.homing))

    # -- damage ----------------------------------------------------------------------------
    def _damage(self, a: np.ndarray, b: np.ndarray) -> None:
        """Shots touching Health holders this step: damage, kills and the shooters' scores, in one bulk pass.

        Read from the step's contacts (after the team filter, so never a
        teammate). A plain shot or missile deals its damage once, to the
        first Health body it touches (lowest entity id; it dies this step);
        a rubber one to each Health body it comes to touch (a pair touching
        last step too is not a new hit). Health's safe-wait applies. A
        non-player whose health a shot takes to 0 is deleted (a player's
        zero health ends the game instead). Shots and bodies already
        queued for deletion hit nothing.
        """
        world = self.world
        cols = world.columns
        if len(a) == 0 and len(self._touching.active) == 0:
            return  # no shot touches anything, and no rubber pair was touching: nothing to deal or forget
        shot = cols.column(SHOT)
        entity = cols.entity
        ea, eb = entity[a].astype(np.int64), entity[b].astype(np.int64)
        if len(a):
            hurt = world.has(Health, eb)
            pending = world.pending_delete_ids()
            if len(pending) and hurt.any():
                hurt &= ~np.isin(ea, pending) & ~np.isin(eb, pending)
            a, b, ea, eb = a[hurt], b[hurt], ea[hurt], eb[hurt]
        hits, touching = _kernels.shot_hits(ea, eb, shot[a], RUBBER, self._touching.active)
        self._touching.active = touching  # the rubber-Health pairs touching now, kept
        if len(hits) == 0:
            return
        damage = cols.column(SHOT_DAMAGE)[a[hits]]
        keep = damage > 0
        hits = hits[keep]
        if len(hits):
            self._deal(eb[hits], damage[keep], cols.column(SHOOTER)[a[hits]], cols.column(SHOT_WEAPON)[a[hits]])

    def _deal(self, victims: np.ndarray, amounts: np.ndarray, shooters: np.ndarray, weapons: np.ndarray) -> None:
        """Apply hits in order: Health.damage (safe-wait), then kills (deleted unless a player) and scores."""
        world = self.world
        counts = self._pending
        dead: list[int] = []
        for victim, amount, who, w in zip(victims.tolist(), amounts.tolist(), shooters.tolist(), weapons.tolist(),
                                          strict=True):  # bounded by this step's hits
            health = world.try_component(victim, Health)
            if health is None or health.dead or not health.damage(amount, world.time):
                continue
            counts.hits += 1
            if not health.dead:
                continue
            counts.kills += 1
            if world.try_component(victim, Player) is None:  # a player's zero health ends the game instead
                dead.append(victim)
            score = world.try_component(who, Score) if who >= 0 and world.exists(who) else None
            if score is not None and 0 <= w < len(self.weapons):
                score.add(self.weapons[w].kill_score, world.try_component(who, Health))
        if dead:
            world.delete_many_later(dead)


def _toward(aim: np.ndarray, d: np.ndarray, use: np.ndarray) -> None:
    """Set ``aim`` rows to the unit vectors along ``d`` where ``use`` and ``d`` is not zero."""
    length = np.hypot(d[:, 0], d[:, 1])
    ok = use & (length > 0) & np.isfinite(length)
    aim[ok] = d[ok] / length[ok, None]
