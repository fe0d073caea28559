"""Arena, the second sample game: a wrapping top-down arena with scooter controls."""
from pathlib import Path

#: the game's world configuration
CONFIG = Path(__file__).resolve().parent / "world.toml"
#: one line for the gallery (`popecs play --list`): what the game is
SUMMARY = "A wrapping top-down arena: fly the scooter, collect the gems, keep clear of the drifting rocks."
#: one line for the gallery: its keys
CONTROLS = "Left/Right (A/D) turn, Up (W) thrusts, Down (S) brakes; P pauses, Enter restarts."
