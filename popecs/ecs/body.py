"""BodySpec: the validated description of a new body's hot state (one row of the columns)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from popecs.ecs import validate as v


@dataclass
class BodySpec:
    """Everything a new body's row holds. Every field is checked when the row is made.

    ``mass`` defaults to ``density * radius**3`` (Pop's rule). ``edge`` is one
    strategy name for both axes or an (x, y) pair. ``forces`` names world
    forces (see :meth:`popecs.ecs.world.World.add_force`). ``extra`` sets
    columns other concerns added (e.g. sprite colour).
    """

    position: tuple[float, float] = (0.0, 0.0)
    velocity: tuple[float, float] = (0.0, 0.0)
    acceleration: tuple[float, float] = (0.0, 0.0)
    heading: float = 0.0
    radius: float = 0.5
    mass: float | None = None
    density: float = 1.0
    bounciness: float = 1.0
    max_speed: float = 3.0
    fixed: bool = False
    absorber: bool = False
    edge: Any = "bounce"
    lifetime: float = math.inf
    forces: tuple[str, ...] = ()
    layer: int = 1
    mask: int = 0xFFFFFFFF
    extra: dict[str, Any] = field(default_factory=dict)

    def row_values(self, force_bits: dict[str, int], where: str = "body") -> dict[str, Any]:
        """The column values for this body, validated; ``where`` prefixes error messages."""
        def f(name: str) -> str:
            return f"{where}.{name}"

        radius = v.positive(f("radius"), self.radius)
        if self.mass is not None:
            mass = v.positive(f("mass"), self.mass)
        else:
            density = v.positive(f("density"), self.density)
            mass = density * radius * radius * radius  # float multiplication overflows to inf, never raises
            if not math.isfinite(mass) or mass <= 0:
                raise v.ComponentValueError(f"{f('mass')} = density * radius**3 = {density!r} * {radius!r}**3 "
                                            f"is not a finite positive number; give a smaller radius or a mass")
        if isinstance(self.edge, (str, int)):
            ex = ey = self.edge
        else:
            try:
                ex, ey = self.edge
            except (TypeError, ValueError):
                raise v.ComponentValueError(
                    f"{f('edge')} must be a strategy name or an (x, y) pair, got {self.edge!r}") from None
        mask_bits = 0
        for name in self.forces:
            if name not in force_bits:
                raise v.ComponentValueError(
                    f"{f('forces')} names unknown force {name!r}; world forces: {', '.join(force_bits) or '(none)'}")
            mask_bits |= 1 << force_bits[name]
        pos = v.vec2(f("position"), self.position)
        heading = v.finite_scalar(f("heading"), self.heading)
        values = {
            "pos": pos,
            "prev_pos": pos,
            "vel": v.vec2(f("velocity"), self.velocity),
            "acc": v.vec2(f("acceleration"), self.acceleration),
            "heading": heading,
            "prev_heading": heading,
            "radius": radius,
            "mass": mass,
            "bounciness": v.unit_interval(f("bounciness"), self.bounciness),
            "max_speed": v.non_negative(f("max_speed"), self.max_speed, allow_inf=True),
            "fixed": bool(self.fixed),
            "absorber": bool(self.absorber),
            "edge_x": v.edge_code(f("edge"), ex),
            "edge_y": v.edge_code(f("edge"), ey),
            "age": 0.0,
            "lifetime": v.non_negative(f("lifetime"), self.lifetime, allow_inf=True),
            "forces": mask_bits,
            "layer": v.bits(f("layer"), self.layer),
            "mask": v.bits(f("mask"), self.mask),
        }
        for key, value in self.extra.items():
            if key in values:
                raise v.ComponentValueError(f"{f('extra')} may not override core column {key!r}")
            values[key] = value
        return values
