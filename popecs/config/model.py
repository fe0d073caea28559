"""The schema of a game's world configuration (TOML), section by section.

A game is a world configuration: its border and shape, camera, forces,
prefabs (kinds of critter), what to spawn at start, spawners, input
bindings, HUD, and a rules module for what the configuration can't say.
"""
from __future__ import annotations

from popecs.config.schema import Field
from popecs.physics.targets import TARGET_KINDS

EDGES = ("bounce", "wrap", "clamp", "die")

#: the most entities one [[spawn]] entry or spawner may ask for (so a typo can't hang start-up)
MAX_COUNT = 1_000_000

GAME = {
    "name": Field("str", doc="identifier of the game (save and replay files check it)"),
    "title": Field("str", "popecs game", doc="window title"),
    "seed": Field("int", 0, doc="seed of the world's random numbers (--seed overrides it)", low=0, high=2**63 - 1),
    "step": Field("positive", 1.0 / 120.0, doc="fixed simulation step, seconds (1e-4 to 0.1)", low=1e-4, high=0.1),
    "max_frame": Field("positive", 0.25,
                       doc="longest frame time fed to the clock, seconds (a slow frame runs at most this much game "
                           "time)"),
    "rules": Field("str", "", doc="module with setup(game) and optional step(game)"),
    "window": Field("vec2", [1280, 720], doc="window size in pixels (each 1 to 16384)", low=1, high=16384),
    "background": Field("color", [0.08, 0.09, 0.14], doc="colour behind everything"),
    "ground": Field("any", None, doc="colour of a ground strip along the bottom border (none: no strip)"),
}

WORLD = {
    "width": Field("positive", doc="width of the world, world units"),
    "height": Field("positive", doc="height of the world, world units"),
    "origin": Field("vec2", [0.0, 0.0], doc="lower-left corner of the world"),
    "shape": Field("str", "rect", choices=("rect", "xscroller", "yscroller"),
                   doc="rect: the camera may move both ways; xscroller / yscroller: it follows along that axis only"),
}

CAMERA = {
    "zoom": Field("positive", 1.0, doc="Pop's zoom: shows 1/zoom of the default 0.75 of the world (0.001 to 1000)",
                  low=1e-3, high=1e3),
    "projection": Field("str", "ortho", choices=("ortho", "perspective"),
                        doc="flat (ortho) or perspective view of the same rectangle"),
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
    "solver": Field("str", "iterated", choices=("iterated", "jacobi"),
                    doc="iterated: sequential impulses plus position passes, so stacks and piles rest; jacobi: "
                        "the old one-pass response (every contact from the same start, summed)"),
    "velocity_iterations": Field("int", 10, doc="the iterated solver's most velocity passes per step (1 to 1000)",
                                 low=1, high=1000),
    "position_iterations": Field("int", 10, doc="the iterated solver's most position passes per step (1 to 1000)",
                                 low=1, high=1000),
    "rest_steps": Field("nonneg", 2.0, doc="contacts approaching slower than this many steps of the bodies' own "
                                           "acceleration do not bounce (so resting piles do not jitter)"),
    "contact_margin": Field("nonneg", 0.05, doc="pairs this close (world units) reach the iterated solver before "
                                                "they touch, so an impact within the step is met in time"),
}

FORCE_COMMON = {"type": Field("str", choices=("gravity", "drag", "point_gravity", "vortex", "seek", "evade", "spring",
                                              "object_gravity"),
                              doc="which force; its settings are listed per type")}

SPRITE = {
    "kind": Field("str", "circle", choices=("circle", "polygon", "texture", "md2", "composite", "image", "bubble",
                                            "none", "md3"),
                  doc="how it is drawn (none: invisible; composite: its parts; image: a flipbook from a sprite sheet; "
                      "bubble: a hollow ring; texture: a picture, an image of one cell)"),
    "color": Field("color", [1.0, 1.0, 1.0, 1.0], doc="fill colour (tints a texture or MD2 skin)"),
    "sides": Field("int", 0, doc="polygon sides (at least 3 for kind = \"polygon\")"),
    "image": Field("str", "",
                   doc="texture image: a path relative to the configuration, or content:PATH for bundled files"),
    "model": Field("str", "",
                   doc="MD2 model: a path relative to the configuration, or content:models/NAME.md2 (bundled)"),
    "skin": Field("str", "", doc="MD2 skin path; default: found beside the model. md3: the skin name, as in "
                                 "lower_NAME.skin (default: \"default\")"),
    # md3 players (popecs.config.md3_sprites checks them, popecs.render.md3_world draws them)
    "player": Field("str", "", doc="md3: the player folder holding lower/upper/head.md3, animation.cfg and skins: a "
                                   "path relative to the configuration, absolute, or md3:PATH inside the MD3 search "
                                   "path (the POPECS_MD3_PATH folders; default ../shared/md3 beside the checkout)"),
    "weapon": Field("str", "", doc="md3: a weapon .md3 held on the torso's tag_weapon (same path forms as player); "
                                   "empty: none"),
    "scale": Field("positive", 1.0, doc="drawn size relative to the radius"),
    "offset": Field("vec2", [0.0, 0.0], doc="drawing offset in world units"),
    "animation": Field("str", "stand", doc="MD2 animation to start with (stand, run, jump, pain, death ...)"),
    # composite, image and bubble sprites (popecs.config.sprites checks them, popecs.render.sprite_book draws them)
    "parts": Field("any", [], doc="composite: its parts, drawn in order, turning with the heading: see "
                                  "[[prefabs.NAME.sprite.parts]]"),
    "frame": Field("vec2", [0, 0], doc="image: the size of one flipbook cell in pixels, [width, height], dividing the "
                                       "picture (cells count left to right, then top to bottom); [0, 0]: the whole "
                                       "picture is one cell", low=0),
    "frames": Field("int", 0, doc="image: how many cells the flipbook loops through (0: every cell from first_frame)",
                    low=0),
    "first_frame": Field("int", 0, doc="image: the cell the flipbook starts at", low=0),
    "fps": Field("positive", 8.0, doc="image: flipbook cells per second, counted from the body's age"),
    "width": Field("positive", 0.15, doc="bubble: the ring's width as a fraction of the radius (at most 1)", high=1.0),
    "rotate": Field("any", None, doc="true: turns with the body's heading; false: never turns; absent: polygons and "
                                     "composites turn, the other kinds do not"),
}

#: one part of a composite sprite ([[prefabs.NAME.sprite.parts]]); sizes are in units of the drawn radius
SPRITE_PART = {
    "shape": Field("str", choices=("circle", "ring", "polygon", "line"),
                   doc="circle: a filled disc; ring: a hollow circle; polygon: a regular polygon; line: a bar"),
    "offset": Field("vec2", [0.0, 0.0], doc="the part's centre at heading 0 (+x is forward), in radii"),
    "scale": Field("positive", 1.0, doc="circle, ring, polygon: its radius (a polygon's circumradius), in radii"),
    "angle": Field("number", 0.0, doc="its own turn, radians (a polygon's first vertex points along it)"),
    "sides": Field("int", 3, doc="polygon: how many sides (3 to 64)", low=3, high=64),
    "width": Field("positive", 0.2, doc="ring and line: the thickness, in radii"),
    "start": Field("vec2", [0.0, 0.0], doc="line: where it starts, in radii (offset is not used)"),
    "end": Field("vec2", [1.0, 0.0], doc="line: where it ends, in radii"),
    "color": Field("any", None, doc="its colour, [r, g, b] or [r, g, b, a]; absent: the body's colour"),
}

HEALTH = {
    "value": Field("nonneg", 5.0, doc="health at spawn (at most maximum)"),
    "maximum": Field("positive", 5.0, doc="most health it can have"),
    "safe_wait": Field("nonneg", 0.3,
                       doc="seconds after a hit during which further damage is ignored (Pop's safe-wait)"),
}

ARMED = {
    "bullet": Field("str", doc="the prefab its shots are (an ordinary prefab: radius, sprite, max_speed ...)"),
    "kind": Field("str", "plain", choices=("plain", "rubber", "missile"),
                  doc="plain: dies on its first hit and at the world's edge; rubber: bounces off walls and edges "
                      "and lives its lifetime; missile: homes on the nearest 'target', dies on its first hit"),
    "fire": Field("str", "fire", doc="the action that fires it while held (ignored with auto)"),
    "auto": Field("bool", False, doc="fires on its own every 'wait' seconds, from a random phase (enemies, UFOs)"),
    "wait": Field("nonneg", 0.06, doc="seconds between shots (Pop: 0.06; at most one shot a step)", high=3600.0),
    "muzzle_speed": Field("nonneg", 10.0, doc="speed a shot gets along the aim, added to the shooter's velocity",
                          high=1e6),
    "lifetime": Field("nonneg_inf", 3.0, doc="seconds a shot lives (> 0; inf: until it hits); replaces the "
                                             "bullet prefab's own lifetime"),
    "damage": Field("nonneg", 1.0, doc="health a hit takes from a target with health (rubber: each new touch)"),
    "aim": Field("str", "heading", choices=("heading", "cursor", "nearest"),
                 doc="heading: along the shooter's heading; cursor: at the mouse's world position while it is over "
                     "the window; nearest: at the nearest body tagged 'target' (else the heading)"),
    "target": Field("str", "", doc="tag aimed at (aim = \"nearest\") and homed on (missiles)"),
    "range": Field("nonneg_inf", float("inf"), doc="aim and home only at targets this close (> 0; inf: any)"),
    "max_bullets": Field("int", 8, doc="most live shots of this weapon per shooter; a new one removes the oldest "
                                       "(0: no limit)", low=0, high=1_000_000),
    "homing": Field("nonneg", 20.0, doc="a missile's acceleration toward its target (Pop: 20)"),
    "kill_score": Field("int", 1, doc="points the shooter's score gets for each kill"),
}

PREFAB = {
    "radius": Field("positive", 0.5, doc="body radius; with density, mass = density * radius**3 must be finite"),
    "mass": Field("positive", 0.0, doc="mass; absent (0): density * radius**3"),
    "density": Field("positive", 1.0, doc="mass per radius cubed, used when mass is not given"),
    "bounciness": Field("unit", 1.0, doc="restitution in collisions and at bouncing edges (1: elastic)"),
    "max_speed": Field("nonneg_inf", 3.0, doc="speed limit (inf: none)"),
    "fixed": Field("bool", False, doc="never moves (walls, pickups): collisions push only the other body"),
    "absorber": Field("bool", False, doc="keeps its velocity in collisions (the other body takes the whole response)"),
    "solid": Field("bool", True, doc="false: a sensor that only triggers rule handlers"),
    "edge": Field("any", "bounce", doc="one of bounce, wrap, clamp, die, or an [x, y] pair of them"),
    "lifetime": Field("nonneg_inf", float("inf"), doc="seconds before it dies (inf: forever)"),
    "forces": Field("list[str]", [], doc="names of the [forces] that act on it"),
    "layer": Field("list[str]", [], doc="collision layers this prefab is on (none: it meets nothing)"),
    "collides_with": Field("list[str]", [], doc="collision layers it collides with (without [collision].layers, all)"),
    "tags": Field("list[str]", [],
                  doc="tag components it gets (\"Player\", or your own, such as \"Coin\" for tag(\"Coin\")); rules "
                      "name them"),
    "velocity": Field("vec2", [0.0, 0.0], doc="velocity at spawn"),
    "heading": Field("number", 0.0, doc="heading at spawn, radians (0: facing +x)"),
    "health": Field("table", {}, doc="a Health component: see [prefabs.NAME.health] (absent: none)"),
    "score": Field("bool", False, doc="gets Score and Counters components (the player's score)"),
    "listener": Field("table", {},
                      doc="a listener that moves it from input: see [prefabs.NAME.listener] (absent: none)"),
    "sprite": Field("table", {}, doc="how it is drawn: see [prefabs.NAME.sprite] (absent: not drawn)"),
    "armed": Field("any", {}, doc="its weapon, or an array of up to 4: see [prefabs.NAME.armed] (absent: unarmed)"),
    "team": Field("str", "", doc="team name: shots of a team never hit its members or each other (an armed "
                                 "prefab without one is a team of its own)"),
}

SPAWN = {
    "prefab": Field("str", doc="name of the prefab to spawn"),
    "position": Field("vec2", [0.0, 0.0], doc="where (each of count at the same place)"),
    "velocity": Field("any", None, doc="an [vx, vy] pair; absent: the prefab's velocity"),
    "count": Field("int", 1, doc="how many (0 to 1e6)", low=0, high=MAX_COUNT),
    "spacing": Field("vec2", [0.0, 0.0], doc="each entity after the first is this much further from position "
                                             "(a row, a worm's segments)"),
    "chain": Field("bool", False, doc="link them: each entity targets the one made just before it, the first "
                                      "one the last of the entry above (a worm's head), for forces with "
                                      "target = \"chain\" (a worm's springs)"),
}

SPAWNER = {
    "prefab": Field("str", doc="name of the prefab it spawns"),
    "rate": Field("nonneg", 1.0, doc="spawns per second"),
    "max_alive": Field("int", 100, doc="most alive at once (0 to 1e6)", low=0, high=MAX_COUNT),
    "x": Field("vec2", [0.0, 0.0], doc="x range; relative to the target when 'relative_to' is set"),
    "y": Field("vec2", [0.0, 0.0], doc="y range to pick from (uniformly, with the world's RNG)"),
    "vx": Field("vec2", [0.0, 0.0], doc="x velocity range"),
    "vy": Field("vec2", [0.0, 0.0], doc="y velocity range"),
    "relative_to": Field("str", "", choices=("", "player"), doc="\"player\": x is relative to the player's position"),
    "start_count": Field("int", 0, doc="spawned at start (0 to 1e6)", low=0, high=MAX_COUNT),
    "radius": Field("vec2", [0.0, 0.0], doc="radius range; [0, 0] keeps the prefab's radius"),
    "colors": Field("any", [], doc="list of [r, g, b(, a)] colours to pick from; empty keeps the prefab's"),
}

BACKDROP = {
    "hills": Field("int", 0, doc="flat hills along the ground, drawn behind everything (view only)"),
    "clouds": Field("int", 0, doc="flat clouds in the upper part of the world (view only)"),
    "hill_color": Field("color", [0.42, 0.68, 0.35], doc="colour of the hills"),
    "cloud_color": Field("color", [1.0, 1.0, 1.0, 0.85], doc="colour of the clouds"),
    "seed": Field("int", 0, doc="where they go (not the game's RNG: scenery never changes the simulation)"),
}

HUD = {
    "show_fps": Field("bool", True, doc="show frames per second"),
    "show_profile": Field("bool", False, doc="show per-system timings (as --profile does)"),
    "fields": Field("list[str]", ["score", "health"],
                    doc="status fields shown on the HUD and in the --json summary's report (checked against the "
                        "game's status())"),
}

INPUT = {
    "bindings": Field("table", {}, doc="keys and gamepad buttons per action: see [input.bindings]"),
    "actions": Field("list[str]", [], doc="the game's own action names, beyond popecs' (e.g. \"dash\")"),
}

TOP = {
    "game": Field("table", doc="the game: name, title, seed, step, rules module"),
    "world": Field("table", doc="the world's size and shape"),
    "camera": Field("table", {}, doc="the view"),
    "collision": Field("table", {}, doc="collision layers"),
    "forces": Field("table", {}, doc="named forces, one table each: [forces.NAME]"),
    "prefabs": Field("table", {}, doc="kinds of entity, one table each: [prefabs.NAME]"),
    "spawn": Field("any", [], doc="entities made at start: [[spawn]] entries"),
    "spawners": Field("table", {}, doc="entities made while playing: [spawners.NAME]"),
    "input": Field("table", {}, doc="key bindings and the game's own actions"),
    "hud": Field("table", {}, doc="the heads-up display"),
    "backdrop": Field("table", {}, doc="scenery drawn behind everything"),
    "rules": Field("table", {}, doc="parameters for the rules module, checked by its RULES_SCHEMA"),
    "events": Field("table", {}, doc="the game's own events and the contacts that raise events: see [events]"),
    "sounds": Field("table", {}, doc="the mixer and which sound each event plays: see [sounds] and [sounds.EVENT]"),
    "env": Field("table", {}, doc="the game as a Gymnasium environment (popecs.envs): observation, actions, reward: "
                                  "see [env]"),
}

EVENTS = {
    "custom": Field("list[str]", [], doc="the game's own event names, raised by its rules with "
                                         "popecs.events.emit(world, name) (so [sounds] may map them)"),
    "contacts": Field("table", {}, doc="event name = a pair of kinds (prefab tags) such as [\"Player\", \"Gem\"], or "
                                       "a list of pairs: the event is raised when two such bodies start touching "
                                       "(e.g. bump, pickup, or a new name)"),
}

SOUNDS = {
    "volume": Field("unit", 1.0, doc="master volume of every sound (0 to 1)"),
    "seed": Field("int", 0, low=0, high=2**63 - 1,
                  doc="seed of the pitch variation (its own numbers: sound never changes the simulation)"),
    "voices": Field("int", 16, low=1, high=256, doc="most sounds playing at once (a new one stops the oldest)"),
}

#: what a player's observation may hold ([env].player), in this order
ENV_PLAYER_FEATURES = ("position", "velocity", "heading", "health")
#: what each of the nearest bodies' observation may hold ([env].bodies), in this order, after a 1/0 "present" flag
ENV_BODY_FEATURES = ("offset", "velocity", "radius", "kind")

ENV = {
    "observation": Field("str", "bodies", choices=("bodies", "pixels"),
                         doc="bodies: a fixed-size vector (the player's state and the nearest bodies, relative and "
                             "scaled); pixels: the headless renderer's picture, [env].pixels in size"),
    "player": Field("list[str]", ["position", "velocity", "health"],
                    doc="the player's features: position (in the border, -1 to 1), velocity (/ velocity_scale), "
                        "heading (cos, sin), health (value / maximum)"),
    "bodies": Field("list[str]", list(ENV_BODY_FEATURES),
                    doc="each near body's features after its present flag: offset from the player (/ "
                        "position_scale, the short way round a wrapping edge), velocity relative to the player (/ "
                        "velocity_scale), radius (/ position_scale), kind (one-hot over [env].kinds)"),
    "nearest": Field("int", 8, low=0, high=256, doc="how many of the nearest bodies are observed (fewer: the rest "
                                                    "of the slots are zeros, present flag 0)"),
    "kinds": Field("list[str]", [], doc="the prefabs whose bodies are observed, in one-hot order (empty: every "
                                        "prefab but the player's)"),
    "sight": Field("nonneg_inf", float("inf"), doc="bodies farther than this from the player are not observed"),
    "position_scale": Field("positive", 10.0, doc="world units that count as 1.0 in offsets and radii"),
    "velocity_scale": Field("positive", 10.0, doc="world units per second that count as 1.0 in velocities"),
    "clip": Field("positive", 5.0, doc="every feature is clipped to [-clip, clip] (the observation space's bounds)"),
    "pixels": Field("vec2", [84, 84], low=8, high=4096, doc="observation = \"pixels\": the picture's [width, height]"),
    "render_size": Field("vec2", [640, 360], low=8, high=4096,
                         doc="render_mode = \"rgb_array\": the frames' [width, height]"),
    "actions": Field("list[str]", [], doc="the actions the agent presses (empty: those the player's listener "
                                          "reads, its weapons' fire action and [input].actions)"),
    "action_space": Field("str", "discrete", choices=("discrete", "multibinary"),
                          doc="discrete: one of every combination of the actions (2**n, n at most 10); "
                              "multibinary: one 0/1 per action"),
    "frame_skip": Field("int", 4, low=1, high=1000, doc="simulation steps per env step (the action is held for all "
                                                       "of them)"),
    "max_frames": Field("int", 2000, low=1, high=10**9, doc="env steps after which an episode is truncated"),
    "reward": Field("table", {"score": 1.0, "health": 1.0},
                    doc="status field = weight: each env step's reward is the sum of weight times the field's change "
                        "(the default: score gained minus health lost); fields are the --json summary's numbers"),
    "alive_reward": Field("number", 0.0, doc="added to the reward of each env step that does not end the game"),
}

#: one [sounds] entry: ``EVENT = "file"`` is short for ``[sounds.EVENT] sound = "file"``
SOUND = {
    "sound": Field("str", doc="a .wav, .ogg, .flac or .mp3 file relative to the configuration, or one of the "
                              "effects popecs makes: content:sounds/NAME.wav (hop, jump, score, bump, hit, pickup, "
                              "fire, explode, game_over, restart, fanfare)"),
    "gain": Field("nonneg", 1.0, high=4.0, doc="loudness of this sound (samples are multiplied by it; 0 to 4)"),
    "pitch": Field("positive", 1.0, low=0.25, high=4.0,
                   doc="playback rate: 2 plays an octave higher and half as long (0.25 to 4)"),
    "variation": Field("unit", 0.0, high=0.5,
                       doc="each play's rate is pitch * (1 + variation * u), u uniform in [-1, 1) (0 to 0.5)"),
    "cooldown": Field("nonneg", 0.0, doc="seconds after a play during which this event plays nothing more"),
}

#: what the target settings of seek, spring and object_gravity mean (popecs.physics.targets)
TARGET_SETTINGS_DOC: dict[str, str] = {
    "target": "what it aims at: player (the Player), nearest (the nearest body with `tag`), entity (the one "
              "called `name`), point (`point`), chain (each body's own target: [[spawn]] chain = true links "
              "each entity to the one before it)",
    "tag": "target = \"nearest\": the tag to look for (a prefab's tags, e.g. \"Asteroid\")",
    "name": "target = \"entity\": its name (a prefab's entities are named after the prefab, e.g. \"sun\")",
    "point": "target = \"point\": the point [x, y]",
    "max_distance": "a target farther than this is ignored (> 0; inf: any distance)",
}

#: what each force type's settings mean ([forces.NAME] with ``type = ...``); the settings themselves, their
#: types and defaults are the fields of popecs.physics.FORCE_TYPES, which the loader passes them to
FORCE_SETTINGS_DOC: dict[str, dict[str, str]] = {
    "gravity": {
        "intensity": "acceleration it gives every body, world units / s**2 (mass does not matter)",
        "direction": "which way it pulls (any non-zero vector; normalised)",
    },
    "drag": {
        "coefficient": "force per unit of relative velocity, coefficient * (wind - velocity) (>= 0)",
        "wind": "the velocity drag pulls toward ([vx, vy]: a steady wind blows bodies along at that velocity)",
    },
    "point_gravity": {
        "intensity": "strength: force = intensity * mass / distance**2 toward the centre",
        "center": "the point it pulls toward",
        "min_distance": "distances below this count as this (no infinite pull at the centre; > 0)",
    },
    "vortex": {
        "strength": "how hard bodies are dragged into the swirl: force = strength * (swirl velocity - velocity) "
                    "(>= 0; Pop's friction)",
        "spiral_angle": "radians between the swirl and the line out from the centre: pi/2 circles, less spirals "
                        "outward, more (Pop's 0.6 pi) inward; negative turns clockwise",
        "center": "the eye of the vortex",
        "spin": "swirl speed per unit of distance from the centre, 1/s (at spiral_angle = pi/2, rad/s)",
    },
    "seek": {
        **TARGET_SETTINGS_DOC,
        "intensity": "acceleration toward the target, world units / s**2 (>= 0; mass does not matter)",
        "speed": "the speed it steers toward the target at (inf: the body's max_speed; both inf: straight "
                 "acceleration at it)",
    },
    "evade": {
        "tag": "the tag of the bodies it flees, the nearest one at a time (Pop's evade-bullet: \"Bullet\")",
        "radius": "it flees only bodies within this distance (> 0; inf: any)",
        "intensity": "acceleration away, world units / s**2 (>= 0; Pop's evade-bullet is 64: 8 applied twice)",
        "dart": "while fleeing, its max speed is this times its standard one (> 0)",
        "ignore_cos": "an enemy whose motion makes a cosine below this with the line to the body is moving away "
                      "and ignored ([-1, 1]; -1: never ignore)",
        "dodge_cos": "an enemy coming on with a cosine above this is dodged sideways, not fled in line ([-1, 1])",
    },
    "spring": {
        **TARGET_SETTINGS_DOC,
        "stiffness": "force per unit of stretch beyond the rest length (>= 0): on a fixed target a body "
                     "oscillates at sqrt(stiffness / mass) rad/s",
        "rest_length": "the length at which the spring pulls nothing (>= 0)",
        "damping": "force per unit of velocity relative to the target (>= 0): makes chains follow smoothly",
        "rod": "Pop's spring rod: a body closer than rest_length is put back at it",
    },
    "object_gravity": {
        **TARGET_SETTINGS_DOC,
        "intensity": "G: acceleration = intensity * target mass / distance**2 toward the target (a fixed point "
                     "has mass 1)",
        "min_distance": "distances below this count as this (> 0)",
    },
}

#: allowed values of force settings limited to a few: (type, setting) -> values
FORCE_CHOICES: dict[tuple[str, str], tuple[str, ...]] = {
    (kind, "target"): TARGET_KINDS for kind in ("seek", "spring", "object_gravity")}

#: what each listener type's settings mean ([prefabs.NAME].listener with ``type = ...``); the settings, their
#: types and defaults are the fields of popecs.input.LISTENER_TYPES (less their running state)
LISTENER_SETTINGS_DOC: dict[str, dict[str, str]] = {
    "hopper": {
        "walk_speed": "x speed while left or right is held (>= 0)",
        "hop_acceleration": "upward acceleration while a hop lasts (>= 0; must beat gravity to rise)",
        "hop_time": "longest a hop pushes, seconds (holding longer adds nothing)",
        "hop_wait": "seconds between hops (a new hop in mid-air adds to the current one)",
        "hop_min_time": "shortest a hop pushes once started, seconds (a short tap still gives a real hop; <= hop_time)",
        "ceiling": "the hop's thrust never lifts the body's top above this world height (inf: no ceiling)",
        "max_chain": "most hops in one flight, counted again on landing (0: no limit)",
        "ground": "the height the body stands on when it lands (not set: the world's bottom border)",
        "left_action": "the action that walks left",
        "right_action": "the action that walks right",
        "hop_actions": "the action or actions that hop",
    },
    "arrow": {
        "speed": "speed along the pressed direction in velocity mode (>= 0)",
        "mode": "velocity: the keys set the velocity; accelerate: they set the body's own acceleration",
        "acceleration": "acceleration along the pressed direction in accelerate mode (>= 0)",
        "stop_when_idle": "velocity mode: stop when no direction is held",
        "face": "turn the heading toward the direction of travel",
    },
    "scooter": {
        "turn_rate": "radians per second that left / right turn the heading (>= 0)",
        "thrust": "acceleration along the heading while up is held (>= 0)",
        "brake": "deceleration while down is held; it stops, never reverses (>= 0)",
        "align_velocity": "the velocity turns with the heading, like a scooter",
    },
    "car": {
        "acceleration": "acceleration along the heading while up is held (>= 0)",
        "brake": "deceleration while down is held rolling forward (or up rolling backward); stops exactly (>= 0)",
        "reverse_acceleration": "backward acceleration while down is held once stopped (>= 0)",
        "turn_rate": "radians per second left / right steer once held ramp_time (Pop: 2 pi; >= 0)",
        "turn_rate_start": "radians per second left / right steer while held under ramp_time (Pop: 0.2 pi; >= 0)",
        "ramp_time": "seconds a turn key is held before the turn rate rises to turn_rate (>= 0)",
        "left_action": "the action that steers left (counter-clockwise)",
        "right_action": "the action that steers right",
        "up_action": "the action that accelerates",
        "down_action": "the action that brakes, then reverses",
        "stick": "the gamepad's left stick steers and throttles too (its lean, in place of the keys)",
    },
    "spaceship": {
        "thrust": "acceleration along the heading while up is held (>= 0)",
        "reverse_thrust": "acceleration backward while down is held (>= 0; 0: none)",
        "turn_rate": "radians per second left / right turn once held ramp_time (Pop: 2 pi; >= 0)",
        "turn_rate_start": "radians per second left / right turn while held under ramp_time (Pop: 0.2 pi; >= 0)",
        "ramp_time": "seconds a turn key is held before the turn rate rises to turn_rate (>= 0)",
        "left_action": "the action that turns left (counter-clockwise); turning keeps the momentum",
        "right_action": "the action that turns right",
        "up_action": "the action that thrusts forward",
        "down_action": "the action that thrusts backward",
        "stick": "the gamepad's left stick turns and thrusts too (its lean, in place of the keys)",
    },
    "cursor": {
        "max_speed": "fastest it follows the mouse, world units / s; the body's speed limit is raised to it (>= 0)",
        "min_move": "a cursor nearer than this leaves the body still (>= 0)",
        "clamp": "keep the target inside the world border (less the body's radius)",
        "face": "turn the heading toward the motion",
    },
}

#: allowed values of listener settings limited to a few (type, setting) -> values
LISTENER_CHOICES: dict[tuple[str, str], tuple[str, ...]] = {("arrow", "mode"): ("velocity", "accelerate")}

#: what each of popecs' actions does ([input.bindings] keys); a game's own actions come from [input].actions
ACTION_DOC: dict[str, str] = {
    "left": "move left (hopper: walk; scooter, car, spaceship: turn counter-clockwise)",
    "right": "move right (hopper: walk; scooter, car, spaceship: turn clockwise)",
    "up": "move up (hopper: hop; scooter, spaceship: thrust; car: accelerate)",
    "down": "move down (scooter: brake; car: brake, then reverse; spaceship: thrust backward)",
    "hop": "hop (hopper)",
    "fire": "fire (read by the game's own rules)",
    "pause": "pause and resume",
    "restart": "play again after game over",
    "fullscreen": "window / fullscreen",
    "screenshot": "save a screenshot",
    "zoom_in": "zoom in",
    "zoom_out": "zoom out",
    "quit": "quit",
    "mouse_left": "the left mouse button (always reported while held; bind keys to it: Z for a click)",
    "mouse_right": "the right mouse button (always reported while held)",
    "mouse_middle": "the middle mouse button (always reported while held)",
    "tool_pick": "with --tools: the pick tool (a click selects a critter and shows its components)",
    "tool_drag": "with --tools: the drag tool (hold the button to carry a critter; letting go throws it)",
    "tool_pin": "with --tools: the pin tool (a click fixes a critter in place, another click frees it)",
    "tool_zap": "with --tools: the zap tool (a click deletes a critter, never the player)",
    "tool_replicate": "with --tools: the replicate tool (a click adds a copy beside a critter, never the player)",
    "mute": "sound off / on",
}
