"""`python -m games.arena`: fly the scooter around the wrapping arena."""
import sys

from games.arena import CONFIG
from games.arena.autopilot import autopilot
from popecs.loop.cli import game_main


def main(argv: list[str] | None = None) -> int:
    """Play Arena from the command line (``popecs play arena`` calls this too); returns the exit code."""
    return game_main(CONFIG, argv, autopilot=autopilot, prog="arena",
                     description="Arena, a wrapping top-down popecs game.")


if __name__ == "__main__":
    sys.exit(main())
