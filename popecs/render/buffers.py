"""Streaming per-instance data to the GPU: one growable buffer, orphaned each frame.

:class:`InstanceBuffer` keeps a numpy staging array and a GL buffer of at
least the same size. :meth:`InstanceBuffer.upload` writes N rows with one
``write`` after orphaning (so the driver never waits on last frame's draw),
reallocating to the next power of two when N outgrows it. A VAO that refers
to the buffer stays valid across orphaning and growth.

:func:`vertex_array` builds a VAO from (buffer, attribute spec) pairs and
replaces attributes the linker optimised away by padding, so one instance
layout serves every program.
"""
from __future__ import annotations

import moderngl
import numpy as np

_SIZES = {"f": 4, "i": 4, "u": 4}


def _attr_bytes(fmt: str) -> int:
    count = int(fmt[:-1]) if len(fmt) > 1 else 1
    return count * _SIZES[fmt[-1]]


class InstanceBuffer:
    """A GL buffer of ``row_floats`` float32 values per instance, grown and orphaned as needed."""

    def __init__(self, ctx: moderngl.Context, row_floats: int, capacity: int = 1024) -> None:
        self.ctx = ctx
        self.row_floats = row_floats
        self.capacity = max(1, capacity)
        self.staging = np.zeros((self.capacity, row_floats), dtype=np.float32)
        self.buffer = ctx.buffer(reserve=self.capacity * row_floats * 4, dynamic=True)

    def rows(self, n: int) -> np.ndarray:
        """A (n, row_floats) float32 view of the staging array to fill, growing it when needed."""
        if n > self.capacity:
            cap = 1 << max(10, int(n - 1).bit_length())
            self.staging = np.zeros((cap, self.row_floats), dtype=np.float32)
            self.capacity = cap
        return self.staging[:n]

    def upload(self, n: int) -> None:
        """Send the first ``n`` staged rows to the GL buffer (orphaning its old storage)."""
        nbytes = n * self.row_floats * 4
        if nbytes > self.buffer.size:
            self.buffer.orphan(self.capacity * self.row_floats * 4)
        else:
            self.buffer.orphan()
        if n:
            self.buffer.write(self.staging[:n])

    def release(self) -> None:
        """Free the GL buffer."""
        self.buffer.release()


def vertex_array(ctx: moderngl.Context, program: moderngl.Program,
                 content: list[tuple[moderngl.Buffer, list[tuple[str, str]], bool]],
                 index_buffer: moderngl.Buffer | None = None) -> moderngl.VertexArray:
    """A VAO from [(buffer, [(fmt, name), ...], per_instance)] entries.

    ``fmt`` is a moderngl format such as "2f"; attributes the program does
    not use become padding so the same buffer layout fits every program.
    """
    entries = []
    for buffer, attrs, per_instance in content:
        parts, names = [], []
        for fmt, name in attrs:
            if name in program:
                parts.append(fmt)
                names.append(name)
            else:
                parts.append(f"{_attr_bytes(fmt)}x")
        layout = " ".join(parts) + ("/i" if per_instance else "")
        entries.append((buffer, layout, *names))
    return ctx.vertex_array(program, entries, index_buffer=index_buffer)
