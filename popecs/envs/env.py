"""PopEnv: one configured popecs game as a Gymnasium environment.

Each env step presses the chosen actions for ``frame_skip`` simulation
steps through the game's own input path: the env is the game's input source
(the InputSystem samples it once per step, as it samples a keyboard), so an
env action is exactly those keys held on those steps, and a recording of
the env's input (``record=True``, :attr:`PopEnv.recorder`) replays to the
same state digest. ``reset(seed=s)`` builds the game afresh with world seed
``s``: the same seed and actions give the same run, step for step.
The observation, reward and episode end are the bulk functions of
:mod:`popecs.envs.spec`, called with K = 1.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from popecs.config.errors import ConfigError
from popecs.config.game import ConfiguredGame
from popecs.config.loader import GameConfig, load_config
from popecs.envs import spec as S
from popecs.input.state import InputSample


class ActionSource:
    """The input source an env drives: it reports the env's current sample at every step it is asked."""

    def __init__(self) -> None:
        self.current = InputSample()

    def sample(self, world: Any) -> InputSample:
        """The actions the env holds now."""
        return self.current

    peek = sample


def resolve_config(game: str | Path | GameConfig) -> GameConfig:
    """A game's configuration from a gallery name (``"ballworld"``), a world.toml path or a loaded GameConfig."""
    if isinstance(game, GameConfig):
        return game
    text = str(game)
    if isinstance(game, Path) or text.endswith(".toml") or "/" in text or "\\" in text:
        return load_config(game)
    from popecs.gallery import UnknownGame, discover

    games = {g.name: g for g in discover()}
    info = games.get(text) or games.get(text.lower())
    if info is None:
        raise UnknownGame(text, games)
    if info.config is None:
        raise ConfigError(text, "", f"game {text!r} has no world configuration: {'; '.join(info.problems)}")
    return load_config(info.config)


class PopEnv(gym.Env[np.ndarray, Any]):
    """A popecs game as a Gymnasium environment (see the module docstring).

    ``game``: a gallery name, a world.toml path or a GameConfig;
    ``render_mode``: None or ``"rgb_array"`` (frames from the headless
    renderer, ``[env].render_size``); ``record``: keep the input for
    :attr:`recorder`; ``options``: keys of the ``[env]`` table to override
    (``frame_skip=2``, ``nearest=4``, ``observation="pixels"`` ...).
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 30}  # noqa: RUF012 - gymnasium's name

    def __init__(self, game: str | Path | GameConfig = "ballworld", *, render_mode: str | None = None,
                 record: bool = False, **options: Any) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.config = resolve_config(game)
        self.settings = S.EnvSettings.from_config(self.config, options)
        self.render_mode = render_mode
        self.record = bool(record)
        self.source = ActionSource()
        self.recorder: Any = None
        self.game: ConfiguredGame = self._build(int(self.config.game["seed"]))
        self._surfaces: dict[str, Any] = {}      # "render" / "pixels": headless surfaces, kept across resets
        self._renderers: dict[str, Any] = {}     # their WorldRenderers, made afresh for each game
        s = self.settings
        self._samples = [InputSample.of(np.array(s.actions)[mask].tolist()) for mask in
                         S.action_masks(s, np.arange(s.action_count))] if s.action_space == "discrete" else []
        if s.action_space == "discrete":
            self.action_space: spaces.Space[Any] = spaces.Discrete(s.action_count)
        else:
            self.action_space = spaces.MultiBinary(len(s.actions))
        if s.observation == "pixels":
            w, h = s.pixels
            self.observation_space: spaces.Space[np.ndarray] = spaces.Box(0, 255, (h, w, 3), np.uint8)
        else:
            self.observation_space = spaces.Box(-s.clip, s.clip, (s.size_of_observation,), np.float32)
        self.metadata = {**self.metadata, "render_fps": 1.0 / (s.frame_skip * self.game.dt)}
        status = self.game.status()
        for name in s.reward_fields:
            value = status.get(name, "(no such field)")
            if value is not None and (not isinstance(value, int | float) or isinstance(value, bool)):
                numbers = sorted(k for k, v in status.items() if isinstance(v, int | float) and not isinstance(v, bool))
                raise ConfigError(self.config.file, f"env.reward.{name}", f"is not a number of this game's status "
                                  f"(got {value!r}); its numbers: {', '.join(numbers)} (a field that is None here, "
                                  "such as health in a game without it, counts as 0)")
        self.frames = 0
        self._tracked = S.tracked_of(self.game, s)

    # -- the game ---------------------------------------------------------------
    def _build(self, seed: int) -> ConfiguredGame:
        """A fresh game of world seed ``seed`` whose input is this env's (recorded when ``record``)."""
        game = ConfiguredGame(self.config, seed=seed)
        source: Any = self.source
        if self.record:
            from popecs.input.recording import Recorder
            source = self.recorder = Recorder(self.source, game=self.config.game["name"], dt=game.dt,
                                              seed=game.world.seed)
        game.input.source = source
        return game

    def _new_game(self, seed: int) -> None:
        """Replace the game by a fresh one (its renderers too; the GL surfaces stay)."""
        old = self.game
        self.game = self._build(seed)
        old.world.close()
        self._release_renderers()

    def _release_renderers(self) -> None:
        """Free the renderers' GPU resources, each with its own GL context current."""
        for name in list(self._renderers):
            with self._surfaces[name].ctx:
                self._renderers.pop(name).release()

    @property
    def seed_of_run(self) -> int:
        """The world seed of the current episode (the seed to rebuild it with)."""
        return int(self.game.world.seed)

    def state_digest(self) -> str:
        """The state digest of the current game (as the ``--json`` summary reports it)."""
        from popecs.ecs.persist import state_digest
        return state_digest(self.game.world)

    def action_for(self, pressed: Any) -> Any:
        """The env action pressing exactly ``pressed`` (action names; others are dropped): for scripted policies."""
        return S.action_of(self.settings, pressed)

    # -- gymnasium ----------------------------------------------------------------
    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """A fresh game: world seed ``seed``, or one drawn from the env's generator (seeded by the first seed)."""
        super().reset(seed=seed)
        world_seed = int(seed) if seed is not None else int(self.np_random.integers(0, 2**31 - 1))
        self._new_game(world_seed)
        self.source.current = InputSample()
        self.frames = 0
        self._tracked = S.tracked_of(self.game, self.settings)
        return self._observe(), self._info()

    def step(self, action: Any) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        """Hold ``action``'s keys for ``frame_skip`` steps (fewer when the game ends); observe and reward."""
        s, game = self.settings, self.game
        if s.action_space == "discrete":
            self.source.current = self._samples[int(action)]
        else:
            mask = S.action_masks(s, np.asarray(action))[0]
            self.source.current = InputSample.of(np.array(s.actions)[mask].tolist())
        for _ in range(s.frame_skip):  # bounded by frame_skip
            game.step()
            if game.game_over:
                break
        self.frames += 1
        tracked = S.tracked_of(game, s)
        over = np.array([game.game_over])
        r = float(S.reward(s, self._tracked, tracked, over)[0])
        self._tracked = tracked
        terminated, truncated = S.episode_end(s, over, np.array([self.frames]))
        return self._observe(), r, bool(terminated[0]), bool(truncated[0]), self._info()

    def _info(self) -> dict[str, Any]:
        names = self.settings.reward_fields
        return {"frames": self.frames, "steps": self.game.world.step_count,
                **{n: float(v) for n, v in zip(names, self._tracked[0], strict=True)}}

    def _observe(self) -> np.ndarray:
        if self.settings.observation == "pixels":
            return np.ascontiguousarray(self._draw("pixels", self.settings.pixels)[..., :3])
        g = self.game
        vector: np.ndarray = S.observe(self.settings, S.bodies_of(g), S.player_rows_of(g), S.health_of(g))[0]
        return vector

    def render(self) -> np.ndarray | None:
        """``render_mode="rgb_array"``: the game now as an (h, w, 3) uint8 picture; None otherwise."""
        if self.render_mode != "rgb_array":
            return None
        return np.ascontiguousarray(self._draw("render", self.settings.render_size)[..., :3])

    def _draw(self, which: str, size: tuple[int, int]) -> np.ndarray:
        """Draw the game into the headless surface ``which`` (made on first use) and read its pixels back."""
        from popecs.loop.runner import follow, hud_update, make_renderer

        surface = self._surfaces.get(which)
        if surface is None:
            from popecs.render.context import create_headless
            surface = self._surfaces[which] = create_headless(*size)
        with surface.ctx:  # current again, whatever other GL context was made or released since (another env's)
            renderer = self._renderers.get(which)
            if renderer is None:
                renderer = self._renderers[which] = make_renderer(self.game, surface)
            follow(self.game, renderer)
            if which == "render":  # the HUD's status line and messages, as a person sees it (no FPS: no clock)
                hud_update(self.game, renderer, None, False)
                renderer.hud.remove("fps")
            renderer.draw(1.0)  # the agent's picture ("pixels") is the world only: no HUD text
            pixels: np.ndarray = surface.read_pixels()
        return pixels

    def close(self) -> None:
        """Free the renderers, their GL surfaces and the game's world."""
        self._release_renderers()
        for surface in self._surfaces.values():
            surface.release()
        self._surfaces.clear()
        self.game.world.close()
        super().close()
