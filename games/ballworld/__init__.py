"""Ballworld, the sample game: a world configuration (world.toml) plus a small rules module."""
from pathlib import Path

#: the game's world configuration
CONFIG = Path(__file__).resolve().parent / "world.toml"
