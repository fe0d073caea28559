"""Arena, the second sample game: a wrapping top-down arena with scooter controls."""
from pathlib import Path

#: the game's world configuration
CONFIG = Path(__file__).resolve().parent / "world.toml"
