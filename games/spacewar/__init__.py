"""Spacewar, Pop's Asteroids-like game: a world configuration (world.toml, or sun.toml) plus a small rules module.

``python -m games.spacewar`` plays it; ``python -m games.spacewar --sun`` plays the sun variant
(Pop's cGameSpacewarSun: a sun in the middle pulls everything, and the game runs slower).
"""
from pathlib import Path

#: the game's world configuration
CONFIG = Path(__file__).resolve().parent / "world.toml"
#: the sun variant's world configuration (``--sun``)
SUN_CONFIG = Path(__file__).resolve().parent / "sun.toml"
#: what the game is, in one line
SUMMARY = "Pop's Asteroids: shoot splitting asteroids and UFOs in a wrapping world, wave after wave (--sun: with a sun)"
#: its keys and mouse, in one line
CONTROLS = "Left/Right turn, Up thrust, Down reverse, Space or left click fire (a click aims), Enter restart"
