"""Dambuilder, Pop's demo of walls and flow: drag, copy and remove the dam's walls so the falling critters pass slowly.

A world configuration (world.toml) plus a small rules module (rules.py) and an autopilot (autopilot.py).
"""
from pathlib import Path

#: the game's world configuration
CONFIG = Path(__file__).resolve().parent / "world.toml"

#: what the game is, in one line
SUMMARY = "Pop's demo of walls and flow: build a dam that makes the falling critters pass as slowly as it can, " \
          "without stopping them"

#: its keys and mouse, in one line
CONTROLS = "left-drag a wall to move it, = copies the wall under the cursor, right-click removes it, " \
           "R / middle button / wheel turns it; arrows or WASD drive your car; P pause, Enter restart, M mute"
