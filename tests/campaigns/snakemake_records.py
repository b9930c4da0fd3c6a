"""What the campaign tests share: running Snakemake on the workflow, and reading what it records.

Imported by ``tests/campaigns/test_*.py`` (this folder is on ``sys.path`` while they run).
"""

from __future__ import annotations

import base64
import csv
import json
import math
import re
import subprocess
import sys
from pathlib import Path

from pfsph.lammps_log import without_source_location

ROOT = Path(__file__).resolve().parents[2]
SNAKEFILE = ROOT / "workflow" / "Snakefile"


def snakemake(workdir, *args, profile="local", size="smoke", timeout=600, **popen):
    """snakemake on the campaign workflow, runs and results in ``workdir``; ``args`` (targets, options) first,
    because snakemake's ``--config`` takes every word after it.  With ``stdout=`` a :class:`subprocess.Popen`."""
    cmd = [sys.executable, "-m", "snakemake", *args, "--snakefile", str(SNAKEFILE), "--directory", str(workdir),
           "--profile", str(ROOT / "profiles" / profile), "--config", f"size={size}"]
    if popen:
        return subprocess.Popen(cmd, stdout=popen.pop("stdout"), stderr=subprocess.STDOUT, text=True, **popen)
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, check=False)


def job_stats(output):
    """The 'Job stats' table of a Snakemake run: {rule: count}."""
    stats = {}
    for line in output.split("Job stats:", 1)[1].splitlines()[3:]:
        parts = line.split()
        if len(parts) != 2 or not parts[1].isdigit():
            break
        stats[parts[0]] = int(parts[1])
    return stats


def read_table(path):
    """A results table: {row name: row}."""
    with open(path, newline="", encoding="utf-8") as fh:
        return {row["name"]: row for row in csv.DictReader(fh)}


def metadata(workdir, output):
    """Snakemake's record of an output file (.snakemake/metadata), or None."""
    name = base64.urlsafe_b64encode(str(output).encode()).decode()
    path = Path(workdir) / ".snakemake" / "metadata" / name
    return json.loads(path.read_text()) if path.is_file() else None


def recorded(workdir, output):
    """Whether Snakemake recorded the job of ``output`` as finished: metadata written, no incomplete mark."""
    name = base64.urlsafe_b64encode(str(output).encode()).decode()
    return metadata(workdir, output) is not None and not (Path(workdir) / ".snakemake" / "incomplete" / name).exists()


def jobs_in_log(log_text):
    """Outputs of the jobs that one Snakemake invocation started, from its log (.snakemake/log/*.log)."""
    return {o.strip() for line in re.findall(r"^\s+output: (.+)$", log_text, flags=re.M) for o in line.split(",")}


#: columns that differ between two runs of the same campaign: the cost, where it ran, and how it got
#: there (a resumed run has two dumps and two logs, joined by the analysis)
COST_COLUMNS = {"wall_s", "lammps_wall_s", "core_hours", "particle_steps_per_core_s", "host", "slurm_job_id",
                "attempts", "resumed_from_step", "steps_run", "log", "dumps", "logs",
                # the calibration campaigns' cost: per run, or per case where a case has a row per stage
                "wall_s_case", "core_s", "core_s_case", "core_seconds", "loop_s", "s_per_step", "run_wall_s", "run_core_s"}


def provenance(key):
    return key in COST_COLUMNS or key.startswith("joined")


NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def same_tables(a, b, tolerance):
    """Two results tables with the same rows and the same values, cost columns aside; numbers to
    ``tolerance`` (relative, or absolute near 0)."""
    assert set(a) == set(b)
    for name in a:
        for key in (k for k in a[name] if not provenance(k)):
            # where LAMMPS raised an ERROR (the checkout's path, a line number) is not a result
            x, y = (without_source_location(t[name].get(key, "")) for t in (a, b))
            try:
                fx, fy = float(x), float(y)
            except ValueError:
                # text (a reason, a detail) may quote measured numbers: same words, numbers to the tolerance
                nx, ny = NUMBER.findall(x), NUMBER.findall(y)
                assert NUMBER.sub("#", x) == NUMBER.sub("#", y) and len(nx) == len(ny), (name, key, x, y)
                assert all(math.isclose(float(u), float(v), rel_tol=tolerance, abs_tol=tolerance)
                           for u, v in zip(nx, ny)), (name, key, x, y)
                continue
            if math.isnan(fx) and math.isnan(fy):
                continue
            assert math.isclose(fx, fy, rel_tol=tolerance, abs_tol=tolerance), (name, key, x, y)
