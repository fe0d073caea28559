"""PickNPop, Pop's packing game: pop the peanuts with the pin, drag the jewels into the target box with the hand."""
from pathlib import Path

#: the game's world configuration
CONFIG = Path(__file__).resolve().parent / "world.toml"
#: one line: what the game is
SUMMARY = "Pop the packing peanuts, box the jewels: a 45 s round scored out of 1000"
#: one line: the keys and mouse
CONTROLS = "mouse: click to pop (pin) or drag (hand); 3 pin, 4 hand, wheel or toolbar to switch; Z = left button"
