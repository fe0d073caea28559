"""Light esper components that read and write one entity's row of the columns.

A handle (:class:`Transform`, :class:`Velocity`, :class:`Acceleration`,
:class:`Body`, :class:`Lifetime`) holds a :class:`RowRef`: the entity id and
the world's entity -> row table. When rows move (a flush fills holes from
the tail) the world writes the table, so handles stay valid; when the
entity is deleted its slot says -1 and any use raises
:class:`~popecs.ecs.validate.DeadEntityError`. Handles are made when asked
for (``world.body(e)``, ``esper.component_for_entity(e, Body)``), not at
spawn (see :mod:`popecs.ecs.packed`).

Game code reads like plain objects: ``esper.component_for_entity(e,
Velocity).x = 3`` or ``world.body(e).velocity.x = 3``.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any
from collections.abc import Callable, Iterator

import numpy as np

from popecs.ecs import validate as v
from popecs.ecs.columns import Columns

if TYPE_CHECKING:
    from popecs.ecs.kinds import RowTable


class RowRef:
    """Where an entity's hot state lives: its columns and, through the world's entity -> row table, its row.

    ``row`` is -1 once the entity was deleted (or the world reset or
    reloaded: a new table), so a stale handle never reads another entity's row.
    """

    __slots__ = ("entity", "rows", "columns")

    def __init__(self, entity: int, rows: RowTable, columns: Columns) -> None:
        self.entity = entity
        self.rows = rows
        self.columns = columns

    @property
    def row(self) -> int:
        """The entity's current row (-1: deleted)."""
        return self.rows.row(self.entity)

    def live_row(self) -> int:
        """The current row, or DeadEntityError if the entity was deleted."""
        row = self.rows.row(self.entity)
        if row < 0:
            raise v.DeadEntityError(f"entity {self.entity} was deleted; its handle can no longer be used")
        return row


class Vec2View:
    """A writable (x, y) view of one row of a 2-wide column."""

    __slots__ = ("_ref", "_column")

    def __init__(self, ref: RowRef, column: str) -> None:
        self._ref = ref
        self._column = column

    def _arr(self) -> np.ndarray:
        return self._ref.columns.raw(self._column)

    @property
    def x(self) -> float:
        """The x component."""
        return float(self._arr()[self._ref.live_row(), 0])

    @x.setter
    def x(self, value: float) -> None:
        row = self._ref.live_row()
        self._arr()[row, 0] = v.finite_scalar(f"{self._column}.x", value)

    @property
    def y(self) -> float:
        """The y component."""
        return float(self._arr()[self._ref.live_row(), 1])

    @y.setter
    def y(self, value: float) -> None:
        row = self._ref.live_row()
        self._arr()[row, 1] = v.finite_scalar(f"{self._column}.y", value)

    def set(self, value: Any) -> None:
        """Assign both components from a pair."""
        row = self._ref.live_row()
        self._arr()[row] = v.vec2(self._column, value)

    def __iter__(self) -> Iterator[float]:
        row = self._ref.live_row()
        return iter((float(self._arr()[row, 0]), float(self._arr()[row, 1])))

    def __array__(self, dtype: Any = None, copy: bool | None = None) -> np.ndarray:
        out: np.ndarray = self._arr()[self._ref.live_row()].copy()
        return out if dtype is None else out.astype(dtype)

    def __len__(self) -> int:
        return 2

    def __getitem__(self, i: int) -> float:
        value: float = tuple(self)[i]
        return value

    def __repr__(self) -> str:
        x, y = self
        return f"({x:g}, {y:g})"

    def __eq__(self, other: object) -> bool:
        try:
            return tuple(self) == tuple(other)  # type: ignore[arg-type]
        except TypeError:
            return NotImplemented


def _scalar(column: str, check: Callable[[str, Any], Any], convert: Callable[[Any], Any] = float,
            doc: str = "") -> property:
    def get(self: _RowHandle) -> Any:
        return convert(self._ref.columns.raw(column)[self._ref.live_row()])

    def put(self: _RowHandle, value: Any) -> None:
        row = self._ref.live_row()
        self._ref.columns.raw(column)[row] = check(column, value)

    return property(get, put, doc=doc or f"This entity's {column}.")


def _vector(column: str, doc: str = "") -> property:
    def get(self: _RowHandle) -> Vec2View:
        self._ref.live_row()
        return Vec2View(self._ref, column)

    def put(self: _RowHandle, value: Any) -> None:
        Vec2View(self._ref, column).set(value)

    return property(get, put, doc=doc or f"This entity's {column} as a writable (x, y).")


def _axis(column: str, axis: str, doc: str) -> property:
    return property(lambda self: getattr(Vec2View(self._ref, column), axis),
                    lambda self, value: setattr(Vec2View(self._ref, column), axis, value), doc=doc)


def _edge_name(code: Any) -> str:
    return v.EDGE_NAMES[int(code)]


class _RowHandle:
    """Base of the handle components: holds the shared RowRef."""

    __slots__ = ("_ref",)

    def __init__(self, ref: RowRef) -> None:
        self._ref = ref

    @property
    def entity(self) -> int:
        """The entity this handle belongs to."""
        return self._ref.entity

    @property
    def row(self) -> int:
        """The entity's current row in the columns (changes when rows move)."""
        return self._ref.live_row()

    @property
    def alive(self) -> bool:
        """False once the entity was deleted."""
        return self._ref.row >= 0

    def __eq__(self, other: object) -> bool:
        """Handles are equal when they are the same kind of handle onto the same entity of the same world.

        A packed body's handles are made on demand (see :mod:`popecs.ecs.packed`),
        so two look-ups may give two objects: they compare (and hash) alike.
        """
        if type(other) is not type(self):
            return NotImplemented
        mine, theirs = self._ref, other._ref
        return bool(mine.entity == theirs.entity and mine.rows is theirs.rows)

    def __hash__(self) -> int:
        return hash((type(self), self._ref.entity))

    def __repr__(self) -> str:
        state = f"row {self._ref.row}" if self._ref.row >= 0 else "deleted"
        return f"{type(self).__name__}(entity={self._ref.entity}, {state})"


class Transform(_RowHandle):
    """Where a body is and which way it faces (radians, 0 = +x)."""

    __slots__ = ()
    position = _vector("pos", "Position in world units.")
    heading = _scalar("heading", v.finite_scalar, doc="Facing angle in radians.")


class Velocity(_RowHandle):
    """A body's velocity in world units per second."""

    __slots__ = ()
    x = _axis("vel", "x", "vx")
    y = _axis("vel", "y", "vy")
    value = _vector("vel", "The velocity as a writable (x, y).")


class Acceleration(_RowHandle):
    """A body's own acceleration (thrust from listeners or rules); forces add to it each step."""

    __slots__ = ()
    x = _axis("acc", "x", "ax")
    y = _axis("acc", "y", "ay")
    value = _vector("acc", "The acceleration as a writable (x, y).")


class Body(_RowHandle):
    """A body's physical make-up, plus shortcuts to its motion for rule code."""

    __slots__ = ()
    radius = _scalar("radius", v.positive, doc="Radius in world units (> 0).")
    mass = _scalar("mass", v.positive, doc="Mass (> 0); prefabs derive it as density * radius**3.")
    bounciness = _scalar("bounciness", v.unit_interval, doc="Fraction of normal speed kept on a bounce, in [0, 1].")
    max_speed = _scalar("max_speed", lambda f, x: v.non_negative(f, x, allow_inf=True),
                        doc="Speed limit (units/s); inf for none.")
    fixed = _scalar("fixed", lambda f, x: bool(x), bool,
                    "Fixed bodies never move and keep their velocity in collisions.")
    absorber = _scalar("absorber", lambda f, x: bool(x), bool, "Absorbers keep their velocity in collisions.")
    edge_x = _scalar("edge_x", v.edge_code, _edge_name, "Edge strategy on the left/right border.")
    edge_y = _scalar("edge_y", v.edge_code, _edge_name, "Edge strategy on the bottom/top border.")
    layer = _scalar("layer", v.bits, int, "Collision layers this body is on (bits).")
    mask = _scalar("mask", v.bits, int, "Collision layers this body collides with (bits).")
    position = _vector("pos")
    velocity = _vector("vel")
    acceleration = _vector("acc")

    @property
    def edge(self) -> str | tuple[str, str]:
        """The edge strategy: one name when both axes agree, else (x, y)."""
        ex, ey = self.edge_x, self.edge_y
        return ex if ex == ey else (ex, ey)

    @edge.setter
    def edge(self, value: Any) -> None:
        ex, ey = (value, value) if isinstance(value, (str, int)) else tuple(value)
        self.edge_x, self.edge_y = ex, ey

    @property
    def bottom(self) -> float:
        """The lowest point of the body (y - radius), used by jump tests."""
        row = self._ref.live_row()
        cols = self._ref.columns
        return float(cols.raw("pos")[row, 1] - cols.raw("radius")[row])

    @property
    def speed(self) -> float:
        """Current speed."""
        row = self._ref.live_row()
        return float(np.hypot(*self._ref.columns.raw("vel")[row]))


class Lifetime(_RowHandle):
    """How long a body has lived and may live (inf: forever); it is deleted when age reaches lifetime."""

    __slots__ = ()
    age = _scalar("age", v.non_negative, doc="Seconds since spawn.")
    lifetime = _scalar("lifetime", lambda f, x: v.non_negative(f, x, allow_inf=True),
                       doc="Seconds the body may live (inf: forever).")


HANDLE_TYPES = (Transform, Velocity, Acceleration, Body, Lifetime)
