"""Surface tension of a planar slab from the pressure tensor (no curvature, no r_v): the campaign ``sigma-slab``.

    pfsph campaign sigma-slab smoke|laptop

Each case runs ``inputs/surface_tension_slab.lmp`` (serial, one core) and averages
sigma = (Lz/2)[P_zz - (P_xx + P_yy)/2] over the second half of the thermo output: one row per case, with
its cost (``wall_s``), to the size's table of config/config.yaml (laptop: ``results/calibration/sigma_slab.csv``).
A case is named by its cohesion normalisation, s_ff and what differs from the deck's setup.
"""

from __future__ import annotations

import numpy as np

from pfsph.calibration import copy_deck
from pfsph.campaign import Timer, cores
from pfsph.params import CALIBRATED, VDW_SCALE

SIZES = ("smoke", "laptop")
DECKS = ("surface_tension_slab.lmp",)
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
#: CI: a small slab of the calibrated s_ff, briefly, and one other start (proves the chain, not sigma)
SMOKE = {
    "slab-shared-s0.078-cells5-steps400": ("shared", CALIBRATED.s_ff, 400, {"cells": 5, "vacuum": 4}),
    "slab-shared-s0.078-cells5-steps400-seed1": ("shared", CALIBRATED.s_ff, 400, {"cells": 5, "vacuum": 4, "seed": 1}),
}


def cases(size: str) -> dict:
    """``{name: setup}``: cohesion, s_ff, steps and the deck's setup with its defaults filled in."""
    out = {}
    for name, (cohesion, s, steps, *changes) in (SMOKE if size == "smoke" else CASES).items():
        out[name] = {"cohesion": cohesion, "s_ff": s, "steps": steps, **SETUP, **(changes[0] if changes else {})}
    return out


def run_case(size: str, name: str, work, table) -> None:
    from pfsph.lammps_log import read_thermo
    from pfsph.run import run_deck

    c = cases(size)[name]
    setup = {k: c[k] for k in SETUP}
    deck = copy_deck("surface_tension_slab.lmp", work)
    row = {"name": name, "cohesion": c["cohesion"], "s_ff": c["s_ff"], "steps": c["steps"], "cores": cores()}
    with Timer() as t:
        try:
            run_deck(deck, work, variables={"s": c["s_ff"], "cohesion": c["cohesion"], "steps": c["steps"],
                                            "scale": VDW_SCALE, **setup})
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
    table.append(row)
    print(name, {k: row.get(k) for k in ("sigma", "sigma_std", "wall_s", "status")}, flush=True)
