"""The ECS core: a World (esper + numpy columns), handle components, plain components, systems."""
from popecs.ecs.body import BodySpec
from popecs.ecs.columns import CORE_COLUMNS, Columns, ColumnSpec
from popecs.ecs.components import (COMPONENT_TYPES, SAFE_WAIT, Counters, Health, Name, Player, Score,
                                   component, tag)
from popecs.ecs.handles import Acceleration, Body, Lifetime, RowRef, Transform, Vec2View, Velocity
from popecs.ecs.system import System
from popecs.ecs.validate import EDGE_NAMES, ComponentValueError, DeadEntityError
from popecs.ecs.world import World

__all__ = [
    "Acceleration", "Body", "BodySpec", "COMPONENT_TYPES", "CORE_COLUMNS", "Columns", "ColumnSpec",
    "ComponentValueError", "Counters", "DeadEntityError", "EDGE_NAMES", "Health", "Lifetime", "Name",
    "Player", "RowRef", "SAFE_WAIT", "Score", "System", "Transform", "Vec2View", "Velocity", "World",
    "component", "tag",
]
