"""The `popecs` command line: tools for game makers (a new game, the game gallery, MD2 inspection, viewing, rendering).

Each concern registers its own sub-commands; this module only wires them:
``popecs new`` comes from :mod:`popecs.config.scaffold`, ``popecs play`` (the game
gallery) from :mod:`popecs.gallery`, ``popecs md2 info``
from :mod:`popecs.md2.cli`, ``popecs md2 view`` and ``popecs md2 render``
from :mod:`popecs.render.md2_viewer`, ``popecs md3 ...`` from :mod:`popecs.md3.cli`, ``popecs sweep``
(balance sweeps) from :mod:`popecs.sweep.cli`.
"""
from __future__ import annotations

import argparse
import os
import sys


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser, with every concern's sub-commands registered."""
    parser = argparse.ArgumentParser(prog="popecs", description="popecs tools")
    groups = parser.add_subparsers(dest="group", required=True)
    from popecs.config import scaffold

    scaffold.register(groups)
    from popecs import gallery

    gallery.register(groups)
    from popecs.sweep import cli as sweep_cli

    sweep_cli.register(groups)
    md2 = groups.add_parser("md2", help="inspect, view and render Quake II MD2 models")
    md2_commands = md2.add_subparsers(dest="command", required=True)
    from popecs.md2 import cli as md2_cli

    md2_cli.register(md2_commands)
    try:
        from popecs.render import md2_viewer
    except ImportError:  # the renderer is optional for `info`
        pass
    else:
        md2_viewer.register(md2_commands)
    from popecs.md3 import cli as md3_cli

    md3_cli.register_group(groups)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the `popecs` console script; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except BrokenPipeError:  # `popecs md2 info x.md2 | head`: the reader left, which is fine
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
