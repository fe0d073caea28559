"""Shooting: Pop's cCritterArmed as columns and one system (weapons, teams, bullets, missiles, damage).

``armed = { bullet = "shot", aim = "heading" }`` on a prefab arms it (see
:mod:`popecs.combat.config`); from Python, an :class:`ArmedSystem` with
:class:`Armed` loadouts of :class:`Weapon` s and a shot spawner
(:func:`body_spawner`). Shots never hit their own team
(:mod:`popecs.collisions.teams`).
"""
from popecs.combat.system import ArmedSystem, ShotCounts, Shot, add_combat_columns, body_spawner
from popecs.combat.weapons import AIMS, KINDS, MAX_WEAPONS, Armed, Weapon

__all__ = ["AIMS", "KINDS", "MAX_WEAPONS", "Armed", "ArmedSystem", "Shot", "ShotCounts", "Weapon",
           "add_combat_columns", "body_spawner"]
