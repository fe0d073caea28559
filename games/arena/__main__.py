"""`python -m games.arena`: fly the scooter around the wrapping arena."""
import sys

from games.arena import CONFIG
from popecs.loop.cli import game_main

if __name__ == "__main__":
    sys.exit(game_main(CONFIG, prog="arena", description="Arena, a wrapping top-down popecs game."))
