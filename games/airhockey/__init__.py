"""Airhockey, Pop's air hockey game: your mouse-driven striker against a robot striker, first to 7."""
from pathlib import Path

#: the game's world configuration
CONFIG = Path(__file__).resolve().parent / "world.toml"
#: what the game is, in one line (for `popecs play --list`)
SUMMARY = "Air hockey against a robot: strike the puck into its goal with your mouse, first to 7 wins."
#: the keys and mouse, in one line
CONTROLS = "Mouse: move your striker (a fast move hits hard); P pause, Enter restart after game over."
