"""A sweep's table as CSV: one row per run (its setting, its seed, its ``--json`` summary), no timings.

Columns: the setting's keys in ``--set`` order, ``seed``, then every
summary key in sorted order (as ``--json`` prints them). A text value is
written as it is, any other (numbers, booleans, lists, null) as JSON, so
:func:`read_csv` gives the rows back as they were.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any
from collections.abc import Sequence

from popecs.sweep.names import SEED


def columns(rows: Sequence[dict[str, Any]], setting_keys: Sequence[str]) -> list[str]:
    """The table's columns: ``setting_keys``, ``seed``, then the summary keys of any row, sorted."""
    fixed = [*setting_keys, SEED]
    summary = sorted({k for row in rows for k in row} - set(fixed))
    return [*fixed, *summary]


def cell(value: Any) -> str:
    """One value as CSV text: a str as it is, anything else as JSON."""
    return value if isinstance(value, str) else json.dumps(value)


def write_csv(rows: Sequence[dict[str, Any]], path: str | Path, setting_keys: Sequence[str]) -> Path:
    """Write ``rows`` to ``path`` (columns as :func:`columns` says; a missing value is an empty cell)."""
    path = Path(path)
    names = columns(rows, setting_keys)
    with path.open("w", newline="", encoding="utf-8") as f:
        out = csv.writer(f)
        out.writerow(names)
        for row in rows:  # bounded by the sweep's runs
            out.writerow([cell(row[k]) if k in row else "" for k in names])
    return path


def _value(text: str) -> Any:
    try:
        return json.loads(text)
    except ValueError:
        return text


def read_csv(path: str | Path) -> list[dict[str, Any]]:
    """The rows of a table :func:`write_csv` wrote (a JSON cell parsed back; an empty cell left out)."""
    with Path(path).open(newline="", encoding="utf-8") as f:
        return [{k: _value(v) for k, v in row.items() if v != ""} for row in csv.DictReader(f)]
