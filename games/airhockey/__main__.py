"""`python -m games.airhockey`: play Airhockey (a window, or headless with no display)."""
import sys

from games.airhockey import CONFIG
from games.airhockey.autopilot import autopilot
from popecs.loop.cli import game_main


def main(argv: list[str] | None = None) -> int:
    """Entry point: Airhockey on the common command line."""
    return game_main(CONFIG, argv, autopilot=autopilot, prog="airhockey",
                     description="Airhockey, Pop's air hockey game (your striker follows the mouse), on popecs.")


if __name__ == "__main__":
    sys.exit(main())
