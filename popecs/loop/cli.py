"""The command line every configured game gets: play in a window, or run headless.

A game's ``__main__`` is one call: ``sys.exit(game_main(CONFIG, autopilot=...))``.
With no display (or --headless) the same game runs offscreen; with no flags
and no display it plays itself (when it has an autopilot) for 600 frames and
records a GIF, saying where it went.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any, Callable

Autopilot = Callable[[Any, int], Any]


def parse_args(argv: list[str] | None, prog: str, config: Path, description: str) -> argparse.Namespace:
    """The command line."""
    p = argparse.ArgumentParser(prog=prog, description=description)
    p.add_argument("--headless", action="store_true", help="run offscreen (default when there is no display)")
    p.add_argument("--frames", type=int, help="stop after N frames (headless default: 600)")
    p.add_argument("--seconds", type=float, help="window: quit after this many seconds")
    p.add_argument("--seed", type=int, help="random seed (default: the configuration's)")
    p.add_argument("--autopilot", action="store_true", help="let a simple bot play")
    p.add_argument("--record", metavar="OUT.gif", help="record the run to an animated GIF")
    p.add_argument("--screenshot", metavar="OUT.png", help="save the last frame as a PNG")
    p.add_argument("--save", metavar="FILE", help="save the game at the end")
    p.add_argument("--load", metavar="FILE", help="load a saved game at the start")
    p.add_argument("--json", action="store_true", help="print a JSON summary at the end")
    p.add_argument("--record-input", metavar="FILE", help="save the session's inputs, step by step, to replay later")
    p.add_argument("--replay", metavar="FILE", help="replay recorded inputs headless (to the end of the recording)")
    p.add_argument("--balls", type=int, default=0, metavar="N", help="add N extra balls (a stress knob)")
    p.add_argument("--size", default="1280x720", help="window or image size, WxH")
    p.add_argument("--profile", action="store_true", help="show per-system timings on the HUD")
    p.add_argument("--config", default=str(config), help=f"world configuration (default: {config.name} of {prog})")
    args = p.parse_args(argv)
    try:
        w, h = (int(v) for v in args.size.lower().split("x"))
        if w <= 0 or h <= 0:
            raise ValueError
        args.size = (w, h)
    except ValueError:
        p.error(f"--size must look like 1280x720, got {args.size!r}")
    if args.frames is not None and args.frames < 0:
        p.error("--frames must be >= 0")
    if args.balls < 0:
        p.error("--balls must be >= 0")
    return args


def game_main(config: str | Path, argv: list[str] | None = None, *, autopilot: Autopilot | None = None,
              prog: str | None = None, description: str = "") -> int:
    """Run the game configured by ``config`` from the command line; returns the exit code."""
    config = Path(config)
    prog = prog or config.parent.name
    args = parse_args(argv, prog, config, description or f"{prog}, a popecs game.")
    from popecs.config.errors import ConfigError
    from popecs.config.game import ConfiguredGame
    from popecs.config.loader import load_config
    from popecs.ecs.persist import SaveFileError
    from popecs.input import Recorder, ReplayError, ReplaySource, ScriptedInput
    from popecs.loop.runner import RunOptions, run_headless, run_window
    from popecs.render.context import RenderContextError, display_available

    try:
        cfg = load_config(args.config)
        if args.balls:
            cfg.rules["extra_balls"] = args.balls
        game = ConfiguredGame(cfg, seed=args.seed)
        if args.load:
            game.load(args.load)
        replay = None
        if args.replay:
            replay = ReplaySource.load(args.replay, game=cfg.game["name"], dt=game.dt, seed=game.world.seed)
    except (ConfigError, SaveFileError, ReplayError) as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    headless = args.headless or not display_available() or replay is not None
    if args.autopilot and autopilot is None:
        print(f"{prog}: this game has no autopilot", file=sys.stderr)
        return 2
    auto_default = headless and not any([args.headless, args.frames, args.record, args.screenshot, args.json,
                                         args.autopilot, args.save, args.replay, args.record_input])
    options = RunOptions(headless=headless, frames=args.frames, seconds=args.seconds, size=args.size, record=args.record,
                         screenshot=args.screenshot, profile=args.profile)
    if auto_default:
        # nobody can play without a display: let the bot play and keep a recording
        options.record = str(Path.cwd() / f"{prog}-headless.gif")
        args.autopilot = autopilot is not None
        who = "playing itself" if args.autopilot else "running"
        print(f"{prog}: no display found; {who} headless for 600 frames ...", file=sys.stderr)
    bot = ScriptedInput.autopilot(autopilot) if args.autopilot else None
    surface = None
    if not headless:
        try:
            from popecs.render.context import GlfwWindow
            surface = GlfwWindow(*args.size, title=cfg.game["title"], vsync=True)
        except RenderContextError as exc:
            print(f"{prog}: {exc}; running headless instead", file=sys.stderr)
            options.headless = headless = True
    def recorded(source):
        if not args.record_input:
            return source
        return Recorder(source, game=cfg.game["name"], dt=game.dt, seed=game.world.seed)

    if headless:
        if replay is not None:
            game.input.source = replay
            if options.frames is None:  # to the end of the recording
                options.frames = -(-replay.steps // max(1, round(1.0 / (options.fps * game.dt))))
        else:
            game.input.source = recorded(bot)
        try:
            result = run_headless(game, options)
        except RenderContextError as exc:
            print(f"{prog}: {exc}", file=sys.stderr)
            return 2
    else:
        from popecs.input import Bindings
        from popecs.input.sources import glfw_controls

        controls = glfw_controls(surface, Bindings.from_config(cfg.bindings, cfg.file))
        game.input.source = recorded(bot or controls)
        try:
            result = run_window(game, surface, options, controls)
        finally:
            surface.release()
    if args.save:
        game.save(args.save)
        result["saved"] = args.save
    if args.record_input:
        result["input_recording"] = str(game.input.source.save(args.record_input))
    summary = {**result, **game.summary()}
    if args.json:
        print(json.dumps(summary, indent=2, sort_keys=True))
    else:
        shown = [f"{k} {summary[k]}" for k in ("score", "health", *cfg.hud["fields"]) if k in summary]
        print(f"{prog}: {', '.join(dict.fromkeys(shown))} after {summary['frames']} frames")
        if "recording" in summary:
            print(f"{prog}: recording written to {summary['recording']}")
        if "screenshot" in summary:
            print(f"{prog}: screenshot written to {summary['screenshot']}")
    return 0
