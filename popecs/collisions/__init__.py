"""Collisions: bulk broadphase and physical response over the columns, static walls, typed rule handlers.

One step (:class:`CollisionSystem`, priority COLLISIONS) is broadphase ->
narrowphase -> response -> walls -> handlers::

    collisions = collision_plugin(world)                  # one per world; run it with the other systems
    collisions.on(Player, Ball, eat)                      # handler(world, contact), on enter
    collisions.on_stay(Ball, Ball, rub, bulk=True)        # handler(world, events): all pairs as arrays
    collisions.on_exit(Player, Hoop, leave)               # also on_stay
    collisions.add_wall(0, -1, 100, 0, bounciness=0.8)    # a static box wall
    BodySpec(..., extra={"solid": False})                 # a sensor: events, no physical response
    BodySpec(..., layer=BALL, mask=PLAYER | GROUND)       # which pairs are considered at all

A pair (i, j) is considered when ``layer[i] & mask[j]`` and ``layer[j] & mask[i]``.
"""
from popecs.collisions.broadphase import SweepBroadphase, brute_force_pairs, candidate_pairs, layers_match
from popecs.collisions.handlers import CollisionHandlerError, Contact, ContactEvents, HandlerRegistry, Rule
from popecs.collisions.narrowphase import COINCIDENT_NORMAL, Contacts, circle_contacts
from popecs.collisions.response import resolve
from popecs.collisions.system import SOLID, CollisionStats, CollisionSystem, collision_plugin, collisions_of
from popecs.collisions.walls import Wall, Walls

__all__ = [
    "COINCIDENT_NORMAL", "CollisionHandlerError", "CollisionStats", "CollisionSystem", "Contact", "ContactEvents",
    "Contacts",
    "HandlerRegistry", "Rule", "SOLID", "SweepBroadphase", "Wall", "Walls", "brute_force_pairs",
    "candidate_pairs", "circle_contacts", "collision_plugin", "collisions_of", "layers_match", "resolve",
]
