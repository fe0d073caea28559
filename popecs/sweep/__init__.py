"""Balance sweeps: run a game headless over many seeds and settings, locally or on Ray; a table and a plot.

``popecs sweep GAME --seeds N --set rules.KEY=V1,V2 --out results.csv
--plot results.png`` (:mod:`popecs.sweep.cli`) runs every (setting, seed)
and writes one row per run: the setting, the seed and the run's
``--json`` summary with its state digest (no timings), sorted by
(setting, seed), so a sweep on a process pool, on one core or on a Ray
cluster gives the same table. The unit of work is :func:`run_group` (one
setting, a group of seeds); :func:`run_sweep` cuts a sweep into groups
and runs them. See docs/sweep.md.
"""
from popecs.sweep.engine import LOCAL_RAY, Group, default_workers, make_groups, run_sweep
from popecs.sweep.errors import SweepError
from popecs.sweep.games import GameRef
from popecs.sweep.policies import RandomPolicy, policy_maker
from popecs.sweep.runs import SEED, SweepGame, run_group, run_one, setting_config
from popecs.sweep.settings import check_settings, label, parse_set, settings_product
from popecs.sweep.table import columns, read_csv, write_csv

__all__ = [
    "run_sweep", "run_group", "run_one", "GameRef", "SweepError", "settings_product", "parse_set",
    "check_settings", "label", "setting_config", "policy_maker", "RandomPolicy", "SweepGame",
    "write_csv", "read_csv", "columns", "make_groups", "Group", "default_workers", "LOCAL_RAY", "SEED",
]
