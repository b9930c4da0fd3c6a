"""Throughput benchmark: pfsph against LAMMPS's own SPH and many-body DPD styles.

All models run the same configuration in the same invocation (machines are
noisy, so only ratios measured together mean something): an fcc lattice at
number density 39.2 per h^3 (16,384 particles by default), cutoff h = 1,
skin 0.1, periodic box, 300 steps, fixed time step, on 1 and 2 MPI ranks.
The deck is ``inputs/bench_throughput.lmp`` (``-var model``, ``cells``, ``steps``).

    pfsph bench [--cells 16] [--steps 300] [--ranks 1 2] [--json out.json]

(or ``python -m pfsph.bench``).  Prints particle-steps per second of each model
and the ratio of pfsph to each baseline at equal ranks.  Nothing is asserted:
this is a measurement.
"""

from __future__ import annotations

import argparse
import json
import re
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


def run_model(model: str, cells: int, steps: int, ranks: int, workdir: Path) -> dict:
    """Run one model and return its loop time and particle-steps per second."""
    run = run_deck(find_deck(DECK), workdir, nprocs=ranks, log_name="none", timeout=1800,
                   variables={"model": MODELS[model], "cells": cells, "steps": steps,
                              "params": include_path("paper")})
    match = LOOP_RE.search(run.output)
    if match is None:
        raise LogError(f"benchmark run of {model} on {ranks} ranks printed no 'Loop time' line")
    seconds, _, nsteps, natoms = (float(g) for g in match.groups())
    return {
        "model": model,
        "ranks": ranks,
        "atoms": int(natoms),
        "steps": int(nsteps),
        "seconds": seconds,
        "particle_steps_per_s": natoms * nsteps / seconds,
    }


def main(argv: list[str] | None = None, prog: str = "python -m pfsph.bench") -> int:
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0])
    parser.add_argument("--cells", type=int, default=16, help="fcc cells per side (16 -> 16,384 particles)")
    parser.add_argument("--steps", type=int, default=300, help="time steps per run")
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2], help="MPI rank counts")
    parser.add_argument("--models", nargs="+", default=list(MODELS), choices=list(MODELS))
    parser.add_argument("--json", type=Path, help="also write the results here")
    args = parser.parse_args(argv)
    if args.cells < 3 or args.steps < 1 or min(args.ranks) < 1:
        parser.error("need --cells >= 3, --steps >= 1 and ranks >= 1")

    natoms = FCC_ATOMS_PER_CELL * args.cells**3
    print(f"pfsph benchmark: {natoms} particles (fcc, n = {NUMBER_DENSITY}/h^3), "
          f"cutoff 1 h, skin 0.1 h, {args.steps} steps")
    results = []
    with tempfile.TemporaryDirectory(prefix="pfsph-bench-") as tmp:
        for ranks in args.ranks:
            for model in args.models:
                res = run_model(model, args.cells, args.steps, ranks, Path(tmp))
                results.append(res)
                print(f"  {model:22s} {ranks} rank(s): {res['seconds']:8.2f} s  "
                      f"{res['particle_steps_per_s'] / 1e3:8.1f} k particle-steps/s", flush=True)

    print("\n| model | ranks | k particle-steps/s | pfsph / model |")
    print("|---|---|---|---|")
    for res in results:
        ref = next(r for r in results if r["ranks"] == res["ranks"] and r["model"] == "pfsph") \
            if "pfsph" in args.models else None
        ratio = f"{ref['particle_steps_per_s'] / res['particle_steps_per_s']:.2f}" if ref else "-"
        print(f"| {res['model']} | {res['ranks']} | {res['particle_steps_per_s'] / 1e3:.1f} | {ratio} |")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    from .cli import report_errors

    sys.exit(report_errors(main))
