"""Structure-of-arrays storage for the hot numeric state of every body.

Each named column is one numpy array whose row ``i`` belongs to the entity
``columns.entity[i]``. Rows stay dense: removing a row moves the last row
into the hole. Systems read and write whole columns (``columns.pos[:n]``);
game code goes through the light handles in :mod:`popecs.ecs.handles`.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any
from collections.abc import Callable

import numpy as np

from popecs.ecs._kernels import MOVE_BATCH, move_rows_of

#: the placeholder block a batch of fewer than MOVE_BATCH columns is padded with (never touched)
_NO_BLOCK = np.zeros((1, 1), dtype=np.uint8)


def sorted_unique(values: np.ndarray) -> np.ndarray:
    """``np.unique(values)`` for a 1-D array: a sort and a mask (numpy 2's hashing unique is ~10x slower at 1,000)."""
    ordered = np.sort(values, kind="stable")
    if len(ordered) < 2:
        return ordered
    keep = np.empty(len(ordered), dtype=bool)
    keep[0] = True
    np.not_equal(ordered[1:], ordered[:-1], out=keep[1:])
    return ordered[keep]


@dataclass(frozen=True)
class ColumnSpec:
    """How one column is laid out: element dtype, trailing shape and default value."""

    dtype: Any
    shape: tuple[int, ...] = ()
    default: Any = 0


#: The columns every body has. Other concerns may add their own with
#: :meth:`Columns.add_column` (the renderer adds sprite columns, for example).
CORE_COLUMNS: dict[str, ColumnSpec] = {
    "pos": ColumnSpec(np.float64, (2,)),
    "prev_pos": ColumnSpec(np.float64, (2,)),
    "vel": ColumnSpec(np.float64, (2,)),
    "acc": ColumnSpec(np.float64, (2,)),          # the body's own acceleration (listeners, thrust)
    "force_acc": ColumnSpec(np.float64, (2,)),    # sum of forces / mass, recomputed each step
    "heading": ColumnSpec(np.float64),
    "prev_heading": ColumnSpec(np.float64),
    "radius": ColumnSpec(np.float64, (), 0.5),
    "mass": ColumnSpec(np.float64, (), 1.0),
    "bounciness": ColumnSpec(np.float64, (), 1.0),
    "max_speed": ColumnSpec(np.float64, (), 3.0),
    "fixed": ColumnSpec(np.bool_, (), False),
    "absorber": ColumnSpec(np.bool_, (), False),
    "edge_x": ColumnSpec(np.int8),
    "edge_y": ColumnSpec(np.int8),
    "age": ColumnSpec(np.float64),
    "lifetime": ColumnSpec(np.float64, (), np.inf),
    "forces": ColumnSpec(np.uint32),              # bit i = world force i acts on this body
    "layer": ColumnSpec(np.uint32, (), 1),        # collision layer bits this body is on
    "mask": ColumnSpec(np.uint32, (), 0xFFFFFFFF),  # collision layers this body collides with
}


class Columns:
    """Dense, growable numpy columns with one row per live body.

    ``len(columns)`` is the number of live rows; ``columns.<name>`` is the
    live slice of that column (a view, writable). ``columns.entity[i]`` is
    the esper entity id owning row ``i``.
    """

    def __init__(self, capacity: int = 1024, specs: dict[str, ColumnSpec] | None = None) -> None:
        self._capacity = max(16, int(capacity))
        self._n = 0
        self._specs: dict[str, ColumnSpec] = {}
        self._data: dict[str, np.ndarray] = {}
        self._entity = np.zeros(self._capacity, dtype=np.int64)
        self._private: dict[str, np.ndarray] = {}
        self._bytes: list[np.ndarray] | None = None  # every numeric array seen as (rows, row bytes), for moves
        self._batches: list[tuple[int, tuple[np.ndarray, ...]]] | None = None  # _bytes in batches
        self._private_default: dict[str, Any] = {}
        self.on_move: Callable[[int, int, int], None] | None = None  # (entity, old_row, new_row)
        for name, spec in (specs or CORE_COLUMNS).items():
            self.add_column(name, spec)

    # -- schema ---------------------------------------------------------------
    def add_column(self, name: str, spec: ColumnSpec) -> None:
        """Add a column (every existing row gets the default). Re-adding the same spec is a no-op."""
        if name in self._specs:
            if self._specs[name] != spec:
                raise ValueError(f"column {name!r} already exists with spec {self._specs[name]}, not {spec}")
            return
        if name.startswith("_") or name in ("entity", "names", "add_column", "append", "remove"):
            raise ValueError(f"column name {name!r} is reserved")
        arr = np.empty((self._capacity, *spec.shape), dtype=spec.dtype)
        arr[...] = spec.default
        self._specs[name] = spec
        self._data[name] = arr
        self._bytes = None

    def add_private(self, name: str, dtype: Any, default: Any) -> None:
        """Add a private per-row array: moved with the rows, but not a column (not in ``names`` or snapshots).

        The world keeps its packed bodies' components in two of them (see
        :mod:`popecs.ecs.packed`). New rows and rows freed by a removal get
        ``default`` (so an object array lets go of what the gone rows held).
        """
        if name in self._private:
            return
        arr = np.empty(self._capacity, dtype=dtype)
        arr[...] = default
        self._private[name] = arr
        self._private_default[name] = default
        self._bytes = None

    def private(self, name: str) -> np.ndarray:
        """The live slice of private array ``name``."""
        return self._private[name][: self._n]

    def raw_private(self, name: str) -> np.ndarray:
        """The whole backing array of private array ``name``, capacity rows long."""
        return self._private[name]

    @property
    def names(self) -> list[str]:
        """Names of all columns, in the order they were added."""
        return list(self._specs)

    def has_column(self, name: str) -> bool:
        """Whether there is a column ``name`` (no list of the names made)."""
        return name in self._specs

    def spec(self, name: str) -> ColumnSpec:
        """The layout of column ``name``."""
        return self._specs[name]

    # -- access ---------------------------------------------------------------
    def __len__(self) -> int:
        return self._n

    def __getattr__(self, name: str) -> np.ndarray:
        data = self.__dict__.get("_data")
        if data is not None and name in data:
            column: np.ndarray = data[name][: self._n]
            return column
        raise AttributeError(f"Columns has no column {name!r}; known columns: {', '.join(self._specs)}")

    def column(self, name: str) -> np.ndarray:
        """The live slice of column ``name`` (same as attribute access)."""
        try:
            return self._data[name][: self._n]
        except KeyError:
            raise KeyError(f"no column {name!r}; known columns: {', '.join(self._specs)}") from None

    def raw(self, name: str) -> np.ndarray:
        """The whole backing array of a column, capacity rows long (for handles)."""
        return self._data[name]

    @property
    def entity(self) -> np.ndarray:
        """Entity id of each live row."""
        return self._entity[: self._n]

    # -- rows -----------------------------------------------------------------
    def append(self, entity: int, values: dict[str, Any]) -> int:
        """Add a row for ``entity`` with ``values`` (others default); returns the row index."""
        if self._n == self._capacity:
            self._grow(self._capacity * 2)
        row = self._n
        self._n += 1
        self._entity[row] = entity
        for name, arr in self._data.items():
            arr[row] = values[name] if name in values else self._specs[name].default
        for name, arr in self._private.items():
            arr[row] = self._private_default[name]
        unknown = set(values) - set(self._data)
        if unknown:
            self._n -= 1
            raise KeyError(f"unknown column(s) {sorted(unknown)}; known columns: {', '.join(self._specs)}")
        return row

    def append_many(self, entities: np.ndarray, values: dict[str, Any]) -> np.ndarray:
        """Add one row per entity in ``entities``; returns the new rows (a contiguous range).

        Each value is one row's value (broadcast to every new row) or an
        array with one entry per new row; columns not named get their default.
        """
        entities = np.asarray(entities, dtype=np.int64).reshape(-1)
        unknown = set(values) - set(self._data)
        if unknown:
            raise KeyError(f"unknown column(s) {sorted(unknown)}; known columns: {', '.join(self._specs)}")
        m = len(entities)
        start, stop = self._n, self._n + m
        if stop > self._capacity:
            self._grow(max(stop, self._capacity * 2))
        for name, arr in self._data.items():
            arr[start:stop] = values[name] if name in values else self._specs[name].default
        for name, arr in self._private.items():
            arr[start:stop] = self._private_default[name]
        self._entity[start:stop] = entities
        self._n = stop
        return np.arange(start, stop, dtype=np.intp)

    def remove(self, row: int) -> None:
        """Remove ``row``, moving the last row into its place (reported via ``on_move``)."""
        last = self._n - 1
        if not 0 <= row <= last:
            raise IndexError(f"row {row} out of range 0..{last}")
        moved, new_rows = self.remove_many(np.array([row], dtype=np.intp))
        if self.on_move is not None and len(moved):
            self.on_move(int(moved[0]), last, int(new_rows[0]))

    def remove_many(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Remove every row in ``rows`` at once; returns (moved entities, their new rows).

        The live rows stay dense: each hole below the new length, in ascending
        order, is filled by the surviving rows past the new length, in
        ascending order. Only as many rows as there are holes move, so the
        cost follows the number of deletes, not the number of rows, and the
        result is a pure function of the row set (not of the order it was
        given in). With one row this is the classic swap-remove. ``on_move``
        is not called; the caller fixes up whatever tracks rows.
        """
        rows = sorted_unique(np.asarray(rows, dtype=np.intp).reshape(-1))
        n = self._n
        if len(rows) and (rows[0] < 0 or rows[-1] >= n):
            bad = rows[0] if rows[0] < 0 else rows[-1]
            raise IndexError(f"row {bad} out of range 0..{n - 1}")
        new_n = n - len(rows)
        holes = rows[rows < new_n]
        doomed_tail = np.zeros(n - new_n, dtype=bool)
        doomed_tail[rows[rows >= new_n] - new_n] = True
        movers = np.flatnonzero(~doomed_tail) + new_n
        if len(holes):
            holes, movers = holes.astype(np.intp, copy=False), movers.astype(np.intp, copy=False)
            for count, blocks in self._byte_batches():  # a few calls for every column (bounded by the columns)
                move_rows_of(holes, movers, count, *blocks)
            for arr in self._private.values():
                if arr.dtype == object:
                    arr[holes] = arr[movers]
        for name, arr in self._private.items():
            arr[new_n:n] = self._private_default[name]
        self._n = new_n
        return self._entity[holes].copy(), holes

    def _byte_batches(self) -> list[tuple[int, tuple[np.ndarray, ...]]]:
        """:meth:`_byte_views` in batches of MOVE_BATCH (padded with a placeholder), for :func:`move_rows_of`."""
        if self._batches is None or self._bytes is None:
            views = self._byte_views()
            self._batches = [(len(part), (*part, *(_NO_BLOCK,) * (MOVE_BATCH - len(part))))
                             for part in (views[k:k + MOVE_BATCH] for k in range(0, len(views), MOVE_BATCH))]
        return self._batches

    def _byte_views(self) -> list[np.ndarray]:
        """Every numeric array (columns, entity ids, private ones) as a (capacity, row bytes) uint8 view."""
        if self._bytes is None:
            arrays = [*self._data.values(), self._entity, *(a for a in self._private.values() if a.dtype != object)]
            self._bytes = [a.reshape(a.shape[0], -1).view(np.uint8) for a in arrays]
            self._batches = None
            # every backing array is made whole (np.empty), so each view is C-contiguous: one compiled signature
            # moves them all (a copy here would move nothing)
            assert all(b.flags.c_contiguous for b in self._bytes), "a column's backing array is not contiguous"
        return self._bytes

    def clear(self) -> None:
        """Drop every row (capacity is kept)."""
        for name, arr in self._private.items():
            arr[: self._n] = self._private_default[name]
        self._n = 0

    def _grow(self, capacity: int) -> None:
        for name, arr in self._data.items():
            new = np.empty((capacity, *arr.shape[1:]), dtype=arr.dtype)
            new[: self._n] = arr[: self._n]
            new[self._n:] = self._specs[name].default
            self._data[name] = new
        for name, arr in self._private.items():
            new = np.empty(capacity, dtype=arr.dtype)
            new[: self._n] = arr[: self._n]
            new[self._n:] = self._private_default[name]
            self._private[name] = new
        ent = np.zeros(capacity, dtype=np.int64)
        ent[: self._n] = self._entity[: self._n]
        self._entity = ent
        self._capacity = capacity
        self._bytes = None

    # -- snapshots ------------------------------------------------------------
    def snapshot(self) -> dict[str, np.ndarray]:
        """Copies of every live column plus ``entity`` (for save files and digests)."""
        snap = {name: arr[: self._n].copy() for name, arr in self._data.items()}
        snap["entity"] = self._entity[: self._n].copy()
        return snap

    def restore(self, snap: dict[str, np.ndarray]) -> None:
        """Replace all rows with a snapshot made by :meth:`snapshot` (same schema required)."""
        n = len(snap["entity"])
        missing = set(self._data) - set(snap)
        if missing:
            raise KeyError(f"snapshot lacks column(s) {sorted(missing)}")
        if n > self._capacity:
            self._n = 0
            self._grow(max(n, self._capacity * 2))
        for name, arr in self._data.items():
            src = np.asarray(snap[name])
            if src.shape != (n, *arr.shape[1:]):
                raise ValueError(f"snapshot column {name!r} has shape {src.shape}, expected {(n, *arr.shape[1:])}")
            arr[:n] = src
        for name, arr in self._private.items():
            arr[: max(n, self._n)] = self._private_default[name]
        self._entity[:n] = snap["entity"]
        self._n = n
