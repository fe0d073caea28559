"""The in-memory MD2 model: decoded arrays, frame interpolation and render-ready arrays."""
from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import overload

import numpy as np

from popecs.md2.animations import DEFAULT_FPS, animation_fps, derive_animations
from popecs.md2.errors import MD2Error
from popecs.md2.normals import NORMALS


@dataclass(eq=False)
class GLCommand:
    """One GL command of an MD2: a triangle strip or fan.

    ``texcoords`` float32 (n, 2) are already in 0..1; ``indices`` (n,) are
    vertex indices into the model's frames.
    """

    kind: str  # "strip" or "fan"
    texcoords: np.ndarray
    indices: np.ndarray

    def triangles(self) -> list[tuple[int, int, int]]:
        """The (vertex, vertex, vertex) triangles this command draws, in GL's winding."""
        idx = [int(i) for i in self.indices]
        out = []
        for i in range(len(idx) - 2):
            if self.kind == "fan":
                out.append((idx[0], idx[i + 1], idx[i + 2]))
            elif i % 2 == 0:
                out.append((idx[i], idx[i + 1], idx[i + 2]))
            else:
                out.append((idx[i + 1], idx[i], idx[i + 2]))
        return out


class GLCommandList(Sequence[GLCommand]):
    """A model's GL commands packed in flat arrays; :class:`GLCommand` objects are made only when asked for.

    What the reader gives as ``MD2Model.glcmds``: a read-only sequence of
    :class:`GLCommand` (index it, iterate it, ``len`` it) whose objects are
    built on first use, once, as views into the packed arrays. Code that
    wants every command at once uses the arrays themselves:

    - ``counts`` int32 (C,): each command's vertex count, signed as the file
      stores it (> 0 a strip, < 0 a fan);
    - ``texcoords`` float32 (V, 2) and ``indices`` int32 (V,): every
      command's vertices, one command after another;
    - ``starts`` int64 (C + 1,): where each command's vertices begin
      (``starts[-1] == V``).
    """

    __slots__ = ("counts", "texcoords", "indices", "starts", "_commands")

    def __init__(self, counts: np.ndarray, texcoords: np.ndarray, indices: np.ndarray) -> None:
        self.counts = np.asarray(counts, dtype=np.int32).reshape(-1)
        self.texcoords = np.asarray(texcoords, dtype=np.float32).reshape(-1, 2)
        self.indices = np.asarray(indices, dtype=np.int32).reshape(-1)
        self.starts = np.zeros(len(self.counts) + 1, np.int64)
        np.cumsum(np.abs(self.counts.astype(np.int64)), out=self.starts[1:])
        if self.starts[-1] != len(self.indices) or len(self.texcoords) != len(self.indices):
            raise MD2Error(f"GL commands: counts add up to {int(self.starts[-1])} vertices, but there are "
                           f"{len(self.indices)} indices and {len(self.texcoords)} texcoords")
        self._commands: list[GLCommand] | None = None

    @classmethod
    def pack(cls, commands: Iterable[GLCommand]) -> GLCommandList:
        """The packed form of ``commands`` (itself when it is a list no command object was taken from)."""
        if isinstance(commands, GLCommandList) and commands._commands is None:
            return commands
        cmds = list(commands)
        for k, cmd in enumerate(cmds):
            if cmd.kind not in ("strip", "fan"):
                raise MD2Error(f"glcmd {k}: kind is {cmd.kind!r}, expected 'strip' or 'fan'")
        sizes = np.array([len(c.indices) for c in cmds], np.int32)
        counts = np.where(np.array([c.kind == "strip" for c in cmds], bool), sizes, -sizes)
        if not cmds:
            return cls(counts, np.zeros((0, 2), np.float32), np.zeros(0, np.int32))
        texcoords = np.concatenate([np.asarray(c.texcoords, np.float32).reshape(-1, 2) for c in cmds])
        indices = np.concatenate([np.asarray(c.indices).reshape(-1) for c in cmds])
        return cls(counts, texcoords, indices)

    def kinds(self) -> list[str]:
        """Each command's kind, "strip" or "fan"."""
        return ["strip" if c > 0 else "fan" for c in self.counts.tolist()]

    def triangles(self) -> np.ndarray:
        """int32 (T, 3): every command's triangles in GL's winding, in order (see :meth:`GLCommand.triangles`)."""
        sizes = self.starts[1:] - self.starts[:-1]
        tris_per = np.maximum(sizes - 2, 0)
        total = int(tris_per.sum())
        first = np.repeat(self.starts[:-1], tris_per)
        i = np.arange(total) - np.repeat(np.cumsum(tris_per) - tris_per, tris_per)  # triangle within its command
        fan = np.repeat(self.counts < 0, tris_per)
        odd = (i % 2 == 1) & ~fan
        a = np.where(fan, first, first + np.where(odd, i + 1, i))
        b = np.where(fan, first + i + 1, first + np.where(odd, i, i + 1))
        c = first + i + 2
        return np.stack([self.indices[a], self.indices[b], self.indices[c]], axis=1).astype(np.int32)

    def _items(self) -> list[GLCommand]:
        if self._commands is None:
            starts = self.starts.tolist()
            self._commands = [GLCommand(kind, self.texcoords[a:b], self.indices[a:b])
                              for kind, a, b in zip(self.kinds(), starts[:-1], starts[1:], strict=True)]
        return self._commands

    def __len__(self) -> int:
        return len(self.counts)

    @overload
    def __getitem__(self, index: int) -> GLCommand: ...

    @overload
    def __getitem__(self, index: slice) -> list[GLCommand]: ...

    def __getitem__(self, index: int | slice) -> GLCommand | list[GLCommand]:
        return self._items()[index]

    def __iter__(self) -> Iterator[GLCommand]:
        return iter(self._items())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, GLCommandList):
            return bool(np.array_equal(self.counts, other.counts) and np.array_equal(self.indices, other.indices)
                        and np.array_equal(self.texcoords, other.texcoords))
        if isinstance(other, Sequence) and not isinstance(other, (str, bytes)):
            return len(self) == len(other) and list(self) == list(other)
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]  # mutable arrays: not hashable, like a list

    def __repr__(self) -> str:
        return f"GLCommandList({len(self)} commands, {len(self.indices)} vertices)"


@dataclass(eq=False)
class UnweldedMesh:
    """Render arrays with one vertex per distinct (vertex index, st index) pair.

    A renderer uploads ``texcoords`` and ``indices`` once and one frame of
    ``positions`` / ``normals`` (or two, to blend) per draw. ``indices``
    keep the file's triangle winding.
    """

    positions: np.ndarray  # float32 (frames, n, 3)
    normals: np.ndarray  # float32 (frames, n, 3)
    texcoords: np.ndarray  # float32 (n, 2)
    indices: np.ndarray  # uint32 (tris, 3)
    vertex_ids: np.ndarray  # int (n,): the model vertex each render vertex comes from
    st_ids: np.ndarray  # int (n,): the model st each render vertex comes from


@dataclass(eq=False, repr=False)
class MD2Model:
    """A decoded MD2 model; every array is numpy, built in bulk.

    Construct one with :func:`popecs.md2.load` or
    :func:`popecs.md2.builder.build_model`, or directly from arrays.
    ``normal_indices`` is the source of truth for normals (``normals`` is
    the table lookup); ``frame_scale`` / ``frame_translate`` hold the
    quantisation grid the positions were read from, so that saving a loaded
    model reproduces its bytes (the writer recomputes them when positions
    no longer fit). ``animations`` is derived from ``frame_names`` when not
    given. ``glcmds`` is any sequence of :class:`GLCommand`; a loaded
    model's is a :class:`GLCommandList` (the same commands, packed). The
    unwelded mesh is cached: call :meth:`clear_cache` after changing arrays
    in place.
    """

    skin_width: int
    skin_height: int
    skins: list[str]
    frame_names: list[str]
    positions: np.ndarray  # float32 (frames, verts, 3)
    normal_indices: np.ndarray  # uint8 (frames, verts)
    texcoords: np.ndarray  # float32 (num_st, 2)
    triangles: np.ndarray  # int (tris, 3) vertex indices
    triangle_texcoords: np.ndarray  # int (tris, 3) st indices
    glcmds: Sequence[GLCommand] = field(default_factory=list)
    animations: dict[str, tuple[int, int]] | None = None
    frame_scale: np.ndarray | None = None  # float32 (frames, 3)
    frame_translate: np.ndarray | None = None  # float32 (frames, 3)
    normals: np.ndarray | None = None  # float32 (frames, verts, 3); derived when None
    _unwelded: UnweldedMesh | None = field(default=None, init=False, repr=False, compare=False)

    def __repr__(self) -> str:
        return (f"MD2Model({self.num_frames} frames, {self.num_vertices} vertices, "
                f"{len(self.triangles)} triangles, {len(self.texcoords)} st, skin "
                f"{self.skin_width}x{self.skin_height}, skins={self.skins!r})")

    def __post_init__(self) -> None:
        if self.animations is None:
            self.animations = derive_animations(self.frame_names)
        if self.normals is None:
            self.normals = np.take(NORMALS, self.normal_indices, axis=0)

    @property
    def num_frames(self) -> int:
        """How many frames the model has."""
        return int(self.positions.shape[0])

    @property
    def num_vertices(self) -> int:
        """How many vertices each frame has."""
        return int(self.positions.shape[1])

    def animation_fps(self, name: str, default: float = DEFAULT_FPS) -> float:
        """Frames per second to play animation ``name`` at (standard table, else ``default``)."""
        return animation_fps(name, default)

    def _check_frame(self, frame: int, what: str) -> int:
        if not 0 <= int(frame) < self.num_frames:
            raise MD2Error(f"{what} {frame} is out of range: the model has frames 0..{self.num_frames - 1}")
        return int(frame)

    def interpolate(self, frame_a: int, frame_b: int, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Blend two frames: positions (verts, 3) and unit normals (verts, 3) at ``t`` in 0..1.

        ``t = 0`` gives ``frame_a``, ``t = 1`` gives ``frame_b``. Frames out
        of range raise :class:`MD2Error`.
        """
        a = self._check_frame(frame_a, "frame_a")
        b = self._check_frame(frame_b, "frame_b")
        try:
            t = float(t)
        except (TypeError, ValueError):
            raise MD2Error(f"interpolate: t must be a number (0 gives frame_a, 1 frame_b), got {t!r}") from None
        if not np.isfinite(t):
            raise MD2Error(f"interpolate: t must be a finite number (0 gives frame_a, 1 frame_b), got {t!r}")
        weight = np.float32(t)
        normals = self.normals
        assert normals is not None, "__post_init__ derives the normals"
        pos = self.positions[a] + (self.positions[b] - self.positions[a]) * weight
        nrm = normals[a] + (normals[b] - normals[a]) * weight
        length = np.linalg.norm(nrm, axis=1, keepdims=True)
        # opposite normals blend to zero at t = 0.5: keep frame_a's there
        nrm = np.where(length > 1e-6, nrm / np.maximum(length, 1e-6), normals[a])
        return pos.astype(np.float32), nrm.astype(np.float32)

    def unwelded(self) -> UnweldedMesh:
        """The render arrays (one vertex per distinct (vertex, st) pair), computed once and cached."""
        if self._unwelded is None:
            normals = self.normals
            assert normals is not None, "__post_init__ derives the normals"
            tris = np.asarray(self.triangles, dtype=np.int64).reshape(-1, 3)
            sts = np.asarray(self.triangle_texcoords, dtype=np.int64).reshape(-1, 3)
            num_st = max(len(self.texcoords), 1)
            keys = (tris * num_st + sts).ravel()
            unique, inverse = np.unique(keys, return_inverse=True)
            vertex_ids, st_ids = unique // num_st, unique % num_st
            self._unwelded = UnweldedMesh(
                positions=np.ascontiguousarray(self.positions[:, vertex_ids], dtype=np.float32),
                normals=np.ascontiguousarray(normals[:, vertex_ids], dtype=np.float32),
                texcoords=np.ascontiguousarray(self.texcoords[st_ids], dtype=np.float32).reshape(-1, 2),
                indices=inverse.reshape(-1, 3).astype(np.uint32),
                vertex_ids=vertex_ids,
                st_ids=st_ids,
            )
        return self._unwelded

    def clear_cache(self) -> None:
        """Forget the cached unwelded mesh (after changing arrays in place)."""
        self._unwelded = None

    def bounding_box(self) -> tuple[np.ndarray, np.ndarray]:
        """(min (3,), max (3,)) over every vertex of every frame; zeros for an empty model."""
        if self.positions.size == 0:
            return np.zeros(3, np.float32), np.zeros(3, np.float32)
        flat = self.positions.reshape(-1, 3)
        return flat.min(axis=0), flat.max(axis=0)

    def mean_radius(self) -> float:
        """Mean over frames of the largest distance of a vertex from that frame's bbox centre.

        Pop scales a critter's model by ``radius / (0.85 * mean_radius())``.
        """
        if self.positions.size == 0:
            return 0.0
        lo, hi = self.positions.min(axis=1), self.positions.max(axis=1)
        centre = (lo + hi) / 2
        dist = np.linalg.norm(self.positions - centre[:, None, :], axis=2)
        return float(dist.max(axis=1).mean())
