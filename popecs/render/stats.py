"""Per-frame draw statistics: how many draw calls and instances a frame issued.

Every renderer records into a :class:`RenderStats`; share one between the
sprite, MD2 and HUD renderers to get a frame's totals. Tests assert that the
draw-call count stays flat while the instance count grows.
"""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class RenderStats:
    """Counters for the current frame plus a snapshot of the last finished one.

    Call :meth:`begin_frame` before drawing a frame; renderers call
    :meth:`record` once per draw call. ``draw_calls``/``instances`` are the
    running counts of the current frame, ``last_draw_calls``/``last_instances``
    those of the previous frame (what an FPS overlay shows).
    """

    draw_calls: int = 0
    instances: int = 0
    by_kind: dict[str, int] = field(default_factory=dict)
    last_draw_calls: int = 0
    last_instances: int = 0
    frames: int = 0

    def begin_frame(self) -> None:
        """Snapshot the counts of the frame just drawn and start counting afresh."""
        self.last_draw_calls = self.draw_calls
        self.last_instances = self.instances
        self.draw_calls = 0
        self.instances = 0
        self.by_kind = {}
        self.frames += 1

    def record(self, kind: str, instances: int) -> None:
        """Count one draw call of ``kind`` that drew ``instances`` instances."""
        self.draw_calls += 1
        self.instances += int(instances)
        self.by_kind[kind] = self.by_kind.get(kind, 0) + 1
