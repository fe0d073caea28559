"""Ballworld, the sample game: a world configuration (world.toml) plus a small rules module."""
from pathlib import Path

#: the game's world configuration
CONFIG = Path(__file__).resolve().parent / "world.toml"
#: one line for the gallery (`popecs play --list`): what the game is
SUMMARY = "Pop's sample side-scroller: hop onto the rolling balls for points, dodge the rest, reach the hoop."
#: one line for the gallery: its keys
CONTROLS = "Left/Right (A/D) walk, Up (W, Space) hops, again in mid-air to hop higher; P pauses, Enter restarts."
