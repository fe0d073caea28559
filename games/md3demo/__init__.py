"""md3demo: a Quake III MD3 player walks, jumps and shoots at pacing MD3 targets (the MD3 drawing demo).

The player files stay outside the repository: the configuration names them on the MD3 search path
(``$POPECS_MD3_PATH``, default ``../shared/md3`` beside the checkout); without them the game stops at
start with a message saying where it looked and how to set the path.
"""
from pathlib import Path

#: the game's world configuration
CONFIG = Path(__file__).resolve().parent / "world.toml"
#: one line for the gallery (`popecs play --list`): what the game is
SUMMARY = "A Quake III MD3 player with a BFG in hand walks, jumps and shoots at MD3 targets pacing the ground."
#: one line for the gallery: its keys
CONTROLS = "Left/Right (A/D) walk, Up/Space jumps, Left Ctrl/F/X fires; P pauses, Enter restarts."
