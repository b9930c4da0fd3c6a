"""What the campaign tests share: running Snakemake on the workflow, and reading what it records.

Imported by ``tests/campaigns/test_*.py`` (this folder is on ``sys.path`` while they run).
"""

from __future__ import annotations

import base64
import csv
import json
import re
import subprocess
import sys
from pathlib import Path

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
