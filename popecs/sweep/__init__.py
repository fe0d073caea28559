"""Balance sweeps: run a game headless over many seeds and settings, locally or on Ray; a table and a plot.

``popecs sweep GAME --seeds N --set rules.KEY=V1,V2 --out results.csv
--plot results.png`` (:mod:`popecs.sweep.cli`) runs every (setting, seed)
and writes one row per run: the setting, the seed and the run's
``--json`` summary with its state digest (no timings), sorted by
(setting, seed), so a sweep on a process pool, on one core or on a Ray
cluster gives the same table. The unit of work is :func:`run_group` (one
setting, a group of seeds); :func:`run_sweep` cuts a sweep into groups
and runs them. See docs/sweep.md.

The names below load on first use, so ``popecs`` (which registers
``popecs sweep``) starts without importing the engine.
"""
from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from popecs.sweep.engine import Group, default_workers, make_groups, run_sweep
    from popecs.sweep.errors import SweepError
    from popecs.sweep.games import GameRef
    from popecs.sweep.names import LOCAL_RAY, SEED
    from popecs.sweep.policies import RandomPolicy, policy_maker
    from popecs.sweep.runs import SweepGame, run_group, run_one, setting_config
    from popecs.sweep.settings import check_settings, label, parse_set, settings_product
    from popecs.sweep.table import columns, read_csv, write_csv

#: each public name and the module that defines it
_WHERE = {
    "run_sweep": "engine", "make_groups": "engine", "Group": "engine", "default_workers": "engine",
    "run_group": "runs", "run_one": "runs", "setting_config": "runs", "SweepGame": "runs",
    "GameRef": "games", "SweepError": "errors", "LOCAL_RAY": "names", "SEED": "names",
    "settings_product": "settings", "parse_set": "settings", "check_settings": "settings", "label": "settings",
    "policy_maker": "policies", "RandomPolicy": "policies",
    "write_csv": "table", "read_csv": "table", "columns": "table",
}

__all__ = [
    "run_sweep", "run_group", "run_one", "GameRef", "SweepError", "settings_product", "parse_set",
    "check_settings", "label", "setting_config", "policy_maker", "RandomPolicy", "SweepGame",
    "write_csv", "read_csv", "columns", "make_groups", "Group", "default_workers", "LOCAL_RAY", "SEED",
]


def __getattr__(name: str) -> Any:
    """Load a public name's module on first use."""
    if name not in _WHERE:
        raise AttributeError(f"module 'popecs.sweep' has no attribute {name!r}")
    return getattr(importlib.import_module(f"popecs.sweep.{_WHERE[name]}"), name)
