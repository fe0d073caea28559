"""Shared components: one template for many packed bodies, each body's own copy made when it is first read.

Why. A bulk spawn of 1,000 balls made 1,000 ``(Name("ball"), Ball())``
tuples that then sat, one per row, until the balls were deleted; making
them, finding their signature, and freeing them (scattered, cold memory)
cost more than everything else a flush does. Most bodies of one spawn are
alike: a :class:`SharedComponents` keeps *one* template of their
components, every row of the spawn points at it, and a row is given its
own tuple of copies (:meth:`SharedComponents.own`) the first time any
code reads one of its components (``world.component``, esper's
``component_for_entity``, ``world.query``, ...), so every reader still
gets a per-entity mutable object, exactly equal to what the spawn asked
for: changing one body's Health never changes another's.

Where templates come from.

- A component factory (``world.spawn_many(n, lambda: (Name("ball"), Ball()))``)
  is still called once per entity, then :func:`share_made` checks the
  results: when they are provably interchangeable with copies of the first
  (below), the first becomes the template and the others are dropped
  while they are still in the cache. Otherwise every entity keeps its own
  tuple, as before.
- :class:`SharedComponents` may be passed as ``components`` directly (a
  prefab's factory is one): then nothing per entity is made at spawn.

What "interchangeable" means (checked in bulk, with C-level ``map`` calls):
every entity got the same component types in the same order; no object of
theirs is reachable from outside the spawn (reference counts are exactly
what the spawn's own lists account for, no weak references), so no code
can tell a later copy from the original; and per component slot, either
every entity got the *same* object (shared as it was), or each got its own
object of a plain class (instance ``__dict__``, no slots, no ``__del__``
or custom copying) whose fields are, per field, the same object for all,
or equal plain values of the same type (``str``, ``int``, ``bool``,
``bytes``, non-zero or same-signed ``float``), or an empty ``list`` /
``dict`` / ``set`` of its own. A copy is then the template's class, its
fields the template's values, each of its own containers a fresh copy.
Reading a body's components for a save file or digest uses the template
as it is (values, not identities, are written).
"""
from __future__ import annotations

import copy
import itertools
import math
import operator
import sys
import weakref
from collections.abc import Iterable, Sequence
from typing import Any

_ATOMS = (str, int, bool, bytes)
_CONTAINERS = (list, dict, set)
_CUSTOM_COPY = ("__del__", "__copy__", "__deepcopy__")
_SET = object.__setattr__
_SAME, _EMPTY, _DICT, _SLOTS = range(4)  # how a template component is copied: not at all, no fields, a dict, slots

#: the layout of a component class: ("dict", ()) for instances with a plain ``__dict__``, ("slots", names)
#: for instances with only ``__slots__``; None when a template copy could not be all of an instance
Layout = tuple[str, tuple[str, ...]]
_LAYOUTS: dict[type, Layout | None] = {}


class SharedComponents:
    """One tuple of template components that many packed rows share; :meth:`own` gives a row its own copies.

    ``components`` is the template (never handed to game code: read it
    only to look at values). Each copy is made as a prefab's factory
    always made its components: a new object of the template's class
    whose fields are the template's, with each ``list``, ``dict`` and
    ``set`` field copied one level (a subclass of one with ``copy.copy``);
    a component in ``shared_slots`` is not copied at all (every entity was
    given that same object). Calling the template (``template()``) gives
    :meth:`own` as a list, so it serves as a component factory too.
    TypeError if a component's class cannot be copied so (see
    :func:`copyable`).
    """

    __slots__ = ("components", "types", "_plans")

    def __init__(self, components: Sequence[Any], shared_slots: Iterable[int] = ()) -> None:
        self.components = tuple(components)
        self.types = tuple(map(type, self.components))
        shared = set(shared_slots)
        plans: list[tuple[Any, ...]] = []  # (how, object or class, fields, containers to copy), one per component
        for k, comp in enumerate(self.components):
            if k in shared:
                plans.append((_SAME, comp, (), ()))
                continue
            layout = layout_of(type(comp))
            if layout is None or not _complete(comp, layout):
                raise TypeError(f"{type(comp).__qualname__} cannot be copied from a template (it needs a plain "
                                "__dict__ or __slots__ with every slot set, and no __del__, __copy__ or __deepcopy__)")
            state = _state(comp, layout)
            mutable = tuple((key, type(value) if type(value) in _CONTAINERS else copy.copy)
                            for key, value in state.items() if isinstance(value, _CONTAINERS))
            how = _EMPTY if not state else _DICT if layout[0] == "dict" else _SLOTS
            plans.append((how, type(comp), state if how == _DICT else tuple(state.items()), mutable))
        self._plans = tuple(plans)

    def own(self) -> tuple[Any, ...]:
        """A fresh tuple of this template's components, for one entity."""
        out = []
        new = object.__new__
        for how, what, fields, mutable in self._plans:
            if how == _SAME:
                out.append(what)
                continue
            comp = new(what)
            if how == _DICT:
                state = comp.__dict__
                state.update(fields)
                for key, kind in mutable:
                    state[key] = kind(fields[key])
            elif how == _SLOTS:
                for key, value in fields:
                    _SET(comp, key, value)
                for key, kind in mutable:
                    _SET(comp, key, kind(getattr(comp, key)))
            out.append(comp)
        return tuple(out)

    def __call__(self) -> list[Any]:
        return list(self.own())

    def __repr__(self) -> str:
        return f"SharedComponents({', '.join(t.__name__ for t in self.types)})"


def layout_of(cls: type) -> Layout | None:
    """How instances of ``cls`` keep their fields, if a template copy (new object, same fields) is all of one.

    A plain ``__dict__`` (no ``__slots__`` anywhere in its bases) or only
    ``__slots__`` (every base has them; private, name-mangled slots not
    supported); never a class with ``__del__``, ``__copy__`` or
    ``__deepcopy__`` (it says copying is not that simple) or its own
    ``__new__``.
    """
    if cls in _LAYOUTS:
        return _LAYOUTS[cls]
    found: Layout | None = None
    bases = cls.__mro__[:-1]
    own_new: Any = cls.__new__
    plain = own_new is object.__new__ and not issubclass(cls, type) and bases and not any(
        getattr(cls, name, None) is not None for name in _CUSTOM_COPY)
    if plain and cls.__dictoffset__ and not any("__slots__" in vars(base) for base in bases):
        found = ("dict", ())
    elif plain and not cls.__dictoffset__ and all("__slots__" in vars(base) for base in bases):
        names: list[str] = []
        for base in reversed(bases):
            declared = vars(base)["__slots__"]
            names.extend((declared,) if isinstance(declared, str) else declared)
        names = [n for n in dict.fromkeys(names) if n not in ("__weakref__", "__dict__")]
        if not any(n.startswith("__") and not n.endswith("__") for n in names):
            found = ("slots", tuple(names))
    _LAYOUTS[cls] = found
    return found


def copyable(comp: Any) -> bool:
    """Whether a template copy of ``comp`` (a new object of its class with its fields) is all of it."""
    layout = layout_of(type(comp))
    return layout is not None and _complete(comp, layout)


def _complete(comp: Any, layout: Layout) -> bool:
    return layout[0] == "dict" or all(hasattr(comp, name) for name in layout[1])


def _state(comp: Any, layout: Layout) -> dict[str, Any]:
    if layout[0] == "dict":
        return dict(vars(comp))
    return {name: getattr(comp, name) for name in layout[1]}


def _refcounts(objs: list[Any]) -> list[int]:
    return list(map(sys.getrefcount, objs))


def _held_by(containers: int) -> int:
    """The reference count :func:`sys.getrefcount` reports for an object only ``containers`` lists (etc.) hold."""
    return (_ONE_HOLDER or 0) + containers - 1


def _one_holder() -> int | None:
    """What :func:`_refcounts` reports for an object held by its list alone (measured, not assumed).

    None where the interpreter keeps no reference counts to read (then
    nothing can be proved unheld, and :func:`share_made` never shares).
    """
    if not hasattr(sys, "getrefcount"):
        return None
    counts = {_refcounts([object()])[0] for _ in range(3)}
    return counts.pop() if len(counts) == 1 else None


_ONE_HOLDER = _one_holder()


_STATE = operator.attrgetter("__dict__")


def share_made(made: list[Any]) -> SharedComponents | None:
    """A template standing for every entity's components in ``made`` (one tuple or list per entity), or None.

    None unless the results are interchangeable with copies of the first
    (see the module's notes); the caller then keeps ``made`` as it is.
    ``made`` must be the only holder of the results. Costs a few C-level
    passes over the results, no Python per entity.

    The reference counts are taken before any local name binds an element
    (a name is a reference too): each result is held by ``made`` alone, each
    component by its result and its slot's ``column``.
    """
    n = len(made)
    if n < 2 or _ONE_HOLDER is None:
        return None
    result_counts = _refcounts(made)
    first = made[0]
    if type(first) not in (tuple, list):
        return None
    width = len(first)
    if all(map(operator.is_, made, itertools.repeat(first))):  # one object for all: shared as the caller shared it
        return SharedComponents(first, range(width))
    if result_counts != [_held_by(1)] * n or not set(map(type, made)) <= {tuple, list}:
        return None
    if list(map(len, made)) != [width] * n:
        return None
    shared_slots = []
    for k in range(width):
        column = list(map(operator.itemgetter(k), made))
        if all(map(operator.is_, column, itertools.repeat(column[0]))):
            shared_slots.append(k)
        elif not _interchangeable(column):
            return None
    return SharedComponents(first, shared_slots)


def _interchangeable(column: list[Any]) -> bool:
    """Whether each entity's component in this slot is its own, and a template copy of the first is equal to it."""
    n = len(column)
    if _refcounts(column) != [_held_by(2)] * n:  # each held by its entity's result and this list
        return False
    kind = type(column[0])
    layout = layout_of(kind)
    if layout is None or list(map(type, column)) != [kind] * n:
        return False
    if kind.__weakrefoffset__ and any(map(weakref.getweakrefcount, column)):
        return False
    if layout[0] == "slots":
        try:
            return all(_same_values(list(map(operator.attrgetter(name), column))) for name in layout[1])
        except AttributeError:  # a slot left unset
            return False
    states = list(map(_STATE, column))  # each held by its object and this list
    if _refcounts(states) != [_held_by(2)] * n:
        return False
    keys = list(states[0])
    if list(map(len, states)) != [len(keys)] * n:
        return False
    try:
        return all(_same_values(list(map(operator.itemgetter(key), states))) for key in keys)
    except KeyError:  # another entity's object has other fields
        return False


def _same_values(values: list[Any]) -> bool:
    """Whether every entity's value of one field is interchangeable with the first entity's.

    The same object for all; or equal values of one plain type (a float's
    zero of one sign; nan never equals itself); or each entity's own empty
    ``list``, ``dict`` or ``set`` (held by its owner alone).
    """
    n = len(values)
    kind = type(values[0])
    counts = _refcounts(values) if kind in _CONTAINERS else None  # each held by its owner and this list
    if all(map(operator.is_, values, itertools.repeat(values[0]))):
        return True  # a copy references the same object
    if list(map(type, values)) != [kind] * n:
        return False
    if kind in _ATOMS:
        return values == [values[0]] * n
    if kind is float:
        if values != [values[0]] * n:
            return False
        return values[0] != 0.0 or len(set(map(math.copysign, itertools.repeat(1.0), values))) == 1
    if kind in _CONTAINERS:
        return not any(map(len, values)) and counts == [_held_by(2)] * n
    return False
