"""Toolkit, the demo of Pop's toolkit: every force, control, weapon, sprite and sound of issue #13 in one world."""
from pathlib import Path

#: the game's world configuration
CONFIG = Path(__file__).resolve().parent / "world.toml"
#: one line for the gallery (`popecs play --list`)
SUMMARY = "Pop's toolkit in one world: seekers, evaders, a spring worm, a vortex, a sun, guns, sprites and sounds"
#: the controls, in one line
CONTROLS = ("arrows fly the ship, Space / left click fire, G / right click rubber shots at the cursor, "
            "WASD drive the car, the mouse leads the pointer")
