"""Shared pieces of the calibration drivers: paths, resumable CSV tables, timing.

Every driver writes one CSV row per run into ``docs/results/<table>.csv``; a
row whose ``name`` is already in the table is not run again, so an interrupted
calibration resumes where it stopped.  Run folders (dumps, logs) go to
``calibration/runs/<table>/<name>/`` and are not committed.
"""

from __future__ import annotations

import csv
import fcntl
import os
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "docs" / "results"
FIGURES = REPO / "docs" / "figures"
RUNS = REPO / "calibration" / "runs"
INPUTS = REPO / "inputs"

#: vdW scale of docs/model.md: liquid zero-pressure root of kT=1.6, a=3, b=1/3 at rho = 39.2
SCALE = 16.9975
DENSITY = 39.2


def cores() -> int:
    """Cores the run may use (LAMMPS runs serial here: one rank)."""
    return 1


def load_table(table: str) -> list[dict]:
    path = RESULTS / f"{table}.csv"
    if not path.is_file():
        return []
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def done(table: str, name: str) -> bool:
    return any(row.get("name") == name for row in load_table(table))


def append_row(table: str, row: dict) -> None:
    """Append ``row`` to the table, widening the header if the row has new keys.

    Drivers may run side by side: an exclusive lock on ``docs/results/.<table>.lock`` keeps their read-modify-write
    of the table from losing rows.
    """
    RESULTS.mkdir(parents=True, exist_ok=True)
    with open(RESULTS / f".{table}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        _append_locked(table, row)


def _append_locked(table: str, row: dict) -> None:
    path = RESULTS / f"{table}.csv"
    rows = load_table(table)
    keys = list(rows[0].keys()) if rows else []
    for k in row:
        if k not in keys:
            keys.append(k)
    rows.append({k: _fmt(v) for k, v in row.items()})
    tmp = path.with_suffix(".tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    os.replace(tmp, path)


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    return v


class Timer:
    def __enter__(self):
        self.t0 = time.perf_counter()
        return self

    def __exit__(self, *exc):
        self.seconds = time.perf_counter() - self.t0
        return False
