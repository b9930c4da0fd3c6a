"""Results tables of campaigns: one CSV row per finished run, with its cost.

A case of a calibration campaign (:mod:`pfsph.calibration`, run by Snakemake) appends its row(s) to a
:class:`ResultsTable` in its run folder; the campaign's table is then written whole from the cases'
records.  Every row carries the cost of its run (``wall_s``, ``cores``, and whatever counts the case
adds).  The scripts of ``calibration/`` (figures and numbers from the tables) find the checkout's
folders with :class:`CampaignPaths`.

Examples
--------
::

    from pfsph.campaign import ResultsTable, Timer

    table = ResultsTable(work / "rows.csv")           # in a case's run_case(size, name, work, table)
    with Timer() as t:
        ...                                           # run and measure
    table.append({"name": "slab-s0.078", "wall_s": t.seconds, "cores": 1, ...})

``pfsph campaign status`` sums the tables up (:func:`summary`).
"""

from __future__ import annotations

import csv
import fcntl
import os
import resource
import time
from dataclasses import dataclass
from pathlib import Path

from .errors import ParameterError


@dataclass(frozen=True)
class CampaignPaths:
    """Where a campaign's inputs, results tables, figures and run folders live.

    Attributes
    ----------
    root : Path
        The checkout (the folder holding ``inputs/`` and ``results/``).
    name : str
        Campaign name: the driver's folder (``calibration``).
    """

    root: Path
    name: str

    @classmethod
    def beside(cls, driver: str | Path) -> "CampaignPaths":
        """Paths of the campaign whose driver file is ``driver`` (``calibration/<driver>.py``)."""
        folder = Path(driver).resolve().parent
        root = folder.parent
        if not (root / "inputs").is_dir():
            raise ParameterError(f"{driver} is not inside a pfsph checkout (no inputs/ beside {folder})")
        return cls(root=root, name=folder.name)

    @property
    def inputs(self) -> Path:
        return self.root / "inputs"

    @property
    def results(self) -> Path:
        """``results/<campaign>/``: the committed CSV tables."""
        return self.root / "results" / self.name

    @property
    def figures(self) -> Path:
        """``results/<campaign>/figures/``: figures drawn from the tables (docs link to them)."""
        return self.results / "figures"

    @property
    def runs(self) -> Path:
        """``<campaign>/runs/``: run folders (dumps, logs), not committed."""
        return self.root / self.name / "runs"


class ResultsTable:
    """A CSV table of finished runs, keyed by the ``name`` column, safe to append to from parallel drivers.

    Parameters
    ----------
    path : str or Path
        The CSV file; created with its folder on the first :meth:`append`.
    """

    def __init__(self, path: str | Path):
        self.path = Path(path)

    @property
    def name(self) -> str:
        return self.path.stem

    def rows(self) -> list[dict]:
        """All rows, as dicts of strings (empty if the table does not exist yet)."""
        if not self.path.is_file():
            return []
        with open(self.path, newline="", encoding="utf-8") as fh:
            return list(csv.DictReader(fh))

    def done(self, name: str) -> bool:
        """Whether a run called ``name`` has a row."""
        return any(row.get("name") == name for row in self.rows())

    def append(self, row: dict, replace: bool = False) -> None:
        """Append ``row``, widening the header if it has new keys; with ``replace``, in place of the rows
        of the same name (a run made again).

        An exclusive lock on ``.<table>.lock`` beside the table keeps drivers running side by side from
        losing each other's rows; the table is replaced atomically.
        """
        if "name" not in row:
            raise ParameterError(f"a results row needs a 'name', got keys {sorted(row)}")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.path.parent / f".{self.path.stem}.lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            rows = self.rows()
            keys = list(rows[0].keys()) if rows else []
            new = {k: _fmt(v) for k, v in row.items()}
            at = next((k for k, r in enumerate(rows) if r.get("name") == row["name"]), None) if replace else None
            if at is not None:  # in place of the first row of that name, the others dropped
                rows = [r for k, r in enumerate(rows) if k == at or r.get("name") != row["name"]]
                rows[at] = new
            else:
                rows.append(new)
            for k in row:
                if k not in keys:
                    keys.append(k)
            tmp = self.path.with_suffix(".tmp")
            with open(tmp, "w", newline="", encoding="utf-8") as fh:
                writer = csv.DictWriter(fh, fieldnames=keys)
                writer.writeheader()
                for r in rows:
                    writer.writerow({k: r.get(k, "") for k in keys})
            os.replace(tmp, self.path)


def _fmt(value):
    return f"{value:.6g}" if isinstance(value, float) else value


def summary(path: str | Path) -> dict:
    """Rows, status counts and cost of one results table.

    Returns
    -------
    dict
        ``table``, ``rows``, ``status`` (count per value of the ``status`` column, ``"-"`` where a table has
        none), ``wall_s`` (sum of the ``wall_s`` column, s; a table with one row per stage of a case counts
        its ``wall_s_case`` once per ``case``) and ``core_hours``
        (``wall_s * cores / 3600`` summed row by row; ``cores`` defaults to 1).
    """
    table = ResultsTable(path)
    rows = table.rows()
    status: dict[str, int] = {}
    wall = core_s = 0.0
    counted_cases = set()
    for row in rows:
        key = row.get("status") or "-"
        status[key] = status.get(key, 0) + 1
        if row.get("wall_s"):
            seconds = _number(row["wall_s"])
        elif row.get("case") not in counted_cases:  # one run per case, its cost on each of its stage rows
            counted_cases.add(row.get("case"))
            seconds = _number(row.get("wall_s_case"))
        else:
            seconds = 0.0
        wall += seconds
        core_s += seconds * (_number(row.get("cores")) or 1.0)
    return {"table": str(table.path), "rows": len(rows), "status": status, "wall_s": wall,
            "core_hours": core_s / 3600.0}


def _number(text) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        return 0.0


def children_cpu_seconds() -> float:
    """User + system CPU seconds of this process's finished children (LAMMPS runs): the difference over a
    run is its CPU cost."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def cores() -> int:
    """Cores one run of a campaign uses (the drivers run LAMMPS on one rank)."""
    return 1


class Timer:
    """Wall time of a ``with`` block, in ``.seconds``."""

    def __enter__(self):
        self.t0 = time.perf_counter()
        return self

    def __exit__(self, *exc):
        self.seconds = time.perf_counter() - self.t0
        return False
