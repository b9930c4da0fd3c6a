#!/usr/bin/env python3
"""One CSV row per run: its physical parameters, its measurements and its cost.

    python workflow/scripts/table.py --out results/inclined/critical_laptop.csv \
        --runs RUN_DIR/run.json ... --analyses RUN_DIR/analysis.json ...

Each row joins a run record (``run.json`` of workflow/scripts/run_deck.py: parameters, particles, steps,
wall time, cores) with its analysis (``analysis.json`` of ``pfsph analyze ...``), whose nested numbers
are flattened to ``a_b_c`` columns (lists and per-frame arrays are left out).  The table is rewritten
whole from the records each time, sorted by run name, so it is the same whatever order the runs
finished in.
"""

import argparse
import csv
import json
import os
from pathlib import Path

#: the first columns, in this order; the analysis' columns follow, then the cost
KEY = ["name", "campaign", "size", "R", "theta0", "s_sf", "alpha", "mu"]
#: and the wall of a run of sections 5-6 (prewetted, rough), where its record has them
WALL_KEY = ["entry", "wall", "params", "prewet", "hurst"]
COST = ["particles", "fluid_particles", "wall_particles", "steps", "steps_run", "resumed_from_step",
        "attempts", "wall_s", "lammps_wall_s", "cores", "core_hours", "particle_steps_per_core_s",
        "deck", "host", "slurm_job_id"]


def flatten(value, prefix=""):
    """Scalars of a nested dict as ``{"a_b": x}``; lists are kept only when short and of scalars."""
    out = {}
    if isinstance(value, dict):
        for k, v in value.items():
            out.update(flatten(v, f"{prefix}_{k}" if prefix else str(k)))
    elif isinstance(value, (list, tuple)):
        if len(value) <= 3 and all(isinstance(v, (int, float, str, bool)) or v is None for v in value):
            out[prefix] = " ".join(str(v) for v in value)
    else:
        out[prefix] = value
    return out


def row(run_json: Path, analysis_json: Path) -> dict:
    run = json.loads(run_json.read_text())
    analysis = flatten(json.loads(analysis_json.read_text()))
    key = Path(run_json).parent.name
    if run.get("entry"):  # runs of sections 5-6: <campaign>/<size>/<entry>/<key>
        key = f"{run['entry']}/{key}"
    r = {"name": f"{run.get('campaign')}/{key}"}
    r.update({k: run.get(k) for k in KEY[1:]})
    r.update({k: run.get(k) for k in WALL_KEY if k in run})
    r.update({k: v for k, v in analysis.items() if k not in r and k not in COST})
    if run.get("wall_s") and run.get("cores"):
        r["core_hours"] = round(run["wall_s"] * run["cores"] / 3600.0, 6)
        if run.get("particles") and run.get("steps_run"):
            r["particle_steps_per_core_s"] = round(run["particles"] * run["steps_run"] / (run["wall_s"] * run["cores"]))
    r.update({k: run.get(k) for k in COST if k in run})
    return r


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, type=Path)
    p.add_argument("--runs", nargs="+", type=Path, required=True)
    p.add_argument("--analyses", nargs="+", type=Path, required=True)
    args = p.parse_args(argv)
    if len(args.runs) != len(args.analyses):
        raise SystemExit("error: --runs and --analyses must pair up")
    rows = sorted((row(r, a) for r, a in zip(args.runs, args.analyses)), key=lambda r: r["name"])
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    keys = [k for k in keys if k not in COST] + [k for k in COST if k in keys]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_suffix(".tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=keys)
        writer.writeheader()
        for r in rows:
            writer.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in keys})
    os.replace(tmp, args.out)
    print(f"table: {len(rows)} rows, {len(keys)} columns -> {args.out}")


if __name__ == "__main__":
    main()
