"""Worms, Pop's worms game: shoot the segment worms to pieces and eat the food bubbles the fleeing faces blow."""
from pathlib import Path

#: the game's world configuration
CONFIG = Path(__file__).resolve().parent / "world.toml"
#: one line: what the game is
SUMMARY = "Shoot the chained worms to pieces (a shot takes a side off a segment), dodge them, eat the faces' bubbles"
#: one line: the keys and mouse
CONTROLS = "Arrows/WASD move, Space/F/left click fire (at the mouse pointer), Enter restart, P pause, M mute"
