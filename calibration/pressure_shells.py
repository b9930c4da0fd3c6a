"""Virial pressure of free drops in concentric shells: is the interior at one pressure?

    .venv/bin/python calibration/pressure_shells.py

Reads the dumps that ``calibration/sigma.py`` left in ``calibration/runs/sigma/`` (run that first) for
the equilibrated drops of R >= 4 h and writes, per drop and shell r in [lo, hi) around the centre of mass,
P = -sum(stress) / (3 V_shell) over the second half of the frames to
``results/calibration/sigma_pressure_shells.csv``.  The Laplace test (eq. 25) assumes that the whole sphere
r < r_v is at one pressure; the shells show whether it is.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from pfsph.campaign import CampaignPaths, ResultsTable

PATHS = CampaignPaths.beside(__file__)
SIGMA = ResultsTable(PATHS.results / "sigma.csv")

TABLE = "sigma_pressure_shells"


def shell_pressures(dump: Path, radius: float, edges) -> list[tuple[float, float, float, int]]:
    """Virial pressure in shells about the main drop's centre of mass, over the second half of the frames.

    Parameters
    ----------
    dump : pathlib.Path
        Dump of ``inputs/surface_tension.lmp`` with the stress columns.
    radius : float
        Drop radius, h (unused; the shells are ``edges``).
    edges : sequence of float
        Shell boundaries, h.

    Returns
    -------
    list of tuple
        ``(r_lo, r_hi, P, particles)`` per shell: h, h, pressure units, mean count per frame.
    """
    from pfsph.analysis.drop import FLUID_SELECTION, main_drop, select_atoms
    from pfsph.dumpio import STRESS_COLUMNS, open_dump

    u = open_dump(dump, columns=STRESS_COLUMNS)
    fluid = select_atoms(u, FLUID_SELECTION, "fluid")
    nf = u.trajectory.n_frames
    sums = np.zeros(len(edges) - 1)
    counts = np.zeros(len(edges) - 1)
    frames = 0
    for ts in u.trajectory[nf // 2:]:
        drop = main_drop(fluid, ts.dimensions[:3])
        r = np.linalg.norm(drop.positions - drop.com, axis=1)
        trace = sum(np.asarray(ts.data[c], dtype=float)[fluid.indices][drop.mask] for c in STRESS_COLUMNS)
        k = np.digitize(r, edges) - 1
        ok = (k >= 0) & (k < len(edges) - 1)
        sums += np.bincount(k[ok], weights=trace[ok], minlength=len(edges) - 1)
        counts += np.bincount(k[ok], minlength=len(edges) - 1)
        frames += 1
    vol = 4.0 / 3.0 * np.pi * (np.asarray(edges[1:]) ** 3 - np.asarray(edges[:-1]) ** 3)
    p = -sums / frames / (3.0 * vol)
    return [(edges[i], edges[i + 1], float(p[i]), int(round(counts[i] / frames))) for i in range(len(p))]


def main(argv=None) -> int:
    argparse.ArgumentParser(description=__doc__.split("\n\n")[0]).parse_args(argv)
    rows = [r for r in SIGMA.rows() if r.get("status") == "ok" and float(r["R_set"]) >= 4.0
            and float(r.get("equil") or 0) > 0]
    missing = [r["name"] for r in rows if not (PATHS.runs / SIGMA.name / r["name"] / "drop.dump").is_file()]
    if missing:  # the table is rewritten whole: without every dump it would lose the rows of the others
        print(f"error: no dump of {', '.join(missing)} in {PATHS.runs / SIGMA.name} (run calibration/sigma.py "
              f"first); {TABLE}.csv is left as it is", file=sys.stderr)
        return 2
    out = []
    for r in rows:
        dump = PATHS.runs / SIGMA.name / r["name"] / "drop.dump"
        radius = float(r["radius"])
        edges = [e for e in (0.0, 1.5, 2.5, 3.5) if e < radius - 1.6] + [radius - 1.5]  # literal: shells, h
        for lo, hi, p, n in shell_pressures(dump, radius, edges):
            out.append({"name": r["name"], "s_ff": r["s_ff"], "R": f"{radius:.3f}", "r_lo": f"{lo:.2f}",
                        "r_hi": f"{hi:.2f}", "particles": n, "pressure": f"{p:.5f}"})
            print(r["name"], f"{lo:.2f}-{hi:.2f}", f"{p:.4f}", n)
    import csv

    with open(PATHS.results / f"{TABLE}.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=["name", "s_ff", "R", "r_lo", "r_hi", "particles", "pressure"])
        w.writeheader()
        w.writerows(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
