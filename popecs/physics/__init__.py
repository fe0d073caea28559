"""Physics: forces, the border and edge strategies, integration systems, targets."""
from popecs.physics.border import BOUNCE, CLAMP, DIE, WRAP, Border, WorldShape, apply_edges
from popecs.physics.forces import FORCE_TYPES, Drag, Force, Gravity, PointGravity
from popecs.physics.steering import Evade, ObjectGravity, Seek, Spring, TargetedForce, Vortex
from popecs.physics.systems import AgeSystem, ForceSystem, IntegrateSystem, LifecycleSystem, physics_systems
from popecs.physics.targets import TARGET_COLUMN, TARGET_KINDS, link_chain, nearest

__all__ = ["AgeSystem", "BOUNCE", "Border", "CLAMP", "DIE", "Drag", "Evade", "FORCE_TYPES", "Force", "ForceSystem",
           "Gravity", "IntegrateSystem", "LifecycleSystem", "ObjectGravity", "PointGravity", "Seek", "Spring",
           "TARGET_COLUMN", "TARGET_KINDS", "TargetedForce", "Vortex", "WRAP", "WorldShape", "apply_edges",
           "link_chain", "nearest", "physics_systems"]
