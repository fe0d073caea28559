"""MD2 animation clocks as arrays: per-instance state + elapsed time -> frame pair and blend.

:func:`frame_pairs` is the bulk kernel: for N instances with animation range
[first, last], rate fps, elapsed seconds in the state and a loop flag, it
returns (frame_a, frame_b, blend) for the renderer. A looping animation
wraps from last back to first; a held one (a death) stops on its last frame.

:class:`AnimationSet` maps game state names (stand, run, jump, pain, death
...) to a model's frame ranges, found from its frame names, with rates from
the standard Quake II table (popecs.md2.STANDARD_ANIMATIONS), and turns state
ids into the arrays :func:`frame_pairs` wants. :class:`AnimationClocks` keeps
the state and elapsed columns for N critters when no ECS owns them.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from popecs.md2.model import MD2Model

DEFAULT_FPS = 9.0

#: game state name -> model animation names to try, in order.
STATE_CANDIDATES: dict[str, tuple[str, ...]] = {
    "stand": ("stand", "idle"),
    "run": ("run", "walk"),
    "attack": ("attack", "shoot"),
    "pain": ("pain_a", "pain", "pain1"),
    "jump": ("jump",),
    "flip": ("flip",),
    "crouch": ("crouch_stand", "crstnd", "crstand", "crouch"),
    "crouch_walk": ("crouch_walk", "crwalk"),
    "death": ("death_fallback", "death1", "death", "deatha"),
    "wave": ("wave",),
    "salute": ("salute",),
    "point": ("point",),
    "taunt": ("fallback", "taunt"),
}


def frame_pairs(first: npt.ArrayLike, last: npt.ArrayLike, fps: npt.ArrayLike, elapsed: npt.ArrayLike,
                loop: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(frame_a int32, frame_b int32, blend float32) for N instances at once.

    Arguments are (N,) arrays or scalars: the inclusive frame range, frames
    per second, seconds spent in the animation, and whether it loops (else
    it holds its last frame, blend 0, once it gets there).
    """
    first = np.asarray(first, dtype=np.int64)
    last = np.asarray(last, dtype=np.int64)
    length = np.maximum(last - first + 1, 1)
    pos = np.maximum(np.asarray(elapsed, dtype=np.float64), 0.0) * np.asarray(fps, dtype=np.float64)
    loop = np.asarray(loop, dtype=bool)
    wrapped = np.mod(pos, length)
    held = np.minimum(pos, length - 1)
    p = np.where(loop, wrapped, held)
    step = np.floor(p).astype(np.int64)
    blend = (p - step).astype(np.float32)
    frame_a = first + step
    nxt = step + 1
    frame_b = first + np.where(loop, nxt % length, np.minimum(nxt, length - 1))
    return frame_a.astype(np.int32), frame_b.astype(np.int32), blend


@dataclass(frozen=True)
class Animation:
    """One playable range: inclusive frames, rate, and whether it loops."""

    name: str
    first: int
    last: int
    fps: float
    loop: bool = True


class AnimationSet:
    """The named animations of one model, indexable by small integer state ids.

    Build it with :meth:`for_model`. ``names`` lists the states in id order;
    :meth:`index` turns a name into its id; :meth:`frames` maps (N,) state ids
    and elapsed times to the renderer's frame pairs.
    """

    def __init__(self, animations: list[Animation]) -> None:
        if not animations:
            raise ValueError("an AnimationSet needs at least one animation")
        self.animations = list(animations)
        self.names = [a.name for a in animations]
        self._ids = {a.name: i for i, a in enumerate(animations)}
        self.first = np.array([a.first for a in animations], dtype=np.int32)
        self.last = np.array([a.last for a in animations], dtype=np.int32)
        self.fps = np.array([a.fps for a in animations], dtype=np.float64)
        self.loop = np.array([a.loop for a in animations], dtype=bool)

    @classmethod
    def for_model(cls, model: MD2Model, default_fps: float = DEFAULT_FPS) -> AnimationSet:
        """Game states (stand, run, jump, pain, death ...) plus every named range of ``model``.

        Ranges come from ``model.animations`` (derived from frame names);
        when the model names no usable ranges the standard Quake II player
        table is used where it fits the frame count. Death states hold.
        """
        from popecs.md2 import STANDARD_ANIMATIONS, animation_fps

        ranges = dict(model.animations or {})
        nframes = int(model.num_frames)
        if set(ranges) <= {"frames"}:
            ranges = {k: (a, b) for k, (a, b, _) in STANDARD_ANIMATIONS.items() if b < nframes} or ranges
        if not ranges:
            ranges = {"frames": (0, nframes - 1)}

        def make(state: str, source: str) -> Animation:
            a, b = ranges[source]
            fps = animation_fps(source, default_fps)
            return Animation(state, int(a), int(b), fps, loop=not _holds(state) and not _holds(source))

        anims: list[Animation] = []
        for state, candidates in STATE_CANDIDATES.items():
            source = next((c for c in candidates if c in ranges), None)
            if source is not None:
                anims.append(make(state, source))
        taken = {a.name for a in anims}
        anims += [make(name, name) for name in ranges if name not in taken]
        if not any(a.name == "stand" for a in anims):
            first_anim = anims[0]
            anims.insert(0, Animation("stand", first_anim.first, first_anim.last, first_anim.fps, True))
        return cls(anims)

    def index(self, name: str) -> int:
        """The state id of ``name``; KeyError listing the known names otherwise."""
        try:
            return self._ids[name]
        except KeyError:
            raise KeyError(f"no animation {name!r}; this model has {', '.join(self.names)}") from None

    def __contains__(self, name: str) -> bool:
        return name in self._ids

    def __getitem__(self, name: str) -> Animation:
        return self.animations[self.index(name)]

    def frames(self, state_ids: npt.ArrayLike, elapsed: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(frame_a, frame_b, blend) for (N,) state ids and seconds elapsed in each state."""
        ids = np.asarray(state_ids, dtype=np.int64)
        return frame_pairs(self.first[ids], self.last[ids], self.fps[ids], elapsed, self.loop[ids])


def _holds(name: str) -> bool:
    return "death" in name or name.startswith("crdeth") or name.startswith("crdeath")


class AnimationClocks:
    """State id, elapsed-time, playback-speed and facing columns for N critters sharing one AnimationSet.

    Everything is advanced for all critters at once: :meth:`step` moves every
    clock by ``dt * speed``, :meth:`face` turns every critter toward the way
    it walks, :meth:`frames` gives every (frame_a, frame_b, blend).
    """

    def __init__(self, animations: AnimationSet, count: int, state: str = "stand") -> None:
        self.animations = animations
        self.state = np.full(count, animations.index(state), dtype=np.int32)
        self.elapsed = np.zeros(count, dtype=np.float64)
        self.speed = np.ones(count, dtype=np.float64)     # playback rate: 1 plays at the animation's fps
        self.facing = np.zeros(count, dtype=np.float64)   # heading in radians: 0 faces +x, pi faces -x

    def set_state(self, which: npt.ArrayLike, state: str) -> None:
        """Switch the critters selected by ``which`` (index array or mask) to ``state``.

        A critter already in that state keeps its clock, so setting "run"
        every frame does not restart the run.
        """
        sid = self.animations.index(state)
        sel = np.zeros(len(self.state), dtype=bool)
        sel[np.asarray(which)] = True
        changed = sel & (self.state != sid)
        self.state[changed] = sid
        self.elapsed[changed] = 0.0

    def step(self, dt: float) -> None:
        """Advance every clock by ``dt`` seconds times its critter's speed."""
        self.elapsed += dt * self.speed

    def face(self, vx: npt.ArrayLike, threshold: float = 0.0) -> None:
        """Face +x where ``vx`` > ``threshold``, -x where ``vx`` < -``threshold``; others keep their facing."""
        vx = np.asarray(vx, dtype=np.float64)
        self.facing[vx > threshold] = 0.0
        self.facing[vx < -threshold] = np.pi

    def frames(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(frame_a, frame_b, blend) for every critter."""
        return self.animations.frames(self.state, self.elapsed)
