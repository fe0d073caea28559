"""Teams: pairs that never collide because one is a shot of the other's team (or both are shots of one team).

A world that uses teams has an int32 ``team`` column (added by
:func:`add_team_column`; the combat plugin does it). A body's value says
what it is:

- ``0``: on no team (the default): it collides as its layers say;
- ``+k``: a member of team ``k`` (a ship, a UFO, their escorts);
- ``-k``: a shot of team ``k`` (a bullet, a missile).

Two bodies never make a contact, so get no response and no handler event,
when they share a team number ``k != 0`` and at least one of them is a shot:
a team's bullets pass through their shooter, its teammates and each other,
while teammates still bump one another and everything else goes by the
layers. (Box2D's collision groups do the same with one signed group per
body, but there equal negative groups also keep teammates apart.)

The filter runs on the step's contacts, right after the broadphase and
narrowphase, before the response: a world without a ``team`` column pays
nothing, one with it pays one compiled pass over the contacts.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from popecs.collisions._team_kernels import teammate_pairs
from popecs.collisions.narrowphase import Contacts
from popecs.ecs.columns import ColumnSpec

if TYPE_CHECKING:
    from popecs.ecs.world import World

#: the column holding each body's team (0 none, +k member of team k, -k a shot of team k)
TEAM = "team"
TEAM_SPEC = ColumnSpec(np.int32, (), 0)


def add_team_column(world: World) -> None:
    """Give ``world`` its ``team`` column (every body on no team until set); calling it again is harmless."""
    world.add_column(TEAM, TEAM_SPEC)


def teammates(team: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Which row pairs (i, j) the team rule keeps apart: the same team ``k != 0`` and at least one a shot (< 0)."""
    ti, tj = team[i], team[j]
    apart: np.ndarray = (ti != 0) & (np.abs(ti) == np.abs(tj)) & ((ti < 0) | (tj < 0))
    return apart


def drop_teammates(contacts: Contacts, team: np.ndarray, overlapping: int) -> tuple[Contacts, int]:
    """``contacts`` less the pairs :func:`teammates` keeps apart, and how many of those left overlap.

    ``overlapping`` is how many of ``contacts`` overlap (returned as is when none is dropped).
    """
    if len(contacts) == 0:
        return contacts, overlapping
    apart, n_apart, kept_overlapping = teammate_pairs(team, contacts.i, contacts.j, contacts.depth)
    if n_apart == 0:
        return contacts, overlapping
    return contacts.select(~apart), kept_overlapping
