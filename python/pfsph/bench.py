"""Throughput benchmark: pfsph against LAMMPS's own SPH and many-body DPD styles.

All models run the same configuration (``inputs/bench_throughput.lmp``: an fcc
lattice at number density 39.2 per h^3, 16,384 particles by default, cutoff h = 1,
skin 0.1, periodic box, 300 steps, fixed time step) on 1 and 2 MPI ranks.

Machines are noisy (shared vCPUs), so one run per model means little.  The runs
are **interleaved and repeated**: each round runs every (model, ranks) once, in
an order that rotates from round to round, and ``--repeats`` rounds (default 3)
are made.  The table reports, per model and rank count, the best (minimum) and
the median loop time as particle-steps per second, and the ratios are taken
**within each round** (runs measured side by side) and then summarised by their
median and range over the rounds: pfsph against each model at equal ranks, and
each model's speed-up from the first to the last rank count.  The machine (CPU,
vector flags, cores) and the LAMMPS build are printed with the table.

    pfsph bench [--cells 16] [--steps 300] [--ranks 1 2] [--repeats 3] [--json out.json]

(or ``python -m pfsph.bench``).  Nothing is asserted: this is a measurement.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import statistics
import sys
import tempfile
from pathlib import Path

from .errors import LogError
from .params import NUMBER_DENSITY, include_path
from .run import find_deck, run_deck

FCC_ATOMS_PER_CELL = 4
DECK = "bench_throughput.lmp"

#: model name (as printed) -> the deck's ``model`` variable
MODELS = {
    "pfsph": "pfsph",
    "sph/taitwater/morris": "sph_taitwater",
    "mdpd": "mdpd",
}

LOOP_RE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
VERSION_RE = re.compile(r"^LAMMPS \((.+?)\)", re.M)
#: vector instruction sets worth naming in a throughput report
VECTOR_FLAGS = ("sse4_2", "avx", "avx2", "fma", "avx512f", "avx512dq", "avx512vl")


def run_model(model: str, cells: int, steps: int, ranks: int, workdir: Path) -> dict:
    """Run one model and return its loop time and particle-steps per second."""
    run = run_deck(find_deck(DECK), workdir, nprocs=ranks, log_name="none", timeout=1800,
                   variables={"model": MODELS[model], "cells": cells, "steps": steps,
                              "params": include_path("paper")})
    match = LOOP_RE.search(run.output)
    if match is None:
        raise LogError(f"benchmark run of {model} on {ranks} ranks printed no 'Loop time' line")
    seconds, _, nsteps, natoms = (float(g) for g in match.groups())
    version = VERSION_RE.search(run.output)
    return {
        "lammps": version.group(1) if version else None,
        "model": model,
        "ranks": ranks,
        "atoms": int(natoms),
        "steps": int(nsteps),
        "seconds": seconds,
        "particle_steps_per_s": natoms * nsteps / seconds,
    }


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


def summarise(runs: list[dict], models: list[str], ranks: list[int]) -> dict:
    """Best and median throughput per (model, ranks); ratios within rounds, summarised over rounds."""
    table = {}
    for model in models:
        for r in ranks:
            mine = [x for x in runs if x["model"] == model and x["ranks"] == r]
            rates = sorted(x["particle_steps_per_s"] for x in mine)
            table[(model, r)] = {"best": rates[-1], "median": statistics.median(rates), "n": len(rates)}
    by_round = {}
    for x in runs:
        by_round.setdefault(x["round"], {})[(x["model"], x["ranks"])] = x["particle_steps_per_s"]

    def ratio_stats(num, den):
        vals = sorted(rd[num] / rd[den] for rd in by_round.values() if num in rd and den in rd)
        return {"median": statistics.median(vals), "min": vals[0], "max": vals[-1]} if vals else None

    ratios = {}
    if "pfsph" in models:
        for model in models:
            for r in ranks:
                ratios[("pfsph", model, r)] = ratio_stats(("pfsph", r), (model, r))
    speedup = {model: ratio_stats((model, ranks[-1]), (model, ranks[0])) for model in models} \
        if len(ranks) > 1 else {}
    return {"table": table, "ratios": ratios, "speedup": speedup}


def main(argv: list[str] | None = None, prog: str = "python -m pfsph.bench") -> int:
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0])
    parser.add_argument("--cells", type=int, default=16, help="fcc cells per side (16 -> 16,384 particles)")
    parser.add_argument("--steps", type=int, default=300, help="time steps per run")
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2], help="MPI rank counts")
    parser.add_argument("--repeats", type=int, default=3, help="rounds of interleaved runs (at least 1; 3)")
    parser.add_argument("--models", nargs="+", default=list(MODELS), choices=list(MODELS))
    parser.add_argument("--json", type=Path, help="also write every run and the summary here")
    args = parser.parse_args(argv)
    if args.cells < 3 or args.steps < 1 or min(args.ranks) < 1 or args.repeats < 1:
        parser.error("need --cells >= 3, --steps >= 1, ranks >= 1 and --repeats >= 1")

    natoms = FCC_ATOMS_PER_CELL * args.cells**3
    host = machine()
    print(f"pfsph benchmark: {natoms} particles (fcc, n = {NUMBER_DENSITY}/h^3), cutoff 1 h, skin 0.1 h, "
          f"{args.steps} steps; {args.repeats} interleaved rounds of {len(args.models)} models x ranks {args.ranks}")
    print(f"machine: {host['cpu']}, {host['cores']} cores, flags {' '.join(host['flags']) or '-'}")
    keys = [(m, r) for r in args.ranks for m in args.models]
    runs, version = [], None
    with tempfile.TemporaryDirectory(prefix="pfsph-bench-") as tmp:
        for rnd in range(args.repeats):
            for model, ranks in rounds_order(keys, rnd):
                res = run_model(model, args.cells, args.steps, ranks, Path(tmp))
                version = version or res.pop("lammps", None)
                res.pop("lammps", None)
                res["round"] = rnd
                runs.append(res)
                print(f"  round {rnd + 1}: {model:22s} {ranks} rank(s): {res['seconds']:8.2f} s  "
                      f"{res['particle_steps_per_s'] / 1e3:8.1f} k particle-steps/s", flush=True)
    summary = summarise(runs, args.models, args.ranks)
    print(f"\nLAMMPS {version or '?'} (PyPI wheel, MPICH); pfsph plugin built for this CPU (-DPFSPH_NATIVE=ON)")
    print("\n| model | ranks | k particle-steps/s, best | median | pfsph / model, median of rounds (range) |")
    print("|---|---|---|---|---|")
    for (model, r), row in summary["table"].items():
        ratio = summary["ratios"].get(("pfsph", model, r))
        rtxt = f"{ratio['median']:.2f} ({ratio['min']:.2f}-{ratio['max']:.2f})" if ratio else "-"
        print(f"| {model} | {r} | {row['best'] / 1e3:.1f} | {row['median'] / 1e3:.1f} | {rtxt} |")
    if summary["speedup"]:
        print(f"\nspeed-up from {args.ranks[0]} to {args.ranks[-1]} ranks, median of rounds (range):")
        for model, sp in summary["speedup"].items():
            print(f"  {model:22s} {sp['median']:.2f} ({sp['min']:.2f}-{sp['max']:.2f})")
    if args.json:
        doc = {"machine": host, "lammps": version, "cells": args.cells, "steps": args.steps, "runs": runs,
               "summary": {"table": [{"model": m, "ranks": r, **v} for (m, r), v in summary["table"].items()],
                           "ratios": [{"models": [a, b], "ranks": r, **(v or {})}
                                      for (a, b, r), v in summary["ratios"].items()],
                           "speedup": summary["speedup"]}}
        args.json.write_text(json.dumps(doc, indent=2))
    return 0


if __name__ == "__main__":
    from .cli import report_errors

    sys.exit(report_errors(main))
