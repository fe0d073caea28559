"""`python -m games.md3demo`: walk, jump and shoot as a Quake III MD3 player."""
import sys

from games.md3demo import CONFIG
from games.md3demo.autopilot import autopilot
from popecs.loop.cli import game_main


def main(argv: list[str] | None = None) -> int:
    """Play md3demo from the command line (``popecs play md3demo`` calls this too); returns the exit code."""
    return game_main(CONFIG, argv, autopilot=autopilot, prog="md3demo",
                     description="md3demo, a popecs side view with an MD3 player (model files from "
                                 "$POPECS_MD3_PATH, default ../shared/md3).")


if __name__ == "__main__":
    sys.exit(main())
