"""`python -m games.arena`: fly the scooter around the wrapping arena."""
import sys

from games.arena import CONFIG
from popecs.loop.cli import game_main


def main(argv: list[str] | None = None) -> int:
    """Play Arena from the command line (``popecs play arena`` calls this too); returns the exit code."""
    return game_main(CONFIG, argv, prog="arena", description="Arena, a wrapping top-down popecs game.")


if __name__ == "__main__":
    sys.exit(main())
