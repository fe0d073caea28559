"""`python -m games.toolkit`: the toolkit demo (a window, or headless with no display)."""
import sys

from games.toolkit import CONFIG
from games.toolkit.autopilot import autopilot
from popecs.loop.cli import game_main


def main(argv: list[str] | None = None) -> int:
    """Entry point of the toolkit demo."""
    return game_main(CONFIG, argv, autopilot=autopilot, prog="toolkit",
                     description="The toolkit demo: every piece of Pop's toolkit in one popecs world.")


if __name__ == "__main__":
    sys.exit(main())
