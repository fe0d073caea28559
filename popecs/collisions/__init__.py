"""Collisions: bulk broadphase and physical response over the columns, static walls, typed rule handlers.

A game gets the system with ``collisions = collision_plugin(world)``, runs it
with its other systems, and registers rules with
``collisions.on(Player, Ball, handler)``. Bodies opt out of the physical
response (sensors) with ``BodySpec(extra={"solid": False})``; which pairs
are considered at all is set by the body's ``layer`` / ``mask`` bits.
"""
from popecs.collisions.broadphase import SweepBroadphase, brute_force_pairs, candidate_pairs, layers_match
from popecs.collisions.handlers import CollisionHandlerError, Contact, HandlerRegistry, Rule
from popecs.collisions.narrowphase import COINCIDENT_NORMAL, Contacts, circle_contacts
from popecs.collisions.response import resolve
from popecs.collisions.system import SOLID, CollisionStats, CollisionSystem, collision_plugin, collisions_of
from popecs.collisions.walls import Wall, Walls

__all__ = [
    "COINCIDENT_NORMAL", "CollisionHandlerError", "CollisionStats", "CollisionSystem", "Contact", "Contacts",
    "HandlerRegistry", "Rule", "SOLID", "SweepBroadphase", "Wall", "Walls", "brute_force_pairs",
    "candidate_pairs", "circle_contacts", "collision_plugin", "collisions_of", "layers_match", "resolve",
]
