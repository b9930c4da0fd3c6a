"""Surface tension of a planar slab from the pressure tensor (no curvature, no r_v).

    .venv/bin/python calibration/sigma_slab.py [--only NAME ...]

Runs ``inputs/surface_tension_slab.lmp`` (serial, one core) and averages
sigma = (Lz/2)[P_zz - (P_xx + P_yy)/2] over the second half of the thermo
output; one row per case to ``results/calibration/sigma_slab.csv`` (skipped if there).
"""

from __future__ import annotations

import argparse
import shutil
import sys

import numpy as np

from pfsph.campaign import CampaignPaths, ResultsTable, Timer, cores
from pfsph.params import VDW_SCALE

PATHS = CampaignPaths.beside(__file__)

TABLE = ResultsTable(PATHS.results / "sigma_slab.csv")
#: the deck's setup (inputs/surface_tension_slab.lmp defaults): slab width and thickness, vacuum (fcc cells),
#: seed of the start's velocity noise
SETUP = {"cells": 11, "vacuum": 8, "seed": 4928}
# name: (cohesion, s_ff, steps[, setup changes])
CASES = {
    "slab-shared-s0.05": ("shared", 0.05, 4000),
    "slab-each-s0.05": ("each", 0.05, 4000),
    "slab-shared-s0.035": ("shared", 0.035, 4000),
    "slab-shared-s0.095": ("shared", 0.095, 4000),
    "slab-shared-s0.07": ("shared", 0.07, 4000),
    "slab-shared-s0.078": ("shared", 0.078, 4000),
    # the method's uncertainty at the calibrated s_ff: how sigma moves with the setup (size, start,
    # equilibration, the vacuum between periodic images), one change at a time (docs/calibration.md 3.6)
    "slab-shared-s0.078-cells8": ("shared", 0.078, 4000, {"cells": 8}),
    "slab-shared-s0.078-cells14": ("shared", 0.078, 4000, {"cells": 14}),
    "slab-shared-s0.078-seed1": ("shared", 0.078, 4000, {"seed": 1}),
    "slab-shared-s0.078-seed2": ("shared", 0.078, 4000, {"seed": 2}),
    "slab-shared-s0.078-steps8000": ("shared", 0.078, 8000),
    "slab-shared-s0.078-steps16000": ("shared", 0.078, 16000),
    "slab-shared-s0.078-vacuum12": ("shared", 0.078, 4000, {"vacuum": 12}),
}


def case(name: str) -> tuple:
    """(cohesion, s_ff, steps, setup) of the case ``name``, the setup with the deck's defaults filled in."""
    cohesion, s, steps, *changes = CASES[name]
    return cohesion, s, steps, {**SETUP, **(changes[0] if changes else {})}


def run_case(name: str) -> None:
    from pfsph.lammps_log import read_thermo
    from pfsph.run import run_deck

    cohesion, s, steps, setup = case(name)
    work = PATHS.runs / TABLE.name / name
    work.mkdir(parents=True, exist_ok=True)
    deck = work / "surface_tension_slab.lmp"
    shutil.copyfile(PATHS.inputs / "surface_tension_slab.lmp", deck)
    row = {"name": name, "cohesion": cohesion, "s_ff": s, "steps": steps, "cores": cores()}
    with Timer() as t:
        try:
            run_deck(deck, work, variables={"s": s, "cohesion": cohesion, "steps": steps, "scale": VDW_SCALE,
                                            **setup})
            row["status"] = "ok"
        except Exception as exc:
            row["status"] = f"failed: {exc}"
    row["wall_s"] = t.seconds
    if row["status"] == "ok":
        th = read_thermo(work / "log.lammps")[-1]
        half = len(th["Step"]) // 2
        sig = th["v_sigma"][half:]
        row.update(particles=int(th["Atoms"][0]), sigma=float(np.mean(sig)), sigma_std=float(np.std(sig)),
                   sigma_sem=float(np.std(sig) / np.sqrt(max(len(sig) - 1, 1))),
                   pxx=float(np.mean(th["Pxx"][half:])), pyy=float(np.mean(th["Pyy"][half:])),
                   pzz=float(np.mean(th["Pzz"][half:])), lz=float(th["Lz"][0]), frames=int(len(sig)))
    row.update(setup)
    TABLE.append(row)
    print(name, {k: row.get(k) for k in ("sigma", "sigma_std", "wall_s", "status")}, flush=True)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--only", nargs="*")
    args = p.parse_args(argv)
    for name in args.only or CASES:
        if not TABLE.done(name):
            run_case(name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
