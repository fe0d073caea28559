"""`ballworld` / `python -m games.ballworld`: play Ballworld (a window, or headless with no display)."""
import sys

from games.ballworld import CONFIG
from games.ballworld.autopilot import autopilot
from popecs.loop.cli import game_main


def main(argv: list[str] | None = None) -> int:
    """Entry point of the `ballworld` console script."""
    return game_main(CONFIG, argv, autopilot=autopilot, prog="ballworld",
                     description="Ballworld, the sample game of Rudy Rucker's Pop framework, on popecs.")


if __name__ == "__main__":
    sys.exit(main())
