"""Physics: forces, the border and edge strategies, integration systems."""
from popecs.physics.border import BOUNCE, CLAMP, DIE, WRAP, Border, WorldShape, apply_edges
from popecs.physics.forces import FORCE_TYPES, Drag, Force, Gravity, PointGravity
from popecs.physics.systems import AgeSystem, ForceSystem, IntegrateSystem, LifecycleSystem, physics_systems

__all__ = ["AgeSystem", "BOUNCE", "Border", "CLAMP", "DIE", "Drag", "FORCE_TYPES", "Force", "ForceSystem",
           "Gravity", "IntegrateSystem", "LifecycleSystem", "PointGravity", "WRAP", "WorldShape", "apply_edges",
           "physics_systems"]
