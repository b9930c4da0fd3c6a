"""What the thermal noise of fluctuating pfsph costs: per step and per unit of model time, side by side.

``inputs/bench_noise.lmp`` is a periodic bulk of the calibrated set (fcc at rho0, mu = 1, at rest at step 0,
2,048 particles by default), run with ``fix pfsph/dt`` for ``eq`` steps and then ``steps`` timed steps as

* ``off``: pair pfsph without noise (the bulk stays at rest, a solid: no neighbour list rebuilds);
* ``noise``: pair pfsph with ``temperature T seed S`` (docs/model.md §12);
* ``dpd``: pair hybrid/overlay pfsph + dpd/tstat at T (gamma 4.5), a thermostat that adds a viscosity
  of its own (not like for like, shown for comparison).

The cost of a run is its timed loop's CPU seconds (loop time times its % CPU use); its model time is how far
``time`` advanced (dt is chosen by fix pfsph/dt, so the noise's smaller dt counts).  The runs are
interleaved and repeated: each round runs every model once, in an order rotated from round to round, and
the ratios to ``off`` are taken within each round (median and range printed).  Every run is a CSV row.

    python -m pfsph.bench_noise [--T 3e-4] [--rounds 3] [--cells 8] [--steps 1000] [--csv FILE]

Nothing is asserted: this is a measurement.
"""

from __future__ import annotations

import argparse
import re
import statistics
import sys
import tempfile
from pathlib import Path

from .decks import find_deck
from .errors import ParameterError, report_errors
from .lammps_log import loop_summaries
from .run import run_deck
from .timing import machine, rounds_order, write_rows

MODELS = ("off", "noise", "dpd")
_BENCH = re.compile(r"^BENCH NOISE model (\S+) T (\S+) steps (\d+) model_time (\S+) temp (\S+)", re.M)


def run_model(model: str, T: float, cells: int, eq: int, steps: int, workdir: Path) -> dict:
    """One run of the deck: its timed loop's CPU seconds, steps and model time."""
    result = run_deck(find_deck("bench_noise.lmp"), workdir / model,
                      {"model": model, "T": T, "cells": cells, "eq": eq, "steps": steps},
                      log_name="log.lammps", timeout=3600)
    text = result.log.read_text(errors="replace")
    loop = loop_summaries(text)[-1]
    found = _BENCH.search(text)
    if found is None:
        raise ParameterError(f"the {model} run printed no BENCH NOISE line (see {result.log})")
    cpu_s = loop.seconds * (loop.cpu_pct / 100.0 if loop.cpu_pct == loop.cpu_pct else 1.0)
    model_time = float(found.group(4))
    return {"model": model, "T": T if model != "off" else 0.0, "atoms": loop.atoms, "steps": loop.steps,
            "loop_s": loop.seconds, "cpu_pct": loop.cpu_pct, "cpu_s": round(cpu_s, 4),
            "pair_s": loop.sections.get("pair"), "neigh_s": loop.sections.get("neigh"),
            "builds": loop.builds, "model_time": model_time, "temp": float(found.group(5)),
            "cpu_s_per_step": cpu_s / loop.steps, "cpu_s_per_model_time": cpu_s / model_time}


def benchmark(T=3e-4, rounds=3, cells=8, eq=500, steps=1000, models=MODELS, echo=print) -> list[dict]:
    """Rows of every run, rounds interleaved; each row has its round and its ratios to ``off`` of the round."""
    if "off" not in models:
        raise ParameterError(f"the models must include 'off' (the baseline), not {list(models)}")
    rows = []
    with tempfile.TemporaryDirectory(prefix="pfsph-bench-noise-") as tmp:
        for r in range(rounds):
            this_round = {}
            for model in rounds_order(list(models), r):
                row = run_model(model, T, cells, eq, steps, Path(tmp) / f"round{r}")
                row["round"] = r
                this_round[model] = row
                echo(f"round {r} {model:5s}: {row['cpu_s']:.2f} CPU s for {row['steps']} steps, "
                     f"model time {row['model_time']:.2f}, T {row['temp']:.3g}")
            base = this_round["off"]
            for row in this_round.values():
                row["ratio_per_step"] = row["cpu_s_per_step"] / base["cpu_s_per_step"]
                row["ratio_per_model_time"] = row["cpu_s_per_model_time"] / base["cpu_s_per_model_time"]
                rows.append(row)
    return rows


def report(rows, T) -> str:
    cpu = machine()
    lines = [f"fluctuating pfsph cost, T = {T}, {rows[0]['atoms']} particles, {rows[0]['steps']} steps per run, "
             f"{max(r['round'] for r in rows) + 1} interleaved rounds",
             f"CPU: {cpu['cpu']} ({', '.join(cpu['flags'])}), {cpu['cores']} cores",
             f"{'model':6s} {'CPU s/step':>11s} {'dt (mean)':>10s} {'per step / off':>22s} "
             f"{'per model time / off':>22s}"]
    for model in dict.fromkeys(r["model"] for r in rows):
        mine = [r for r in rows if r["model"] == model]
        per_step = [r["ratio_per_step"] for r in mine]
        per_time = [r["ratio_per_model_time"] for r in mine]
        lines.append(f"{model:6s} {statistics.median(r['cpu_s_per_step'] for r in mine):11.5f} "
                     f"{statistics.median(r['model_time'] / r['steps'] for r in mine):10.5f} "
                     f"{statistics.median(per_step):8.3f} ({min(per_step):.3f}-{max(per_step):.3f}) "
                     f"{statistics.median(per_time):8.3f} ({min(per_time):.3f}-{max(per_time):.3f})")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pfsph.bench_noise", description=__doc__.splitlines()[0])
    parser.add_argument("--T", type=float, default=3e-4, help="temperature of the noise (default 3e-4)")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--cells", type=int, default=8, help="fcc cells per edge (4 cells^3 particles)")
    parser.add_argument("--eq", type=int, default=500, help="steps before the timed run")
    parser.add_argument("--steps", type=int, default=1000, help="timed steps")
    parser.add_argument("--models", nargs="+", default=list(MODELS), choices=MODELS)
    parser.add_argument("--csv", type=Path, help="write every run as a CSV row")
    args = parser.parse_args(argv)
    if args.rounds < 1 or args.steps < 1 or args.cells < 2 or not args.T > 0:
        raise ParameterError(f"--rounds, --steps must be >= 1, --cells >= 2 and --T > 0 (got {args.rounds}, "
                             f"{args.steps}, {args.cells}, {args.T})")
    rows = benchmark(args.T, args.rounds, args.cells, args.eq, args.steps, args.models)
    print(report(rows, args.T))
    if args.csv:
        write_rows(args.csv, rows, list(rows[0]))
    return 0


if __name__ == "__main__":
    sys.exit(report_errors(main))
