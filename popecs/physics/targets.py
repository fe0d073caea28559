"""Targets for forces and aims, resolved in bulk: the nearest of a set of points to each of many points.

:func:`nearest` is the one query: for ``n`` query points and ``m`` target
points it returns, per query, the index of the nearest target (``-1`` when
none lies within ``max_distance``) and the distance to it. It is compiled
(:func:`popecs.physics._target_kernels.nearest_grid`): the targets are
binned once into a uniform grid over their bounding box, about one per cell,
and each query searches rings of cells around its own, outward, until the
next ring cannot hold anything nearer. For targets spread over a plane that
is a few cells and a few targets per query, whatever ``m``: the work grows
with ``n + m``, never ``n * m``, and there is no Python loop per entity.
(Targets bunched in a few tight clumps far apart share few cells, and a
query near a clump then compares it with the whole clump.)

Ties (two targets at exactly the same distance) go to the lowest target
index, so a result depends only on the positions, never on sort history.

The target-seeking forces (:mod:`popecs.physics.steering`) name their
target in one of :data:`TARGET_KINDS` ways, and :func:`resolve_targets`
turns that into, per body, the row of its target, for all the bodies at once:

- ``"player"``: the player (the lowest entity id with the ``Player`` tag);
- ``"nearest"``: the nearest body with a tag (``tag = "Asteroid"``), found by
  :func:`nearest` (a body never targets itself);
- ``"entity"``: the entity called ``name`` (its :class:`~popecs.ecs.Name`
  component, which a configuration's prefabs give as the prefab name);
- ``"point"``: a fixed point (``point = [x, y]``);
- ``"chain"``: each body's own target, the entity id in its
  :data:`TARGET_COLUMN` column (``-1``: none), so segment ``i`` of a worm
  can aim at segment ``i - 1`` (:func:`link_chain` sets it).

Bodies do not see targets across a wrapping edge: distances are straight
lines inside the world.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from popecs.ecs import validate as v
from popecs.ecs.columns import ColumnSpec
from popecs.ecs.components import Name, Player, tag
from popecs.physics import _target_kernels

if TYPE_CHECKING:
    from popecs.ecs.world import World

__all__ = ["TARGET_COLUMN", "TARGET_KINDS", "Targets", "check_target", "link_chain", "nearest", "nearest_brute_force",
           "resolve_targets"]

#: how a force names its target (see the module's docs)
TARGET_KINDS = ("player", "nearest", "entity", "point", "chain")

#: the column holding each body's own target entity id (-1: none), for ``target = "chain"``
TARGET_COLUMN = "target_entity"
TARGET_COLUMN_SPEC = ColumnSpec(np.int64, (), -1)

_NO_EXCLUDE = np.empty(0, dtype=np.intp)


def _points(name: str, points: np.ndarray) -> np.ndarray:
    arr = np.ascontiguousarray(points, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"nearest: {name} must be an (n, 2) array of points, got shape {arr.shape}")
    return arr


def nearest(query_pos: np.ndarray, target_pos: np.ndarray, max_distance: float = math.inf, *,
            exclude: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """For each query point, the nearest target point within ``max_distance`` (inclusive).

    Returns ``(index, distance)``: ``index`` (n,) intp into ``target_pos``,
    ``-1`` where no target lies within ``max_distance``; ``distance`` (n,)
    float64, ``sqrt(dx*dx + dy*dy)`` to that target (``inf`` where none).
    Equal distances go to the lowest target index. ``exclude`` (optional,
    (n,) intp) names for each query one target index it must not get
    (``-1``: none), so a body looking among its own kind skips itself.
    """
    q = _points("query_pos", query_pos)
    t = _points("target_pos", target_pos)
    max_distance = float(max_distance)
    if math.isnan(max_distance) or max_distance < 0:
        raise ValueError(f"nearest: max_distance must be >= 0 (inf for no limit), got {max_distance!r}")
    n, m = len(q), len(t)
    index = np.full(n, -1, dtype=np.intp)
    dist = np.full(n, math.inf)
    if n == 0 or m == 0:
        return index, dist
    if exclude is None:
        skip = np.full(n, -1, dtype=np.intp)
    else:
        skip = np.ascontiguousarray(exclude, dtype=np.intp)
        if skip.shape != (n,):
            raise ValueError(f"nearest: exclude must have one index per query ({n}), got shape {skip.shape}")
    if not (np.isfinite(q).all() and np.isfinite(t).all()):
        raise ValueError("nearest: positions must be finite")
    _target_kernels.nearest_grid(np.ascontiguousarray(q[:, 0]), np.ascontiguousarray(q[:, 1]),
                                 np.ascontiguousarray(t[:, 0]), np.ascontiguousarray(t[:, 1]),
                                 max_distance * max_distance, skip, index, dist)
    return index, dist


def nearest_brute_force(query_pos: np.ndarray, target_pos: np.ndarray, max_distance: float = math.inf, *,
                        exclude: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The same answer as :func:`nearest` by comparing every pair (n * m work): the reference the tests use."""
    q = _points("query_pos", query_pos)
    t = _points("target_pos", target_pos)
    n, m = len(q), len(t)
    index = np.full(n, -1, dtype=np.intp)
    dist = np.full(n, math.inf)
    if n == 0 or m == 0:
        return index, dist
    dx = t[None, :, 0] - q[:, None, 0]
    dy = t[None, :, 1] - q[:, None, 1]
    d2 = dx * dx + dy * dy
    within = d2 <= float(max_distance) ** 2
    if exclude is not None:
        ex = np.asarray(exclude, dtype=np.intp)
        rows = np.flatnonzero(ex >= 0)
        within[rows, ex[rows]] = False
    d2 = np.where(within, d2, math.inf)
    best = np.argmin(d2, axis=1)  # the first (lowest index) of equal minima
    found = within[np.arange(n), best]
    index[found] = best[found]
    dist[found] = np.sqrt(d2[np.arange(n), best][found])
    return index, dist


def check_target(owner: str, target: str, tag_name: str, name: str, point: Any,
                 max_distance: Any) -> tuple[str, str, str, tuple[float, float], float]:
    """The target settings of force ``owner`` checked: (target, tag, name, point, max_distance).

    Raises ComponentValueError naming the setting: ``target`` must be one of
    :data:`TARGET_KINDS`; ``"nearest"`` needs a tag (an identifier),
    ``"entity"`` a name; ``max_distance`` is a number > 0 or inf.
    """
    if target not in TARGET_KINDS:
        raise v.ComponentValueError(f"{owner}.target must be one of {', '.join(TARGET_KINDS)}, got {target!r}")
    if not isinstance(tag_name, str) or (tag_name and not tag_name.isidentifier()):
        raise v.ComponentValueError(f"{owner}.tag must be a tag name (an identifier such as \"Asteroid\"), "
                                    f"got {tag_name!r}")
    if target == "nearest" and not tag_name:
        raise v.ComponentValueError(f"{owner}.tag must name the tag to look for when target = \"nearest\" "
                                    "(e.g. tag = \"Asteroid\")")
    if not isinstance(name, str):
        raise v.ComponentValueError(f"{owner}.name must be an entity name (a string), got {name!r}")
    if target == "entity" and not name:
        raise v.ComponentValueError(f"{owner}.name must name the entity when target = \"entity\" "
                                    "(a prefab's entities are named after the prefab, e.g. name = \"sun\")")
    where = v.vec2(f"{owner}.point", point)
    reach = v.non_negative(f"{owner}.max_distance", max_distance, allow_inf=True)
    if reach == 0:
        raise v.ComponentValueError(f"{owner}.max_distance must be > 0 (inf: no limit), got {max_distance!r}")
    return target, tag_name, name, where, reach


@dataclass
class Targets:
    """Where each body's target is: ``index[i]`` is a row of ``pos`` / ``vel`` / ``mass`` / ``heading`` or -1.

    For body targets those arrays are the world's columns themselves (no
    copy); for a fixed point they hold that one point (at rest, mass 1).
    """

    pos: np.ndarray
    vel: np.ndarray
    mass: np.ndarray
    heading: np.ndarray
    index: np.ndarray


class NamedEntity:
    """Finds the entity called ``name``: the lowest live id whose Name is ``name``, remembered between steps.

    The remembered id is checked (still alive, still so named) each step, so
    the search over every Name (a Python loop) runs only when that entity is
    gone, and then once per change of the world's entities.
    """

    def __init__(self, name: str) -> None:
        self.name = name
        self.entity = -1

    def find(self, world: World) -> int:
        """The entity's id, or -1 when no live entity has that name."""
        e = self.entity
        if e >= 0 and world.exists(e):
            comp = world.try_component(e, Name)
            if comp is not None and comp.value == self.name:
                return e
        self.entity = int(world.cached(("popecs.named", self.name), lambda: self._search(world)))
        return self.entity

    def _search(self, world: World) -> int:
        found = [e for e, comp in world.query(Name) if comp.value == self.name]
        return min(found) if found else -1


def _body_targets(world: World, index: np.ndarray) -> Targets:
    cols = world.columns
    return Targets(cols.pos, cols.vel, cols.mass, cols.heading, index)


def resolve_targets(world: World, rows: np.ndarray, target: str, tag_name: str = "",
                    named: NamedEntity | None = None, point: tuple[float, float] = (0.0, 0.0),
                    max_distance: float = math.inf) -> Targets:
    """The target of each body in ``rows`` (ascending rows of the world's columns), all at once.

    ``target`` is one of :data:`TARGET_KINDS`; ``tag_name`` is the tag for
    ``"nearest"``, ``named`` the finder for ``"entity"``. A target farther
    than ``max_distance`` counts as none (``index`` -1), as does a body
    that would target itself.
    """
    k = len(rows)
    cols = world.columns
    if target == "point":
        out = Targets(np.array([point], dtype=np.float64), np.zeros((1, 2)), np.ones(1), np.zeros(1),
                      np.zeros(k, dtype=np.intp))
    elif target == "nearest":
        found = world.rows_with(tag(tag_name))
        index = np.full(k, -1, dtype=np.intp)
        if len(found):
            exclude = np.searchsorted(found, rows).astype(np.intp)  # where each body would sit among the found
            exclude[exclude >= len(found)] = 0
            exclude = np.where(found[exclude] == rows, exclude, -1)
            hit, _ = nearest(cols.pos[rows], cols.pos[found], max_distance, exclude=exclude)
            got = hit >= 0
            index[got] = found[hit[got]]
        return _body_targets(world, index)
    else:
        if target == "chain":
            ids = cols.column(TARGET_COLUMN)[rows]
            index = world.rows_of(ids, missing=-1).astype(np.intp, copy=False)
            index[ids < 0] = -1
        else:
            entity = world.first(Player) if target == "player" else (named.find(world) if named else -1)
            row = world.rows_of([entity], missing=-1)[0] if entity is not None and entity >= 0 else -1
            index = np.full(k, row, dtype=np.intp)
        index[index == rows] = -1  # nobody is its own target
        out = _body_targets(world, index)
    if math.isfinite(max_distance) and k:
        here = cols.pos[rows]
        there = out.pos[np.maximum(out.index, 0)]
        dx = there[:, 0] - here[:, 0]
        dy = there[:, 1] - here[:, 1]
        out.index[dx * dx + dy * dy > max_distance * max_distance] = -1
    return out


def link_chain(world: World, entities: Any) -> None:
    """Make ``entities`` a chain: each one after the first targets the one before it (``target = "chain"``).

    The first keeps its target (a chain's leader is moved by its own forces).
    Sets the :data:`TARGET_COLUMN` column (added if the world lacks it) in one gather.
    """
    ids = np.asarray(entities, dtype=np.int64).reshape(-1)
    world.add_column(TARGET_COLUMN, TARGET_COLUMN_SPEC)
    if len(ids) < 2:
        return
    rows = world.rows_of(ids[1:])
    world.columns.column(TARGET_COLUMN)[rows] = ids[:-1]
