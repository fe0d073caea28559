"""Running a sweep's groups: in this process, on a local process pool, or as Ray tasks.

The work is cut into groups (one setting, a run of consecutive seeds),
each a call of :func:`popecs.sweep.runs.run_group`; wherever the groups
run, the rows come back sorted by (setting, seed), so the same sweep gives
the same table locally, on a pool and on Ray. A progress bar counts runs.
"""
from __future__ import annotations

import math
import multiprocessing
import os
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from typing import Any
from collections.abc import Callable, Mapping, Sequence

from popecs.sweep.games import GameRef
from popecs.sweep.names import LOCAL_RAY, SEED
from popecs.sweep.runs import run_group
#: groups per worker when the group size is left to the sweep (enough for the bar to move, few enough to be cheap)
GROUPS_PER_WORKER = 4


@dataclass(frozen=True)
class Group:
    """One task: the setting (its index in the sweep's order, its values) and the seeds to run."""

    index: int
    settings: Mapping[str, Any]
    seeds: tuple[int, ...]


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def make_groups(settings: Sequence[Mapping[str, Any]], seeds: Sequence[int], group_size: int) -> list[Group]:
    """Every (setting, seed) cut into groups of at most ``group_size`` seeds of one setting, in sweep order."""
    size = max(1, int(group_size))
    return [Group(i, s, tuple(seeds[k:k + size])) for i, s in enumerate(settings) for k in range(0, len(seeds), size)]


def auto_group_size(settings: int, seeds: int, workers: int) -> int:
    """Seeds per group: about GROUPS_PER_WORKER groups per worker over the whole sweep."""
    per_setting = max(1, math.ceil(workers * GROUPS_PER_WORKER / max(1, settings)))
    return max(1, math.ceil(seeds / per_setting))


def sort_rows(groups: Sequence[Group], results: Sequence[list[dict[str, Any]]]) -> list[dict[str, Any]]:
    """The rows of every group (``results[k]`` are ``groups[k]``'s), sorted by (setting index, seed)."""
    keyed = [((g.index, int(row[SEED])), row) for g, rows in zip(groups, results, strict=True) for row in rows]
    keyed.sort(key=lambda pair: pair[0])
    return [row for _, row in keyed]


def run_sweep(game: GameRef, settings: Sequence[Mapping[str, Any]], seeds: Sequence[int], frames: int,
              policy: str = "autopilot", *, workers: int | None = None, ray: str | None = None,
              group_size: int | None = None, on_runs: Callable[[int], None] | None = None,
              digest: bool = True) -> list[dict[str, Any]]:
    """Every run of the sweep, one row each, sorted by (setting, seed).

    ``workers`` processes (default: every core; 1 runs in this process),
    or with ``ray`` Ray tasks: :data:`LOCAL_RAY` starts a local cluster of
    ``workers`` CPUs (and stops it at the end), an address joins that
    cluster; a Ray already initialised in this process is used as it is.
    ``on_runs(n)`` is called as each group's ``n`` runs finish.
    ``digest=False``: rows without ``state_digest``, each group of a
    batch-ready game stepped as one batch of worlds where the policy allows
    (:func:`popecs.sweep.runs.run_group`).
    """
    workers = default_workers() if workers is None else max(1, int(workers))
    done = on_runs or (lambda n: None)
    if ray is not None:
        return _on_ray(game, settings, seeds, frames, policy, ray, workers, group_size, done, digest)
    groups = make_groups(settings, seeds, group_size or auto_group_size(len(settings), len(seeds), workers))
    if workers == 1:
        results = []
        for g in groups:  # bounded by the sweep's groups
            results.append(run_group(game, g.settings, g.seeds, frames, policy, digest))
            done(len(g.seeds))
    else:
        results = _on_pool(game, groups, frames, policy, workers, done, digest)
    return sort_rows(groups, results)


def _on_pool(game: GameRef, groups: list[Group], frames: int, policy: str, workers: int,
             done: Callable[[int], None], digest: bool = True) -> list[list[dict[str, Any]]]:
    """Each group's rows, run on a pool of ``workers`` spawned processes."""
    results: dict[int, list[dict[str, Any]]] = {}
    context = multiprocessing.get_context("spawn")  # no fork of a process that holds threads or a GL context
    with ProcessPoolExecutor(max_workers=min(workers, len(groups)) or 1, mp_context=context) as pool:
        pending: dict[Future[list[dict[str, Any]]], int] = {
            pool.submit(run_group, game, g.settings, g.seeds, frames, policy, digest): k for k, g in enumerate(groups)}
        while pending:
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in finished:
                k = pending.pop(future)
                results[k] = future.result()
                done(len(groups[k].seeds))
    return [results[k] for k in range(len(groups))]


def _on_ray(game: GameRef, settings: Sequence[Mapping[str, Any]], seeds: Sequence[int], frames: int, policy: str,
            address: str, workers: int, group_size: int | None, done: Callable[[int], None],
            digest: bool = True) -> list[dict[str, Any]]:
    """The sweep's rows, each group a Ray task (on a local cluster started here, or the one at ``address``).

    Left to the sweep, the group size follows the cluster's CPUs.
    """
    try:
        import ray
    except ImportError:
        from popecs.sweep.errors import SweepError
        raise SweepError('--ray needs Ray: pip install "popecs[ray]"') from None
    started = False
    if not ray.is_initialized():
        try:
            if address == LOCAL_RAY:
                ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
            else:
                ray.init(address=address, log_to_driver=False)
        except (ConnectionError, RuntimeError, ValueError) as exc:
            from popecs.sweep.errors import SweepError
            where = "start a local Ray cluster" if address == LOCAL_RAY else f"join the Ray cluster at {address}"
            raise SweepError(f"--ray: cannot {where}: {exc}") from None
        started = True
    try:
        cpus = max(1, int(ray.cluster_resources().get("CPU", workers)))
        groups = make_groups(settings, seeds, group_size or auto_group_size(len(settings), len(seeds), cpus))
        task = ray.remote(run_group)
        refs = {task.remote(game, dict(g.settings), g.seeds, frames, policy, digest): k for k, g in enumerate(groups)}
        results: dict[int, list[dict[str, Any]]] = {}
        pending = list(refs)
        while pending:
            finished, pending = ray.wait(pending, num_returns=1)
            for ref in finished:
                k = refs[ref]
                results[k] = ray.get(ref)
                done(len(groups[k].seeds))
        return sort_rows(groups, [results[k] for k in range(len(groups))])
    finally:
        if started:
            ray.shutdown()
