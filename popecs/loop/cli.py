"""The command line every configured game gets: play in a window, or run headless.

A game's ``__main__`` is one call: ``sys.exit(game_main(CONFIG, autopilot=...))``.
With no display (or --headless) the same game runs offscreen; with no flags
and no display it plays itself (when it has an autopilot) for 600 frames and
records a GIF, saying where it went. Every output (its format, its folder)
and the --size are checked before the run starts; a bad one is one line on
stderr and exit code 2.
"""
from __future__ import annotations

import argparse
import json
import logging
import math
import os
import sys
from pathlib import Path
from typing import Any
from collections.abc import Callable

Autopilot = Callable[[Any, int], Any]

#: the most --balls a run may ask for (a million take about two minutes to spawn on a laptop core)
MAX_BALLS = 1_000_000


def parse_args(argv: list[str] | None, prog: str, config: Path, description: str) -> argparse.Namespace:
    """The command line."""
    p = argparse.ArgumentParser(prog=prog, description=description)
    p.add_argument("--headless", action="store_true", help="run offscreen (default when there is no display)")
    p.add_argument("--frames", type=int, help="stop after N frames (headless default: 600)")
    p.add_argument("--seconds", type=float, help="window: quit after this many seconds; headless (without "
                   "--frames): run this many seconds of game time")
    p.add_argument("--seed", type=int, help="random seed (default: the configuration's)")
    p.add_argument("--autopilot", action="store_true", help="let a simple bot play")
    p.add_argument("--record", metavar="OUT", help="record the run: OUT.gif, OUT.webp (animated WebP), OUT.png "
                   "(animated PNG), or OUT/ (a folder of PNG frames); the format is the extension")
    p.add_argument("--screenshot", metavar="OUT", help="save the last frame as OUT.png, OUT.jpg or OUT.webp")
    p.add_argument("--save", metavar="FILE", help="save the game at the end")
    p.add_argument("--load", metavar="FILE", help="load a saved game at the start")
    p.add_argument("--json", action="store_true", help="print a JSON summary at the end")
    p.add_argument("--record-input", metavar="FILE", help="save the session's inputs, step by step, to replay later")
    p.add_argument("--replay", metavar="FILE", help="replay recorded inputs headless (to the end of the recording)")
    p.add_argument("--balls", type=int, default=0, metavar="N",
                   help=f"add N extra balls, at most {MAX_BALLS:,} (a stress knob; games whose rules have extra_balls)")
    p.add_argument("--mute", action="store_true", help="start with the sound off (M turns it on)")
    p.add_argument("--record-audio", metavar="OUT.wav", help="write the run's mixed sound to OUT.wav, lined up "
                   "with its steps (headless too; with --record, the same game time)")
    p.add_argument("--size", default="1280x720", help="window or image size, WxH")
    p.add_argument("--profile", action="store_true", help="show per-system timings on the HUD")
    p.add_argument("--tools", action="store_true", help="Pop's cursor tools, a developer's aid: keys 1-5 choose pick, "
                   "drag, pin, zap, replicate; click a critter (recorded and replayed like other input)")
    p.add_argument("--quiet", action="store_true", help="no progress bars on stderr (they show only on a terminal, "
                   "for work that takes more than about two seconds)")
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
    if args.balls > MAX_BALLS:
        p.error(f"--balls {args.balls:,} is more than the limit of {MAX_BALLS:,}")
    if args.seconds is not None and not (math.isfinite(args.seconds) and args.seconds >= 0):
        p.error(f"--seconds must be a finite number >= 0, got {args.seconds}")
    if args.seed is not None and args.seed < 0:
        p.error(f"--seed must be >= 0, got {args.seed}")
    if args.replay and args.record_input:
        p.error("--replay and --record-input together would record the recording; use one of them")
    if args.record and args.frames == 0:
        p.error("--record needs at least one frame (--frames 0 was given)")
    return args


def _can_create_in(folder: Path) -> bool:
    """Whether a file can really be made in ``folder`` (permission bits say yes to root, /proc says no)."""
    import tempfile

    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".popecs-write-check-"):
            return True
    except OSError:
        return False


def output_problem(flag: str, path: str | None) -> str | None:
    """Why ``path`` (given to ``flag``) can't be written at the end of the run, or None when it can.

    The run must not start only to fail when it writes its output: the
    format (``--record``, ``--screenshot``: the extension) must be one that
    can be written, and the folder that will hold the file has to exist and
    be writable.
    """
    if not path:
        return None
    from popecs.audio.run import record_problem as audio_problem
    from popecs.render.capture import record_problem, screenshot_problem

    format_problem = {"--record": record_problem, "--screenshot": screenshot_problem,
                      "--record-audio": audio_problem}.get(flag)
    if format_problem is not None and format_problem(path):
        return f"{flag} {path}: {format_problem(path)}"
    folder = Path(path).resolve().parent
    if not folder.is_dir():
        return f"{flag} {path}: folder {folder} does not exist"
    if not os.access(folder, os.W_OK | os.X_OK) or not _can_create_in(folder):
        return f"{flag} {path}: folder {folder} is not writable"
    if Path(path).is_dir() and not (flag == "--record" and path.endswith(("/", os.sep))):
        return f"{flag} {path}: is a folder, expected a file name"
    if flag == "--record" and path.endswith(("/", os.sep)) and Path(path).exists() and not Path(path).is_dir():
        return f"{flag} {path}: is a file, expected a folder for the PNG frames"
    return None


def _headless_size_problem(args: argparse.Namespace) -> str | None:
    """The --size line when an offscreen run will draw (a recording, a screenshot) at a size GL can't make.

    Checked before the game is built, which can take long (``--balls``). A
    window run is checked when its window opens instead: on Mesa a process
    that made an EGL context can't then make the window's GLX one.
    """
    from popecs.render.context import display_available, max_surface_size

    if not (args.record or args.screenshot) or not (args.headless or args.replay or not display_available()):
        return None
    try:
        import moderngl

        ctx = moderngl.create_standalone_context(require=330, backend="egl")  # type: ignore[arg-type]  # moderngl-stubs: **settings: dict
    except Exception:  # no EGL: the run itself says so when it makes its surface
        return None
    try:
        (mw, mh), (w, h) = max_surface_size(ctx), args.size
    finally:
        ctx.release()
    if w > mw or h > mh:
        return f"--size {w}x{h} is too large: this OpenGL allows at most {mw}x{mh}"
    return None


def _skin_problem(cfg: Any) -> str:
    """``[prefabs.NAME.sprite.KEY] why`` for the first skin of the configuration that can't be read, or ''.

    A skin the configuration names must load; so must the skin found beside
    a model when it names none (a prefab with no skin at all is drawn
    untextured, which is fine).
    """
    import popecs.md2 as md2
    from popecs.render.skins import skin_problem

    for name, prefab in cfg.prefabs.items():
        sprite = prefab.get("sprite") or {}
        if sprite.get("kind") == "md3":  # an md3 skin is a name the loader checked (lower_NAME.skin exists)
            continue
        if sprite.get("skin"):
            problem = skin_problem(sprite["skin"])
            if problem:
                return f"[prefabs.{name}.sprite.skin] {problem}"
        elif sprite.get("model"):
            try:
                found = md2.find_skin(sprite["model"], md2.load(sprite["model"]))
            except Exception:  # a broken model is reported by the build, naming its prefab
                continue
            problem = skin_problem(found) if found is not None else None
            if problem:
                return f"[prefabs.{name}.sprite.model] the skin found beside {sprite['model']}: {problem}"
    return ""


def _model_problem(cfg: Any) -> str:
    """Which prefab's MD2 model is broken (``[prefabs.NAME.sprite.model] path: why``), found by loading each."""
    from popecs.md2 import load
    from popecs.md2.errors import MD2Error
    for name, prefab in cfg.prefabs.items():
        model = (prefab.get("sprite") or {}).get("model")
        if model:
            try:
                load(model)
            except MD2Error as exc:
                return f"[prefabs.{name}.sprite.model] {model}: {exc}"
    return ""


class _Stop(Exception):
    """A start-up problem: one line for the user, exit code 2."""


def _build(args: argparse.Namespace) -> tuple[Any, Any, Any]:
    """(config, game, replay source or None), or _Stop with the one line that says what is wrong."""
    from popecs.config.errors import ConfigError
    from popecs.config.game import ConfiguredGame
    from popecs.config.loader import check_hud_fields, load_config
    from popecs.ecs.persist import SaveFileError
    from popecs.ecs.validate import ComponentValueError
    from popecs.input import ReplayError, ReplaySource
    from popecs.md2.errors import MD2Error
    from popecs.tools import recorded_with_tools, tools_plugin

    for flag, path in (("--save", args.save), ("--record", args.record), ("--screenshot", args.screenshot),
                       ("--record-input", args.record_input), ("--record-audio", args.record_audio)):
        problem = output_problem(flag, path)
        if problem:
            raise _Stop(problem)
    problem = _headless_size_problem(args)
    if problem:
        raise _Stop(problem)
    cfg = None
    try:
        cfg = load_config(args.config)
        skin = _skin_problem(cfg)
        if skin:
            raise _Stop(f"{cfg.file}: {skin}")
        if args.balls:
            if "extra_balls" not in cfg.rules:
                raise _Stop("this game has no --balls (its rules have no extra_balls parameter)")
            cfg.rules["extra_balls"] = args.balls
        game = ConfiguredGame(cfg, seed=args.seed)
        check_hud_fields(cfg, game.status())
        if args.load:
            game.load(args.load)
        replay = None
        if args.replay:
            replay = ReplaySource.load(args.replay, game=cfg.game["name"], dt=game.dt, seed=game.world.seed)
            if replay.start_step != game.world.step_count:
                loaded = f"the loaded save is at step {game.world.step_count}" if args.load else "no save was loaded"
                raise _Stop(f"{args.replay}: recorded from step {replay.start_step}, but {loaded}; "
                            "load the same save first (--load)")
        if args.tools or (replay is not None and recorded_with_tools(replay)):  # a tools recording needs them
            tools_plugin(game)
    except (ConfigError, SaveFileError, ReplayError) as exc:
        raise _Stop(str(exc)) from None
    except MD2Error as exc:
        where = _model_problem(cfg) if cfg is not None else ""
        if cfg is not None and where:
            raise _Stop(f"{cfg.file}: {where}") from None
        raise _Stop(f"{args.config}: MD2 model: {exc}") from None
    except (ComponentValueError, OverflowError, ValueError) as exc:
        raise _Stop(f"{args.config}: cannot build the game: {exc}") from None
    return cfg, game, replay


def _play(args: argparse.Namespace, prog: str, cfg: Any, game: Any, replay: Any,
          autopilot: Autopilot | None) -> dict[str, Any]:
    """Run the game as the flags say (window or headless); returns the runner's result."""
    from popecs.input import Recorder, ScriptedInput
    from popecs.loop.runner import RunOptions, run_headless, run_window
    from popecs.render.context import GlfwWindow, RenderContextError, SurfaceSizeError, display_available

    headless = args.headless or not display_available() or replay is not None
    auto_default = headless and not any([args.headless, args.frames, args.seconds, args.record, args.screenshot,
                                         args.json, args.autopilot, args.save, args.replay, args.record_input])
    options = RunOptions(headless=headless, frames=args.frames, seconds=args.seconds, size=args.size,
                         record=args.record, screenshot=args.screenshot, profile=args.profile,
                         progress=False if args.quiet else None, mute=args.mute, record_audio=args.record_audio)
    use_bot = args.autopilot
    if auto_default:
        # nobody can play without a display: let the bot play and keep a recording
        options.record = str(Path.cwd() / f"{prog}-headless.gif")
        options.record_scale = 0.5  # a GIF to look at, not a master copy
        use_bot = autopilot is not None
        who = "playing itself" if use_bot else "running"
        print(f"{prog}: no display found; {who} headless for 600 frames ...", file=sys.stderr)
    bot = ScriptedInput.autopilot(autopilot) if use_bot and autopilot is not None else None
    surface = None
    if not headless:
        try:
            width, height = args.size
            surface = GlfwWindow(width, height, title=cfg.game["title"], vsync=True)
        except SurfaceSizeError as exc:
            raise _Stop(_size_message(exc)) from None
        except RenderContextError as exc:
            print(f"{prog}: {exc}; running headless instead", file=sys.stderr)
            headless = options.headless = True

    def recorded(source: Any) -> Any:
        if not args.record_input:
            return source
        from popecs.tools import ToolSystem, ToolsRecorder  # a tools session's recording says so

        kind = ToolsRecorder if game.get_system(ToolSystem) is not None else Recorder
        return kind(source, game=cfg.game["name"], dt=game.dt, seed=game.world.seed)

    if not headless and surface is not None:
        from popecs.input.sources import glfw_controls

        controls = glfw_controls(surface, cfg.key_bindings)
        game.input.source = recorded(bot or controls)
        try:
            return run_window(game, surface, options, controls)
        finally:
            surface.release()
    if options.frames is None and args.seconds is not None:
        options.frames = round(args.seconds * options.fps)  # seconds of game time
    if replay is not None:
        game.input.source = replay
        if options.frames is None:  # to the end of the recording
            options.frames = -(-replay.steps // max(1, round(1.0 / (options.fps * game.dt))))
    else:
        game.input.source = recorded(bot)
    try:
        return run_headless(game, options)
    except SurfaceSizeError as exc:
        raise _Stop(_size_message(exc)) from None
    except RenderContextError as exc:
        raise _Stop(str(exc)) from None


def _size_message(exc: Any) -> str:
    """The one line for a --size beyond what GL allows."""
    (w, h), (mw, mh) = exc.size, exc.largest
    return f"--size {w}x{h} is too large: this OpenGL allows at most {mw}x{mh}"


def game_main(config: str | Path, argv: list[str] | None = None, *, autopilot: Autopilot | None = None,
              prog: str | None = None, description: str = "") -> int:
    """Run the game configured by ``config`` from the command line; returns the exit code."""
    config = Path(config)
    prog = prog or config.parent.name
    args = parse_args(argv, prog, config, description or f"{prog}, a popecs game.")
    from popecs.loop.progress import set_quiet

    set_quiet(args.quiet)
    logging.basicConfig(level=logging.WARNING, format=f"{prog}: %(message)s")  # e.g. a missing skin's warning
    try:
        if args.autopilot and autopilot is None:
            raise _Stop("this game has no autopilot")
        cfg, game, replay = _build(args)
        result = _play(args, prog, cfg, game, replay, autopilot)
    except _Stop as stop:
        print(f"{prog}: {stop}", file=sys.stderr)
        return 2
    except (OSError, ValueError) as exc:  # writing a recording or screenshot failed at the end of the run
        print(f"{prog}: the run finished but its output could not be written: {exc}", file=sys.stderr)
        return 1
    try:
        if args.save:
            game.save(args.save)
            result["saved"] = args.save
        if args.record_input:
            result["input_recording"] = str(game.input.source.save(args.record_input))
    except OSError as exc:
        print(f"{prog}: the run finished but {exc.filename or 'its output'} could not be written: "
              f"{exc.strerror or exc}", file=sys.stderr)
        return 1
    summary = {**result, **game.summary(digest=args.json)}
    try:
        _report(prog, summary, cfg.hud["fields"], as_json=args.json)
    except BrokenPipeError:  # `... --json | head`: the reader left early, which is fine
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    return 0


def _report(prog: str, summary: dict[str, Any], fields: list[str], *, as_json: bool) -> None:
    """Print the run's summary: JSON, or a line of the HUD's figures plus where files went."""
    if as_json:
        print(json.dumps(summary, indent=2, sort_keys=True))
        return
    shown = [f"{k} {summary[k]}" for k in ("score", "health", *fields) if k in summary]
    print(f"{prog}: {', '.join(dict.fromkeys(shown))} after {summary['frames']} frames")
    if "recording" in summary:
        print(f"{prog}: recording written to {summary['recording']}")
    if summary.get("recording_dropped"):
        print(f"{prog}: the recording kept its first frames; {summary['recording_dropped']} later ones were dropped "
              "(recordings hold at most 1800 frames)")
    if "screenshot" in summary:
        print(f"{prog}: screenshot written to {summary['screenshot']}")
