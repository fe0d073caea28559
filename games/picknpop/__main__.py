"""`python -m games.picknpop`: play PickNPop (a window, or headless with no display)."""
import sys

from games.picknpop import CONFIG
from games.picknpop.autopilot import autopilot
from popecs.loop.cli import game_main


def main(argv: list[str] | None = None) -> int:
    """Entry point: PickNPop on the common game command line."""
    return game_main(CONFIG, argv, autopilot=autopilot, prog="picknpop",
                     description="PickNPop, Pop's packing game, on popecs: pop peanuts, box jewels.")


if __name__ == "__main__":
    sys.exit(main())
