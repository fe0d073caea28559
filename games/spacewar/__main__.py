"""`python -m games.spacewar`: play Spacewar (a window, or headless without a display); ``--sun``: the sun variant."""
import sys

from games.spacewar import CONFIG, SUN_CONFIG
from games.spacewar.autopilot import autopilot
from popecs.loop.cli import game_main

SUN_FLAG = "--sun"


def main(argv: list[str] | None = None) -> int:
    """Entry point: the common popecs command line, plus ``--sun`` for Pop's SpacewarSun variant."""
    args = list(sys.argv[1:] if argv is None else argv)
    sun = SUN_FLAG in args
    if sun:
        args = [a for a in args if a != SUN_FLAG]
    return game_main(SUN_CONFIG if sun else CONFIG, args, autopilot=autopilot, prog="spacewar",
                     description="Spacewar, Pop's Asteroids-like game, on popecs "
                                 f"({SUN_FLAG}: the sun variant, Pop's SpacewarSun).")


if __name__ == "__main__":
    sys.exit(main())
