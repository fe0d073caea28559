"""Plain (non-hot) components: health, score, tags, names, and the registry save files use.

Hot numeric state lives in the columns behind the handles of
:mod:`popecs.ecs.handles`; everything else is an ordinary dataclass
registered with :func:`component` so that save files and state digests can
name and rebuild it.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, TypeVar

from popecs.ecs import validate as v

T = TypeVar("T")

#: name -> dataclass of every component that save files may contain
COMPONENT_TYPES: dict[str, type] = {}


def component(cls: type[T]) -> type[T]:
    """Register a dataclass as a saveable component under its class name."""
    if not dataclasses.is_dataclass(cls):
        raise TypeError(f"@component needs a dataclass, got {cls!r}")
    name = cls.__name__
    existing = COMPONENT_TYPES.get(name)
    if existing is not None and existing.__qualname__ != cls.__qualname__:
        raise TypeError(f"component name {name!r} is taken by {existing.__module__}.{existing.__qualname__}")
    COMPONENT_TYPES[name] = cls
    return cls


_FIELD_NAMES: dict[type, tuple[str, ...]] = {}


def _field_names(cls: type) -> tuple[str, ...]:
    """A dataclass's field names, looked up once per class (``dataclasses.fields`` is slow per call)."""
    names = _FIELD_NAMES.get(cls)
    if names is None:
        names = _FIELD_NAMES[cls] = tuple(f.name for f in dataclasses.fields(cls))
    return names


def component_to_dict(comp: Any) -> dict[str, Any]:
    """A registered component's fields as JSON-ready data."""
    data = {}
    for name in _field_names(type(comp)):
        value = getattr(comp, name)
        if isinstance(value, (set, frozenset)):
            value = sorted(value)
        elif isinstance(value, tuple):
            value = [_plain_item(v) for v in value]  # a tuple of frozen dataclasses (sprite parts): their dicts
        data[name] = value
    return data


def _plain_item(value: Any) -> Any:
    """A dataclass instance as a dict of its fields (tuples as lists), anything else as it is."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(value).items()}
    return value


def component_from_dict(name: str, data: dict[str, Any]) -> Any:
    """Rebuild a registered component from :func:`component_to_dict` output."""
    cls = COMPONENT_TYPES.get(name)
    if cls is None:
        raise KeyError(f"unknown component type {name!r}; known: {', '.join(sorted(COMPONENT_TYPES))}")
    kwargs = {}
    for f in dataclasses.fields(cls):
        if f.name in data:
            value = data[f.name]
            _check_plain(name, f, value)
            if isinstance(f.default, tuple) or "tuple" in str(f.type):
                value = tuple(value) if isinstance(value, list) else value
            if "frozenset" in str(f.type) and isinstance(value, list):
                value = frozenset(value)
            kwargs[f.name] = value
    return cls(**kwargs)


def _check_plain(component: str, f: dataclasses.Field[Any], value: Any) -> None:
    """Refuse a saved value whose kind differs from the field default's (a number where text was ...)."""
    default = f.default if f.default is not dataclasses.MISSING else None
    if default is None or value is None:
        return
    kinds: tuple[type, ...]
    if isinstance(default, bool):
        kinds = (bool,)
    elif isinstance(default, (int, float)):
        kinds = (int, float)
    elif isinstance(default, str):
        kinds = (str,)
    elif isinstance(default, tuple):
        kinds = (list, tuple)
    else:
        return
    if not isinstance(value, kinds) or (kinds == (int, float) and isinstance(value, bool)):
        raise TypeError(f"{component}.{f.name} must be like {default!r}, got {value!r}")
    whole_default = isinstance(default, int) and not isinstance(default, bool)
    if whole_default and isinstance(value, float) and not value.is_integer():
        raise TypeError(f"{component}.{f.name} must be a whole number, got {value!r}")


_TAGS: dict[str, type] = {}


def tag(name: str) -> type:
    """The marker component type called ``name`` (created once, then shared).

    Tags let configurations name kinds of critter ("Ball", "Hoop") that
    rules query with ``esper.get_component(tag("Ball"))``.
    """
    if not name.isidentifier():
        raise ValueError(f"tag name must be an identifier, got {name!r}")
    cls = _TAGS.get(name)
    if cls is None:
        existing = COMPONENT_TYPES.get(name)
        if existing is not None:
            return existing
        # no fields and no per-instance dict: a tag costs the least to make, share and free (see popecs.ecs.shared)
        cls = dataclass(type(name, (), {"__doc__": f"Marker component: this entity is a {name}.",
                                         "__module__": __name__, "__slots__": ()}))
        component(cls)
        _TAGS[name] = cls
    return cls


@component
@dataclass
class Player:
    """Marks the entity the controls drive and the camera follows."""


@component
@dataclass(slots=True)
class Name:
    """A readable name (the prefab it came from, or a unique label); slotted, so it is cheap to make in bulk."""

    value: str = ""


SAFE_WAIT = 0.3  # seconds after a hit during which further damage is ignored (Pop's SAFEWAIT)


@component
@dataclass
class Health:
    """Hit points with Pop's safe-wait: damage within ``safe_wait`` s of the last hit, or while shielded, is ignored."""

    value: float = 5.0
    maximum: float = 5.0
    safe_wait: float = SAFE_WAIT
    last_hit: float = -1e9
    shielded: bool = False

    def __post_init__(self) -> None:
        self.value = v.non_negative("Health.value", self.value)
        self.maximum = v.positive("Health.maximum", self.maximum)
        self.safe_wait = v.non_negative("Health.safe_wait", self.safe_wait)

    def damage(self, amount: float, now: float) -> bool:
        """Take ``amount`` of damage at time ``now``; returns whether it counted."""
        amount = v.non_negative("damage amount", amount)
        if self.shielded or now - self.last_hit < self.safe_wait:
            return False
        self.value = max(0.0, self.value - amount)
        self.last_hit = now
        return True

    def heal(self, amount: float) -> None:
        """Add health, up to the maximum."""
        self.value = min(self.maximum, self.value + v.non_negative("heal amount", amount))

    @property
    def dead(self) -> bool:
        """True at zero health."""
        return self.value <= 0


@component
@dataclass
class Score:
    """Points, with Pop's option to buy health every ``health_every`` points (0: never)."""

    value: int = 0
    health_every: int = 0
    bought: int = 0

    def add(self, points: int, health: Health | None = None) -> None:
        """Add points; when ``health_every`` is set, each threshold crossed heals 1."""
        self.value += int(points)
        if self.health_every > 0 and health is not None:
            earned = max(0, self.value) // self.health_every
            while self.bought < earned:
                self.bought += 1
                health.heal(1)


@component
@dataclass
class Counters:
    """Named integer counters a game keeps on an entity (jumps, bumps, hoops ...)."""

    values: dict[str, int] = field(default_factory=dict)

    def bump(self, name: str, by: int = 1) -> int:
        """Add ``by`` to counter ``name`` and return the new value."""
        self.values[name] = int(self.values.get(name, 0)) + by
        return self.values[name]

    def __getitem__(self, name: str) -> int:
        return int(self.values.get(name, 0))
