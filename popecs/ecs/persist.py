"""Save files and state digests: the whole world to bytes and back, and a hash that proves two states equal.

A save file is ``MAGIC``, a format version, a JSON header (game name,
payload length and SHA-256) and the payload: a JSON document of entities,
components, forces, clock, RNG and resources, plus the columns as an
``.npz`` (no pickles: a foreign file can't run code). Loading checks all of
it before touching the running world, so a truncated, foreign or tampered
file raises :class:`SaveFileError` and leaves the game as it was.
"""
from __future__ import annotations

import copy
import hashlib
import io
import json
import struct
from dataclasses import dataclass
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

import numpy as np

from popecs.ecs.border import Border, WorldShape
from popecs.ecs.components import COMPONENT_TYPES, component_from_dict, component_to_dict
from popecs.ecs.esper_internals import next_entity_id, set_next_entity_id
from popecs.ecs.world import World, paused_gc

MAGIC = b"POPECS\x00S"
FORMAT_VERSION = 1
_PREFIX = struct.Struct("<8sII")  # magic, version, header length


class SaveFileError(ValueError):
    """A save file could not be used: names the file and what was wrong with it."""


class StateError(TypeError):
    """The world holds something that cannot be saved or digested (names the entity and type)."""


def _document(world: World) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """The world's state as (JSON-ready document, columns)."""
    with paused_gc(world.entity_count()):  # a dict per component: at 100k entities, collector passes cost more
        return _document_now(world)


def _document_now(world: World) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    world.activate()
    entities = []
    for entity, found in world._components_of_all():  # packed bodies are read where they are, not unpacked
        comps: list[list[Any]] = []
        comp: Any
        for comp in found:
            ctype = type(comp)
            if COMPONENT_TYPES.get(ctype.__name__) is not ctype:
                raise StateError(f"entity {entity} has component {ctype.__module__}.{ctype.__qualname__}, "
                                 "which is not registered with @popecs.ecs.component, so it cannot be saved")
            comps.append([ctype.__name__, component_to_dict(comp)])
        comps.sort(key=lambda c: c[0])
        entities.append([entity, comps])
    forces = []
    for name, force in world.forces.items():
        ftype = type(force)
        if COMPONENT_TYPES.get(ftype.__name__) is not ftype:
            raise StateError(f"force {name!r} of type {ftype.__qualname__} is not registered with @component")
        forces.append([name, ftype.__name__, component_to_dict(force)])
    b = world.border
    doc = {
        "name": world.name,
        "seed": world.seed,
        "time": world.time,
        "step_count": world.step_count,
        "next_entity": next_entity_id(),
        "rng": world.rng.bit_generator.state,
        "border": [b.xmin, b.ymin, b.xmax, b.ymax],
        "shape": int(world.shape),
        "forces": forces,
        "resources": world.resources,
        "entities": entities,
        "pending_deletes": sorted(world.pending_delete_ids().tolist()),
        "hooks": {name: get() for name, (get, _) in sorted(world._state_hooks.items())},
    }
    return doc, world.columns.snapshot()


def _json_bytes(doc: dict[str, Any]) -> bytes:
    try:
        return json.dumps(doc, sort_keys=True, separators=(",", ":"), allow_nan=True).encode()
    except TypeError as exc:
        raise StateError(
            f"world state is not serialisable (resources and components must hold plain data): {exc}") from None


def state_digest(world: World) -> str:
    """SHA-256 hex digest of the whole simulation state (same seed + same inputs = same digest)."""
    doc, cols = _document(world)
    doc.pop("name")
    h = hashlib.sha256(_json_bytes(doc))
    for name in sorted(cols):
        arr = np.ascontiguousarray(cols[name])
        h.update(name.encode())
        h.update(str(arr.dtype).encode())
        h.update(arr.tobytes())
    return h.hexdigest()


def dumps(world: World, game: str = "popecs") -> bytes:
    """The world as save-file bytes; ``game`` names the game, checked again on load."""
    if world._spawn_queue:
        raise StateError("cannot save in the middle of a step: spawns are pending (save between steps)")
    doc, cols = _document(world)
    buf = io.BytesIO()
    np.savez(buf, **cols)  # type: ignore[arg-type]  # numpy's stub types **kwds as the allow_pickle flag
    body = _json_bytes(doc)
    payload = struct.pack("<Q", len(body)) + body + buf.getvalue()
    header = json.dumps({"game": game, "length": len(payload),
                         "sha256": hashlib.sha256(payload).hexdigest()}).encode()
    return _PREFIX.pack(MAGIC, FORMAT_VERSION, len(header)) + header + payload


def save(world: World, path: str | Path | IO[bytes], game: str = "popecs") -> None:
    """Write the world to a file (path or binary file object)."""
    data = dumps(world, game)
    if hasattr(path, "write"):
        path.write(data)
    else:
        Path(path).write_bytes(data)


@dataclass
class _Parsed:
    doc: dict[str, Any]
    cols: dict[str, np.ndarray]
    components: list[tuple[int, list[Any]]]
    forces: dict[str, Any]


def _parse(data: bytes, where: str, game: str, world: World) -> _Parsed:
    def fail(msg: str) -> SaveFileError:
        return SaveFileError(f"{where}: {msg}")

    if len(data) < _PREFIX.size:
        raise fail(f"too short to be a popecs save ({len(data)} bytes)")
    magic, version, header_len = _PREFIX.unpack_from(data)
    if magic != MAGIC:
        raise fail(f"not a popecs save file (magic {magic!r}, expected {MAGIC!r})")
    if version != FORMAT_VERSION:
        raise fail(f"save format version {version}, this popecs reads version {FORMAT_VERSION}")
    start = _PREFIX.size + header_len
    if start > len(data):
        raise fail(f"truncated: header of {header_len} bytes runs past the end ({len(data)} bytes)")
    try:
        header = json.loads(data[_PREFIX.size:start])
        length, digest, saved_game = int(header["length"]), str(header["sha256"]), str(header["game"])
    except (ValueError, KeyError, TypeError) as exc:
        raise fail(f"corrupt header: {exc}") from None
    if saved_game != game:
        raise fail(f"this save is for game {saved_game!r}, not {game!r}")
    payload = data[start:]
    if len(payload) != length:
        raise fail(f"truncated or padded: payload is {len(payload)} bytes, header says {length}")
    if hashlib.sha256(payload).hexdigest() != digest:
        raise fail("checksum mismatch: the file was changed or damaged after it was saved")
    try:
        (body_len,) = struct.unpack_from("<Q", payload)
        doc = json.loads(payload[8:8 + body_len])
        with np.load(io.BytesIO(payload[8 + body_len:]), allow_pickle=False) as npz:
            cols = {name: npz[name] for name in npz.files}
    except Exception as exc:  # any decoding failure of a checksummed payload is a corrupt file
        raise fail(f"corrupt payload: {exc}") from None
    missing = set(world.columns.names) - set(cols)
    extra = set(cols) - set(world.columns.names) - {"entity"}
    if missing or extra or "entity" not in cols:
        raise fail(f"columns do not match this game (missing {sorted(missing)}, unexpected {sorted(extra)})")
    n = len(cols["entity"])
    for name in world.columns.names:
        spec = world.columns.spec(name)
        if cols[name].shape != (n, *spec.shape) or cols[name].dtype != np.dtype(spec.dtype):
            raise fail(f"column {name!r} has shape {cols[name].shape} {cols[name].dtype}, "
                       f"expected {(n, *spec.shape)} {np.dtype(spec.dtype)}")
    try:
        components = [(int(e), [component_from_dict(t, d) for t, d in comps]) for e, comps in doc["entities"]]
        forces = {name: component_from_dict(t, d) for name, t, d in doc["forces"]}
        border = Border(*doc["border"])
        shape = WorldShape(int(doc["shape"]))
        rng = np.random.default_rng()
        rng.bit_generator.state = doc["rng"]
        doc["seed"], doc["step_count"], doc["next_entity"] = (_whole(doc[k], k) for k in ("seed", "step_count",
                                                                                            "next_entity"))
        doc["time"] = float(doc["time"])
        if not np.isfinite(doc["time"]) or doc["time"] < 0:
            raise ValueError(f"time is {doc['time']!r}")
        if not isinstance(doc["resources"], dict):
            raise ValueError(f"resources must be a table, got {type(doc['resources']).__name__}")
        doc["pending_deletes"] = [_whole(e, "pending delete") for e in doc["pending_deletes"]]
    except Exception as exc:
        raise fail(f"corrupt world document: {type(exc).__name__}: {exc}") from None
    problem = _column_problem(cols)
    if problem:
        raise fail(f"column values out of range: {problem}")
    hooks = doc.get("hooks")
    if not isinstance(hooks, dict) or set(hooks) != set(world._state_hooks):
        raise fail(f"saved system state {sorted(hooks) if isinstance(hooks, dict) else hooks!r} does not match "
                   f"this game's systems {sorted(world._state_hooks)}")
    ids = [e for e, _ in components]
    body_ids = cols["entity"].tolist()
    if len(set(ids)) != len(ids) or not set(body_ids) <= set(ids) or len(set(body_ids)) != len(body_ids):
        raise fail("entity table is inconsistent with the columns")
    if ids and (min(ids) < 1 or doc["next_entity"] <= max(ids)):
        raise fail(f"entity ids must be >= 1 and below next_entity {doc['next_entity']}, got {min(ids)}..{max(ids)}")
    if doc["step_count"] < 0 or doc["seed"] < 0:
        raise fail(f"step_count and seed must be >= 0, got {doc['step_count']} and {doc['seed']}")
    pending = doc["pending_deletes"]
    if len(set(pending)) != len(pending) or not set(pending) <= set(ids):
        raise fail("pending deletes name entities that are not in the save (or name one twice)")
    doc["_border"], doc["_shape"], doc["_rng"] = border, shape, rng
    return _Parsed(doc, cols, components, forces)


def _whole(value: Any, what: str) -> int:
    """``value`` as an int when it is one (JSON ints only), else ValueError naming ``what``."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{what} must be an integer, got {value!r}")
    return value


#: column -> (check, what it must be): the same rules as where values enter the world
_COLUMN_RULES: dict[str, tuple[Callable[[np.ndarray], np.ndarray], str]] = {
    "radius": (lambda a: np.isfinite(a) & (a > 0), "finite and > 0"),
    "mass": (lambda a: np.isfinite(a) & (a > 0), "finite and > 0"),
    "bounciness": (lambda a: (a >= 0) & (a <= 1), "in [0, 1]"),
    "max_speed": (lambda a: a >= 0, ">= 0"),
    "lifetime": (lambda a: a >= 0, ">= 0"),
    "age": (lambda a: np.isfinite(a) & (a >= 0), "finite and >= 0"),
    "edge_x": (lambda a: (a >= 0) & (a < 4), "an edge code 0..3"),
    "edge_y": (lambda a: (a >= 0) & (a < 4), "an edge code 0..3"),
}
_FINITE = ("pos", "prev_pos", "vel", "acc", "force_acc", "heading", "prev_heading")


def _column_problem(cols: dict[str, np.ndarray]) -> str:
    """A description of the first column value a live world could never hold, or ''."""
    for name in _FINITE:
        if name in cols and not np.isfinite(cols[name]).all():
            return f"{name} holds non-finite values"
    for name, (ok, expected) in _COLUMN_RULES.items():
        if name in cols:
            bad = ~ok(cols[name])
            if bad.any():
                return f"{name} must be {expected}, row {int(np.flatnonzero(bad)[0])} is {cols[name][bad][0]!r}"
    return ""


def loads(world: World, data: bytes, game: str = "popecs", where: str = "<bytes>") -> None:
    """Replace ``world``'s whole state with a save made by :func:`dumps`.

    Everything is checked before the world is touched; should restoring a
    system's own state still fail, the world is put back as it was and the
    error is a SaveFileError, so a bad file never leaves a half-loaded game.
    """
    parsed = _parse(bytes(data), where, game, world)
    backup = _parse(dumps(world, game), "<backup>", game, world) if not world._spawn_queue else None
    try:
        _apply(world, parsed)
    except Exception as exc:
        if backup is not None:
            _apply(world, backup)
        raise SaveFileError(f"{where}: cannot restore the saved state: {type(exc).__name__}: {exc}") from None


def _apply(world: World, parsed: _Parsed) -> None:
    """Make ``world`` hold exactly the parsed state."""
    doc = parsed.doc
    world.activate()
    world._replace_entities(parsed.cols, parsed.components)  # in bulk: bodies packed as spawn_many packs them
    set_next_entity_id(doc["next_entity"])
    world.forces = dict(parsed.forces)
    world.border, world.shape, world.rng = doc["_border"], doc["_shape"], doc["_rng"]
    world.seed, world.time, world.step_count = doc["seed"], doc["time"], doc["step_count"]
    world.resources = copy.deepcopy(doc["resources"])
    for entity in doc["pending_deletes"]:
        world.delete_later(entity)
    for name, (_, put) in world._state_hooks.items():
        put(doc["hooks"].get(name))


def load(world: World, path: str | Path | IO[bytes], game: str = "popecs") -> None:
    """Load a save file (path or binary file object) into ``world``."""
    if hasattr(path, "read"):
        data, where = path.read(), getattr(path, "name", "<file>")
    else:
        where = str(path)
        try:
            data = Path(path).read_bytes()
        except OSError as exc:
            raise SaveFileError(f"{where}: cannot read save file: {exc.strerror}") from None
    loads(world, data, game, where)
