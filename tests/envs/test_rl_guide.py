"""docs/rl.md runs as written: make and check the env, train PPO for two iterations, evaluate, record, replay.

Python blocks run in order in one namespace, in a fresh folder; the
``[env]`` toml block is added to Ballworld's configuration and must shape
the env as it says; bash blocks run with this interpreter and checkout.
"""
from __future__ import annotations

import contextlib
import io
import os
import re
import subprocess
import sys
import tomllib
import types
from pathlib import Path

import popecs.envs as envs
from games.ballworld import CONFIG

REPO = Path(__file__).resolve().parents[2]
PAGE = REPO / "docs" / "rl.md"
FENCE = re.compile(r"^```(?P<lang>\w+)\n(?P<body>.*?)^```", re.S | re.M)


def test_the_rl_guide_runs_as_written(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "content").symlink_to(REPO / "content")
    module = types.ModuleType("rl_guide")
    monkeypatch.setitem(sys.modules, module.__name__, module)
    ns = module.__dict__
    blocks = [(m["lang"], m["body"], PAGE.read_text().count("\n", 0, m.start()) + 1)
              for m in FENCE.finditer(PAGE.read_text())]
    assert [lang for lang, _, _ in blocks].count("python") >= 5
    outputs = []
    for lang, body, line in blocks:
        where = f"docs/rl.md:{line}"
        if lang == "python":
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                exec(compile(body, where, "exec"), ns)
            outputs.append(out.getvalue())
        elif lang == "toml":
            table = tomllib.loads(body)["env"]
            folder = tmp_path / "games" / "ballworld"
            folder.mkdir(parents=True, exist_ok=True)
            path = folder / "world.toml"
            path.write_text(CONFIG.read_text() + "\n" + body)
            s = envs.make(path).settings
            assert s.nearest == table["nearest"] and s.kinds == tuple(table["kinds"]), where
            assert s.frame_skip == table["frame_skip"] and dict(zip(s.reward_fields, s.reward_weights,
                                                                     strict=True)) == table["reward"], where
        elif lang == "bash":
            env = dict(os.environ, PYTHONPATH=str(REPO), PATH=f"{Path(sys.executable).parent}{os.pathsep}"
                       f"{os.environ['PATH']}")
            proc = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", body.replace("python ", f"{sys.executable} ")],
                                  cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
            assert proc.returncode == 0, f"{where}: {proc.stderr[-2000:]}"
            outputs.append(proc.stdout)
    # what the page's code made: a model trained for its STEPS, three evaluations, a replay that agrees
    assert ns["model"].num_timesteps >= ns["STEPS"]
    assert (tmp_path / "ppo_ballworld.zip").is_file()
    assert set(ns["results"]) == {"PPO", "PPO, greedy", "random", "autopilot"}
    for result in ns["results"].values():
        assert result.episodes == ns["EPISODES"] and 0 < result.mean_frames <= ns["FRAMES"]
    assert "Discrete(8)" in outputs[0] and "('left', 'right', 'hop')" in outputs[0]
    digest = ns["env"].state_digest()
    assert digest in outputs[-2] and f'"state_digest": "{digest}"' in outputs[-1]
