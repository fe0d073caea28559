"""Prefabs: the kinds of critter a configuration declares, turned into components and body rows."""
from __future__ import annotations

from typing import Any
from collections.abc import Callable

import numpy as np

from popecs.config.loader import GameConfig
from popecs.ecs.body import BodySpec
from popecs.ecs.components import Counters, Health, Name, Player, Score, tag
from popecs.ecs.shared import SharedComponents, copyable
from popecs.ecs.world import World
from popecs.render.components import Sprite, sprite_row_values
from popecs.render.sprite_book import SpriteBook


class Prefabs:
    """Makes entities from a configuration's ``[prefabs]``: ``prefabs.spawn("ball", position=(x, y))``.

    ``model_index`` maps an MD2 model path to the index the renderer knows
    it by (kept in the ``sprite_layer`` column); ``sprite_book`` holds the
    composite, image and bubble looks, in prefab order (their ``sprite_layer``).
    """

    def __init__(self, config: GameConfig, world: World) -> None:
        self.config = config
        self.world = world
        self.model_index: dict[str, int] = {}
        self.extra_components: dict[str, list[Callable[[], Any]]] = {}
        self.column_values: dict[str, dict[str, Any]] = {}  # prefab -> {column: value} plugins set (team ...)
        self._factories: dict[str, Callable[[], list[Any]]] = {}
        for p in config.prefabs.values():
            for tag_name in p["tags"]:  # every tag type known from the start, so a save holding one loads
                tag(tag_name)           # in a process that has not spawned that prefab yet
            model = p["sprite"].get("model") if p["sprite"] else ""
            if model and model not in self.model_index:
                self.model_index[model] = len(self.model_index)
        self.sprite_book = SpriteBook()
        self.book_layer = {name: self.sprite_book.add_sprite(self._sprite(p))
                           for name, p in config.prefabs.items() if p["sprite"]}  # fixed at start: saves agree

    @property
    def names(self) -> list[str]:
        """Declared prefab names."""
        return list(self.config.prefabs)

    def add_component(self, prefab: str, factory: Callable[[], Any]) -> None:
        """Give every future ``prefab`` entity an extra component made by ``factory()`` (rules use this)."""
        self._check(prefab)
        self.extra_components.setdefault(prefab, []).append(factory)
        self._factories.pop(prefab, None)

    def set_column(self, prefab: str, column: str, value: Any) -> None:
        """Give every future ``prefab`` body ``value`` in ``column`` (a column a plugin added: team, armed ...)."""
        self._check(prefab)
        if column not in self.world.columns.names:
            raise KeyError(f"set_column: the world has no column {column!r}")
        self.column_values.setdefault(prefab, {})[column] = value

    def _check(self, name: str) -> dict[str, Any]:
        try:
            return self.config.prefabs[name]
        except KeyError:
            raise KeyError(f"unknown prefab {name!r}; {self.config.file} declares: {', '.join(self.names)}") from None

    def build(self, name: str, position: tuple[float, float], velocity: tuple[float, float] | None = None,
              **overrides: Any) -> tuple[list[Any], BodySpec]:
        """The components and body spec of a new ``name`` entity (``overrides`` replace BodySpec fields)."""
        p = self._check(name)
        comps = self._make_components(name, p)
        return comps, self._body_spec(name, p, position, velocity, overrides)

    def component_factory(self, name: str) -> Callable[[], list[Any]]:
        """A function giving a fresh list of ``name``'s components on every call (for ``World.spawn_many``).

        The components are made and checked once; each call copies them
        (one level deep: each entity gets its own lists and dicts), which is
        what :meth:`build` would make, at a fraction of the cost. The
        function is a :class:`~popecs.ecs.shared.SharedComponents` template,
        so ``World.spawn_many`` makes no objects per body at all: each body
        gets its copies when its components are first read. Prefabs with a
        listener or components added by rules build afresh each time.
        """
        made = self._factories.get(name)
        if made is None:
            made = self._factories[name] = self._component_factory(name)
        return made

    def _component_factory(self, name: str) -> Callable[[], list[Any]]:
        p = self._check(name)
        if p["listener"] or self.extra_components.get(name):
            return lambda: self._make_components(name, p)
        templates = self._make_components(name, p)
        if not all(map(copyable, templates)):
            return lambda: self._make_components(name, p)
        return SharedComponents(templates)

    def _make_components(self, name: str, p: dict[str, Any]) -> list[Any]:
        comps: list[Any] = [Name(name)]
        for tag_name in p["tags"]:
            comps.append(Player() if tag_name == "Player" else tag(tag_name)())
        if p["health"]:
            comps.append(Health(**p["health"]))
        if p["score"]:
            comps.extend([Score(), Counters()])
        if p["listener"]:
            from popecs.input.listeners import listener_from_config
            comps.append(listener_from_config(p["listener"], f"prefab {name!r}"))
        if p["sprite"]:
            comps.append(self._sprite(p))
        for factory in self.extra_components.get(name, ()):
            comps.append(factory())
        return comps

    @staticmethod
    def _sprite(p: dict[str, Any]) -> Sprite:
        from popecs.config.sprites import sprite_component
        return sprite_component(p["sprite"])

    def _body_spec(self, name: str, p: dict[str, Any], position: tuple[float, float],
                   velocity: tuple[float, float] | None, overrides: dict[str, Any]) -> BodySpec:
        extra: dict[str, Any] = {}
        if p["sprite"]:
            sprite = self._sprite(p)
            layer = self.book_layer[name] if sprite.kind in ("composite", "image", "texture", "bubble") else \
                self.model_index.get(p["sprite"]["model"], 0)
            extra = sprite_row_values(sprite, layer)
        spec = BodySpec(position=position, velocity=velocity if velocity is not None else tuple(p["velocity"]),
                        heading=p["heading"], radius=p["radius"], mass=p["mass"] or None, density=p["density"],
                        bounciness=p["bounciness"], max_speed=p["max_speed"], fixed=p["fixed"],
                        absorber=p["absorber"], edge=p["edge"], lifetime=p["lifetime"], forces=tuple(p["forces"]),
                        layer=p["layer_bits"], mask=p["mask_bits"], extra=extra)
        if "solid" in self.world.columns.names:
            spec.extra["solid"] = p["solid"]
        if "prefab" in self.world.columns.names:
            spec.extra["prefab"] = self.names.index(name)
        spec.extra.update(self.column_values.get(name, {}))
        for key, value in overrides.items():
            if not hasattr(spec, key):
                raise TypeError(f"prefab override {key!r} is not a body field")
            setattr(spec, key, value)
        return spec

    def body_spec(self, name: str, position: tuple[float, float] = (0.0, 0.0),
                  velocity: tuple[float, float] | None = None, **overrides: Any) -> BodySpec:
        """The body spec :meth:`build` would give (without making components)."""
        return self._body_spec(name, self._check(name), position, velocity, overrides)

    def spawn(self, name: str, position: tuple[float, float], velocity: tuple[float, float] | None = None,
              *, later: bool = False, then: Callable[[int], None] | None = None, **overrides: Any) -> int | None:
        """Create a ``name`` entity now (returns it) or at the next flush (``later=True``, returns None)."""
        comps, spec = self.build(name, position, velocity, **overrides)
        if later:
            self.world.spawn_later(*comps, body=spec, then=then)
            return None
        entity = self.world.spawn(*comps, body=spec)
        if then is not None:
            then(entity)
        return entity

    def spawn_many(self, name: str, positions: Any, velocities: Any = None, *, later: bool = True,
                   columns: dict[str, Any] | None = None, components: Callable[[], Any] | None = None,
                   then: Callable[[Any], None] | None = None, **overrides: Any) -> Any:
        """Create ``len(positions)`` ``name`` entities in one bulk call (at the next flush unless ``later=False``).

        ``positions`` and ``velocities`` are ``(count, 2)`` arrays (no
        velocities: the prefab's), ``columns`` per-row values of other columns
        (``heading``, also the ``prev_heading`` unless given; ``lifetime`` ...), ``components`` a factory of extra
        components each entity gets besides the prefab's, ``overrides``
        BodySpec fields shared by all. Returns the new ids when not ``later``.
        """
        positions = np.asarray(positions, dtype=np.float64).reshape(-1, 2)
        count = len(positions)
        spec = self.body_spec(name, **overrides)
        base = self.component_factory(name)
        make = base if components is None else (lambda: [*base(), *components()])
        if columns and "heading" in columns and "prev_heading" not in columns:
            columns = {**columns, "prev_heading": columns["heading"]}  # as a spawn at that heading would have
        if velocities is None:
            velocities = np.broadcast_to(np.asarray(spec.velocity, dtype=np.float64), (count, 2))
        if later:
            self.world.spawn_many_later(count, make, body=spec, positions=positions, velocities=velocities,
                                        columns=columns, then=then)
            return None
        entities = self.world.spawn_many(count, make, body=spec, positions=positions, velocities=velocities,
                                         columns=columns)
        if then is not None:
            then(entities)
        return entities
