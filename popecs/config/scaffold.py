"""`popecs new NAME`: a new game folder (world configuration, rules, __main__) that runs at once.

It keeps the game contract of :mod:`popecs.gallery` (CONFIG, SUMMARY,
CONTROLS, ``__main__.main``), so ``popecs new NAME --into games`` joins
``popecs play`` at once.

The game it makes is small and complete: a top-down arena where arrow keys
move a player who collects coins and dodges a bouncing hazard. Edit the
configuration and the rules from there.
"""
from __future__ import annotations

import argparse
import importlib.util
import keyword
import sys
from pathlib import Path

WORLD = '''# {title}: a popecs world configuration. Every key is checked at start-up.
[game]
name = "{name}"
title = "{title}"
seed = 1
rules = "{module}.rules"
background = [0.08, 0.09, 0.14]

[world]
width = 30.0
height = 20.0
origin = [-15.0, -10.0]
shape = "rect"                 # or "xscroller" / "yscroller"

[camera]
zoom = 1.3

[collision]
layers = ["player", "coin", "hazard"]   # two bodies touch only if each one's collides_with names the other's layer

[forces.drag]
type = "drag"
coefficient = 0.5

[prefabs.player]
tags = ["Player"]
radius = 0.5
edge = "clamp"
max_speed = 12.0
forces = ["drag"]
layer = ["player"]
collides_with = ["coin", "hazard"]
score = true
health = {{ value = 3, maximum = 3 }}
listener = {{ type = "arrow", speed = 7.0 }}
sprite = {{ kind = "polygon", sides = 5, color = [0.3, 0.8, 1.0] }}
# sprite = {{ kind = "md2", model = "content:models/hopper.md2", skin = "content:models/hopper.pcx" }}  # bundled model

[prefabs.coin]
tags = ["Coin"]
radius = 0.35
fixed = true
solid = false
layer = ["coin"]
collides_with = ["player"]
sprite = {{ kind = "circle", color = [1.0, 0.85, 0.1] }}

[prefabs.hazard]
tags = ["Hazard"]
radius = 0.7
bounciness = 1.0
max_speed = 8.0
edge = "bounce"
layer = ["hazard"]
collides_with = ["player", "hazard"]
sprite = {{ kind = "circle", color = [0.9, 0.2, 0.25] }}

[[spawn]]
prefab = "player"
position = [0.0, 0.0]

[spawners.coins]
prefab = "coin"
rate = 0.5
max_alive = 6
x = [-14.0, 14.0]
y = [-9.0, 9.0]
start_count = 3

[spawners.hazards]
prefab = "hazard"
rate = 0.1
max_alive = 6
x = [-14.0, 14.0]
y = [-9.0, 9.0]
vx = [-4.0, 4.0]
vy = [-4.0, 4.0]
start_count = 2

[hud]
fields = ["score", "health", "coins"]
'''

RULES = '''"""{title}'s rules: what the world configuration can't say (popecs' docs/guide.md walks through more)."""
from popecs.ecs import Counters, Health, Player, Score, tag

Coin = tag("Coin")
Hazard = tag("Hazard")


def setup(game):
    """Register the collision rules (called once when the game is built)."""

    def pick_up(world, contact):  # contact.entity_a has Player, contact.entity_b has Coin
        world.component(contact.entity_a, Score).add(1)
        world.component(contact.entity_a, Counters).bump("coins")
        world.delete_later(contact.entity_b)  # deferred: applied at the step's flush

    def hurt(world, contact):
        world.component(contact.entity_a, Health).damage(1, world.time)  # Pop's 0.3 s safe-wait applies

    game.collisions.on(Player, Coin, pick_up)  # fires once, when they start touching
    game.collisions.on(Player, Hazard, hurt)


def summary(game):
    """Extra fields for the HUD and the --json report."""
    player = game.player
    counters = game.world.try_component(player, Counters) if player is not None else None
    return {{"coins": counters["coins"] if counters else 0}}
'''

INIT = '''"""{title}, a popecs game: collect the coins, dodge the bouncing hazards."""
from pathlib import Path

#: the game's world configuration
CONFIG = Path(__file__).resolve().parent / "world.toml"
#: one line for the gallery (`popecs play --list`): what the game is
SUMMARY = "{title}: collect the coins, dodge the bouncing hazards."
#: one line for the gallery: its keys
CONTROLS = "Arrow keys move; P pauses, Enter restarts."
'''

MAIN = '''"""`python -m {module}`: play {title} (a window, or headless with no display)."""
import sys

from popecs.loop.cli import game_main

from {module} import CONFIG


def main(argv=None):
    """Play {title} from the command line (`popecs play {name}` calls this too); returns the exit code."""
    return game_main(CONFIG, argv, prog="{name}", description="{title}, a popecs game.")


if __name__ == "__main__":
    sys.exit(main())
'''


def create_game(name: str, into: str | Path = ".") -> Path:
    """Write a new game package ``into/name`` and return its folder; refuses to overwrite."""
    if not name.isidentifier() or keyword.iskeyword(name) or name != name.lower():
        raise ValueError(f"game name must be a lower-case Python identifier (like 'mygame'), got {name!r}")
    into = Path(into)
    if not into.is_dir():
        raise ValueError(f"{into} is not a folder")
    folder = into / name
    if folder.exists():
        raise ValueError(f"{folder} already exists; choose another name or remove it")
    if name in sys.stdlib_module_names or importlib.util.find_spec(name) is not None:
        raise ValueError(f"{name!r} is already a Python module here (the game would shadow it); choose another name")
    module = f"{into.resolve().name}.{name}" if (into / "__init__.py").exists() else name
    fill = {"name": name, "title": name.replace("_", " ").title(), "module": module}
    folder.mkdir()
    (folder / "__init__.py").write_text(INIT.format(**fill))
    (folder / "world.toml").write_text(WORLD.format(**fill))
    (folder / "rules.py").write_text(RULES.format(**fill))
    (folder / "__main__.py").write_text(MAIN.format(**fill))
    return folder


def register(groups: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``popecs new`` to the command line."""
    new = groups.add_parser("new", help="start a new game: a world configuration, rules and __main__")
    new.add_argument("name", help="the game's package name (a lower-case identifier)")
    new.add_argument("--into", default=".", help="the folder to create it in (default: here; e.g. games)")
    new.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    try:
        folder = create_game(args.name, args.into)
    except ValueError as exc:
        print(f"popecs new: {exc}", file=sys.stderr)
        return 2
    in_package = (Path(args.into) / "__init__.py").exists()
    module = f"{Path(args.into).resolve().name}.{args.name}" if in_package else args.name
    where = Path(args.into).resolve() if module == args.name else Path(args.into).resolve().parent
    print(f"created {folder}: world.toml (the game), rules.py (what it can't say), __main__.py")
    print(f"play it:  cd {where} && python -m {module}")
    return 0
