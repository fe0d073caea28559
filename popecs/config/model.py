"""The schema of a game's world configuration (TOML), section by section.

A game is a world configuration: its border and shape, camera, forces,
prefabs (kinds of critter), what to spawn at start, spawners, input
bindings, HUD, and a rules module for what the configuration can't say.
"""
from __future__ import annotations

from popecs.config.schema import Field

EDGES = ("bounce", "wrap", "clamp", "die")

#: the most entities one [[spawn]] entry or spawner may ask for (so a typo can't hang start-up)
MAX_COUNT = 1_000_000

GAME = {
    "name": Field("str", doc="identifier of the game (save and replay files check it)"),
    "title": Field("str", "popecs game"),
    "seed": Field("int", 0, low=0, high=2**63 - 1),
    "step": Field("positive", 1.0 / 120.0, doc="fixed simulation step, seconds (1e-4 to 0.1)", low=1e-4, high=0.1),
    "max_frame": Field("positive", 0.25, doc="longest frame time fed to the clock"),
    "rules": Field("str", "", doc="module with setup(game) and optional step(game)"),
    "window": Field("vec2", [1280, 720], doc="window size in pixels (each 1 to 16384)", low=1, high=16384),
    "background": Field("color", [0.08, 0.09, 0.14]),
    "ground": Field("any", None, doc="colour of a ground strip along the bottom border (none: no strip)"),
}

WORLD = {
    "width": Field("positive"),
    "height": Field("positive"),
    "origin": Field("vec2", [0.0, 0.0]),
    "shape": Field("str", "rect", choices=("rect", "xscroller", "yscroller")),
}

CAMERA = {
    "zoom": Field("positive", 1.0, doc="Pop's zoom: shows 1/zoom of the default 0.75 of the world (0.001 to 1000)",
                  low=1e-3, high=1e3),
    "projection": Field("str", "ortho", choices=("ortho", "perspective")),
    "track": Field("bool", True, doc="follow the player"),
    "margin": Field("unit", 0.85, doc="the player's body (and the lead point) stay within this central part of "
                                       "the view, where the world's border allows"),
    "lead": Field("vec2", [0.0, 0.0], doc="track this far ahead of the player (see what is coming); shrinks "
                                          "when the view is too small for it, the player always stays in view"),
    "anchor": Field("str", "auto", choices=("auto", "ground", "center"),
                    doc="where the axis that does not track rests: ground = the world's bottom (y-scroller: left) "
                        "on the screen's edge, center = the world's middle; auto = ground in an x-scroller, "
                        "else center. The view still moves along it to keep the player in"),
}

COLLISION = {
    "layers": Field("list[str]", [], doc="names of collision layers, in bit order"),
}

FORCE_COMMON = {"type": Field("str", choices=("gravity", "drag", "point_gravity"))}

SPRITE = {
    "kind": Field("str", "circle", choices=("circle", "polygon", "texture", "md2", "none")),
    "color": Field("color", [1.0, 1.0, 1.0, 1.0]),
    "sides": Field("int", 0, doc="polygon sides"),
    "image": Field("str", "",
                   doc="texture image: a path relative to the configuration, or content:PATH for bundled files"),
    "model": Field("str", "",
                   doc="MD2 model: a path relative to the configuration, or content:models/NAME.md2 (bundled)"),
    "skin": Field("str", "", doc="MD2 skin path; default: found beside the model"),
    "scale": Field("positive", 1.0, doc="drawn size relative to the radius"),
    "offset": Field("vec2", [0.0, 0.0], doc="drawing offset in world units"),
    "animation": Field("str", "stand"),
}

HEALTH = {
    "value": Field("nonneg", 5.0),
    "maximum": Field("positive", 5.0),
    "safe_wait": Field("nonneg", 0.3),
}

PREFAB = {
    "radius": Field("positive", 0.5, doc="body radius; with density, mass = density * radius**3 must be finite"),
    "mass": Field("positive", 0.0),  # 0 here means: density * radius**3
    "density": Field("positive", 1.0),
    "bounciness": Field("unit", 1.0),
    "max_speed": Field("nonneg_inf", 3.0, doc="speed limit (inf: none)"),
    "fixed": Field("bool", False),
    "absorber": Field("bool", False),
    "solid": Field("bool", True, doc="false: a sensor that only triggers rule handlers"),
    "edge": Field("any", "bounce", doc="one of bounce, wrap, clamp, die, or an [x, y] pair of them"),
    "lifetime": Field("nonneg_inf", float("inf"), doc="seconds before it dies (inf: forever)"),
    "forces": Field("list[str]", []),
    "layer": Field("list[str]", [], doc="collision layers this prefab is on (none: it meets nothing)"),
    "collides_with": Field("list[str]", [], doc="collision layers it collides with (without [collision].layers, all)"),
    "tags": Field("list[str]", []),
    "velocity": Field("vec2", [0.0, 0.0]),
    "heading": Field("number", 0.0),
    "health": Field("table", {}),
    "score": Field("bool", False),
    "listener": Field("table", {}),
    "sprite": Field("table", {}),
}

SPAWN = {
    "prefab": Field("str"),
    "position": Field("vec2", [0.0, 0.0]),
    "velocity": Field("any", None, doc="an [vx, vy] pair; absent: the prefab's velocity"),
    "count": Field("int", 1, doc="how many (0 to 1e6)", low=0, high=MAX_COUNT),
}

SPAWNER = {
    "prefab": Field("str"),
    "rate": Field("nonneg", 1.0, doc="spawns per second"),
    "max_alive": Field("int", 100, doc="most alive at once (0 to 1e6)", low=0, high=MAX_COUNT),
    "x": Field("vec2", [0.0, 0.0], doc="x range; relative to the target when 'relative_to' is set"),
    "y": Field("vec2", [0.0, 0.0]),
    "vx": Field("vec2", [0.0, 0.0]),
    "vy": Field("vec2", [0.0, 0.0]),
    "relative_to": Field("str", "", choices=("", "player")),
    "start_count": Field("int", 0, doc="spawned at start (0 to 1e6)", low=0, high=MAX_COUNT),
    "radius": Field("vec2", [0.0, 0.0], doc="radius range; [0, 0] keeps the prefab's radius"),
    "colors": Field("any", [], doc="list of [r, g, b(, a)] colours to pick from; empty keeps the prefab's"),
}

BACKDROP = {
    "hills": Field("int", 0, doc="flat hills along the ground, drawn behind everything (view only)"),
    "clouds": Field("int", 0, doc="flat clouds in the upper part of the world (view only)"),
    "hill_color": Field("color", [0.42, 0.68, 0.35]),
    "cloud_color": Field("color", [1.0, 1.0, 1.0, 0.85]),
    "seed": Field("int", 0, doc="where they go (not the game's RNG: scenery never changes the simulation)"),
}

HUD = {
    "show_fps": Field("bool", True),
    "show_profile": Field("bool", False),
    "fields": Field("list[str]", ["score", "health"]),
}

INPUT = {
    "bindings": Field("table", {}),
    "actions": Field("list[str]", [], doc="the game's own action names, beyond popecs' (e.g. \"dash\")"),
}

TOP = {
    "game": Field("table"),
    "world": Field("table"),
    "camera": Field("table", {}),
    "collision": Field("table", {}),
    "forces": Field("table", {}),
    "prefabs": Field("table", {}),
    "spawn": Field("any", []),
    "spawners": Field("table", {}),
    "input": Field("table", {}),
    "hud": Field("table", {}),
    "backdrop": Field("table", {}),
    "rules": Field("table", {}, doc="parameters for the rules module, checked by its RULES_SCHEMA"),
}
