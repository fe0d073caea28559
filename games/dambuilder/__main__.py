"""`python -m games.dambuilder`: play Dambuilder (a window, or headless with no display)."""
import sys

from games.dambuilder import CONFIG
from games.dambuilder.autopilot import autopilot
from popecs.loop.cli import game_main


def main(argv: list[str] | None = None) -> int:
    """Run Dambuilder from the command line; returns the exit code."""
    return game_main(CONFIG, argv, autopilot=autopilot, prog="dambuilder",
                     description="Dambuilder, Pop's demo of walls and flow, on popecs.")


if __name__ == "__main__":
    sys.exit(main())
