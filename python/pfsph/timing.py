"""What a benchmark needs besides its runs: the machine it ran on, and the order of interleaved rounds.

The vCPUs of a laptop or a cloud machine are shared and noisy, so the benchmarks (:mod:`pfsph.bench`,
:mod:`pfsph.bench_wall`) run every variant once per round, in an order rotated from round to round
(:func:`rounds_order`), and report ratios within rounds; the report names the CPU (:func:`machine`),
because the ratios differ between machines (Intel Xeon, AMD EPYC); every run is a CSV row (:func:`write_rows`).
"""

from __future__ import annotations

import csv
import os
import platform
import re
from pathlib import Path

#: vector instruction sets worth naming in a throughput report
VECTOR_FLAGS = ("sse4_2", "avx", "avx2", "fma", "avx512f", "avx512dq", "avx512vl")


def machine() -> dict:
    """CPU model, vector flags, cores and Python/OS of this machine, for the report."""
    info = {"cpu": platform.processor() or platform.machine(), "flags": [], "cores": os.cpu_count(),
            "platform": platform.platform()}
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return info
    name = re.search(r"^model name\s*:\s*(.+)$", text, re.M)
    flags = re.search(r"^flags\s*:\s*(.+)$", text, re.M)
    if name:
        info["cpu"] = name.group(1).strip()
    if flags:
        have = set(flags.group(1).split())
        info["flags"] = [f for f in VECTOR_FLAGS if f in have]
    return info


def rounds_order(keys: list, round_index: int) -> list:
    """The runs of one round, rotated by the round number so that no model always runs first."""
    k = round_index % len(keys)
    return keys[k:] + keys[:k]


def write_rows(path: Path, rows: list[dict], fields: list[str]) -> None:
    """Every run of a benchmark as a CSV row of ``fields`` (a missing value is left empty)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    print(f"CSV: {path}")
