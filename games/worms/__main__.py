"""`python -m games.worms`: play Worms (a window, or headless with no display)."""
import sys

from games.worms import CONFIG
from games.worms.autopilot import autopilot
from popecs.loop.cli import game_main


def main(argv: list[str] | None = None) -> int:
    """Run Worms with the common command line."""
    return game_main(CONFIG, argv, autopilot=autopilot, prog="worms",
                     description="Worms, after Rudy Rucker's Pop game: shoot the worms, eat the bubbles.")


if __name__ == "__main__":
    sys.exit(main())
