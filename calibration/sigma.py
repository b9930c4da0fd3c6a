"""Surface tension of free drops (paper section 3.1, Fig. 2): sigma vs R, r_v, start, cohesion.

    .venv/bin/python calibration/sigma.py [--only NAME ...] [--list]

Runs ``inputs/surface_tension.lmp`` for each case of ``CASES`` (serial, one
core), measures the virial pressure of eq. 25 inside r_v = R - h and
r_v = R - 1.5 h over the second half of the run, sigma = R dP / 2, the radial
number-density profile n(r) of the last frames and whether the drop held
together, and appends one row per case to ``results/calibration/sigma.csv`` (and the
profile to ``results/calibration/sigma_profiles.csv``).  Cases already in the table
are skipped.
"""

from __future__ import annotations

import argparse
import csv
import shutil
import sys
from pathlib import Path

import numpy as np

from pfsph.campaign import CampaignPaths, ResultsTable, Timer, cores
from pfsph.params import NUMBER_DENSITY, VDW_SCALE

PATHS = CampaignPaths.beside(__file__)

TABLE = ResultsTable(PATHS.results / "sigma.csv")

EQ30 = {"equil": 1000, "mueq": 30.0}
EQLONG = {"equil": 4000, "mueq": 30.0}

# name: (R, cohesion, s_ff, start, steps[, mu (default 1)[, extra deck variables]]); dumps every 100 steps (first cases: steps/20)
CASES = {
    "R2.0-shared-lattice": (2.0, "shared", 0.05, "lattice", 3000),
    "R2.5-shared-lattice": (2.5, "shared", 0.05, "lattice", 3000),
    "R3.0-shared-lattice": (3.0, "shared", 0.05, "lattice", 3000),
    "R3.5-shared-lattice": (3.5, "shared", 0.05, "lattice", 3000),
    "R4.0-shared-lattice": (4.0, "shared", 0.05, "lattice", 3000),
    "R2.5-shared-random": (2.5, "shared", 0.05, "random", 3000),
    "R3.0-shared-random": (3.0, "shared", 0.05, "random", 3000),
    "R2.5-each-lattice": (2.5, "each", 0.05, "lattice", 3000),
    "R3.0-shared-lattice-s0.035": (3.0, "shared", 0.035, "lattice", 3000),
    "R3.0-shared-lattice-s0.04": (3.0, "shared", 0.04, "lattice", 3000),
    # mu = 1 leaves the breathing mode of the lattice start undamped for R >= 2.5 h: mu = 3, longer runs
    "R2.0-shared-lattice-mu3": (2.0, "shared", 0.05, "lattice", 4000, 3.0),
    "R2.5-shared-lattice-mu3": (2.5, "shared", 0.05, "lattice", 4000, 3.0),
    "R3.0-shared-lattice-mu3": (3.0, "shared", 0.05, "lattice", 4000, 3.0),
    "R3.5-shared-lattice-mu3": (3.5, "shared", 0.05, "lattice", 4000, 3.0),
    "R4.0-shared-lattice-mu3": (4.0, "shared", 0.05, "lattice", 4000, 3.0),
    "R2.5-each-lattice-mu3": (2.5, "each", 0.05, "lattice", 4000, 3.0),
    "R2.5-shared-random-mu3": (2.5, "shared", 0.05, "random", 4000, 3.0),
    "R2.5-shared-linear-mu3": (2.5, "shared", 0.05, "lattice", 4000, 3.0, {"eos": "linear"}),
    "R3.0-shared-random-mu3": (3.0, "shared", 0.05, "random", 4000, 3.0),
    # equilibrated at mu = 30 for 1000 steps (not measured), then 2000 measured steps at mu = 3:
    # the calibrated s_ff = 0.078 and the paper's 0.05, R = 2 ... 6 h
    "R2.0-shared-lattice-eq30-s0.078": (2.0, "shared", 0.078, "lattice", 2000, 3.0, EQ30),
    "R2.5-shared-lattice-eq30-s0.078": (2.5, "shared", 0.078, "lattice", 2000, 3.0, EQ30),
    "R3.0-shared-lattice-eq30-s0.078": (3.0, "shared", 0.078, "lattice", 2000, 3.0, EQ30),
    "R4.0-shared-lattice-eq30-s0.078": (4.0, "shared", 0.078, "lattice", 2000, 3.0, EQ30),
    "R5.0-shared-lattice-eq30-s0.078": (5.0, "shared", 0.078, "lattice", 2000, 3.0, EQ30),
    "R6.0-shared-lattice-eq30-s0.078": (6.0, "shared", 0.078, "lattice", 2000, 3.0, EQ30),
    # the large drops again with a four times longer equilibration (4000 steps at mu = 30)
    "R5.0-shared-lattice-eqlong-s0.078": (5.0, "shared", 0.078, "lattice", 2000, 3.0, EQLONG),
    "R6.0-shared-lattice-eqlong-s0.078": (6.0, "shared", 0.078, "lattice", 2000, 3.0, EQLONG),
    "R5.0-shared-lattice-eqlong-s0.05": (5.0, "shared", 0.05, "lattice", 2000, 3.0, EQLONG),
    "R6.0-shared-lattice-eqlong-s0.05": (6.0, "shared", 0.05, "lattice", 2000, 3.0, EQLONG),
    "R2.0-shared-lattice-eq30-s0.05": (2.0, "shared", 0.05, "lattice", 2000, 3.0, EQ30),
    "R2.5-shared-lattice-eq30-s0.05": (2.5, "shared", 0.05, "lattice", 2000, 3.0, EQ30),
    "R3.0-shared-lattice-eq30-s0.05": (3.0, "shared", 0.05, "lattice", 2000, 3.0, EQ30),
    "R4.0-shared-lattice-eq30-s0.05": (4.0, "shared", 0.05, "lattice", 2000, 3.0, EQ30),
    "R5.0-shared-lattice-eq30-s0.05": (5.0, "shared", 0.05, "lattice", 2000, 3.0, EQ30),
    "R6.0-shared-lattice-eq30-s0.05": (6.0, "shared", 0.05, "lattice", 2000, 3.0, EQ30),
}


def relaxed_drop(workdir: Path, radius: float, seed: int = 1) -> Path:
    """The paper's start: random periodic fluid relaxed with s = 0 and high mu, a sphere cut out."""
    from pfsph import scene
    from pfsph.run import run_deck

    workdir.mkdir(parents=True, exist_ok=True)
    if (workdir / "relaxed.data").is_file():  # resume: relaxation already done
        path, _ = scene.carve_droplet(workdir / "relaxed.data", radius).write(workdir / "drop.data")
        return path
    length = float(np.ceil(2 * radius + 1.0))
    box = scene.random_box(length, density=NUMBER_DENSITY, seed=seed)
    box.write(workdir / "random.data")
    deck = scene.relaxation_deck("random.data", "relaxed.data", viscosity=1.0, v_stop=2e-3, max_steps=3000)
    (workdir / "in.relax").write_text(deck)
    run_deck(workdir / "in.relax", workdir, log_name="log.relax")
    drop = scene.carve_droplet(workdir / "relaxed.data", radius)
    path, _ = drop.write(workdir / "drop.data")
    return path


def radial_profile(pos, center, rmax, dr=0.1):
    d = np.linalg.norm(pos - center, axis=1)
    edges = np.arange(0.0, rmax + dr, dr)
    counts, _ = np.histogram(d, bins=edges)
    vol = 4.0 / 3.0 * np.pi * (edges[1:] ** 3 - edges[:-1] ** 3)
    return 0.5 * (edges[1:] + edges[:-1]), counts / vol


def interior_density(rc, prof, radius: float, dr: float = 0.1) -> float:
    """Number density inside r < R - 1.5 h, the shells of the profile weighted by their volume."""
    rc, prof = np.asarray(rc), np.asarray(prof)
    m = rc < max(radius - 1.5, 0.6)
    vol = 4.0 / 3.0 * np.pi * ((rc[m] + dr / 2) ** 3 - (rc[m] - dr / 2) ** 3)
    return float((prof[m] * vol).sum() / vol.sum())


def analyze(dump: Path, radius: float) -> tuple[dict, np.ndarray, np.ndarray]:
    """Sigma of eq. 24 inside r_v = R - h and R - 1.5 h, drop integrity and n(r) over the second half of a run.

    Parameters
    ----------
    dump : pathlib.Path
        Dump of ``inputs/surface_tension.lmp`` with the stress columns.
    radius : float
        Drop radius set in the deck, h (range of the profile).

    Returns
    -------
    tuple
        The row (dict; radius in h, pressures in pressure units, sigma in force per length), the
        profile's shell centres (h) and its number density n(r) (1/h^3).
    """
    from pfsph.analysis.drop import FLUID_SELECTION, main_drop, select_atoms
    from pfsph.analysis.surface_tension import SurfaceTension
    from pfsph.dumpio import STRESS_COLUMNS, open_dump

    u = open_dump(dump, columns=STRESS_COLUMNS)
    nf = u.trajectory.n_frames
    start = nf // 2
    out = {"frames": nf - start}
    for label, h in (("", 1.0), ("_rv15", 1.5)):
        st = SurfaceTension(u, h=h).run(start=start)
        r = st.results
        out["radius" + label] = float(np.mean(r.radius))
        out["dP" + label] = float(np.mean(r.pressure))
        out["dP_std" + label] = float(np.std(r.pressure))
        out["sigma" + label] = float(np.mean(r.sigma))
        out["sigma_std" + label] = float(np.std(r.sigma))
        out["p_eos" + label] = float(np.nanmean(r.eos_pressure))
    # drop integrity and radial profile over the last half
    fluid = select_atoms(u, FLUID_SELECTION, "fluid")
    profiles, largest = [], []
    for ts in u.trajectory[start:]:
        drop = main_drop(fluid, ts.dimensions[:3])
        largest.append(np.mean(drop.mask))
        rc, n = radial_profile(drop.positions, drop.com, radius + 1.0)
        profiles.append(n)
    prof = np.mean(profiles, axis=0)
    shell = (rc > radius - 1.0) & (rc < radius + 0.5)
    out["largest_cluster_fraction"] = float(np.min(largest))
    out["n_interior"] = interior_density(rc, prof, radius)
    out["n_shell_peak"] = float(np.max(prof[shell])) if np.any(shell) else float("nan")
    out["r_shell_peak"] = float(rc[shell][np.argmax(prof[shell])]) if np.any(shell) else float("nan")
    return out, rc, prof


def run_case(name: str) -> None:
    from pfsph.run import run_deck

    radius, cohesion, s, start, steps, *rest = CASES[name]
    mu = rest[0] if rest else 1.0
    extra = rest[1] if len(rest) > 1 else {}
    work = PATHS.runs / TABLE.name / name
    data = "drop.data"
    if start == "random":
        data = str(relaxed_drop(work / "relax", radius).relative_to(work))
    every = 100
    variables = {"R": radius, "s": s, "cohesion": cohesion, "steps": steps, "every": every, "equil": 0,
                 "scale": VDW_SCALE, "dump": "drop.dump", "data": data, "start": "data" if start == "random" else "lattice", "mu": mu, **extra}
    row = {"name": name, "R_set": radius, "cohesion": cohesion, "s_ff": s, "start": start, "steps": steps, "mu": mu, "every": every,
           "eos": extra.get("eos", "vdw"), "equil": extra.get("equil", 0), "mueq": extra.get("mueq", ""),
           "cores": cores()}
    work.mkdir(parents=True, exist_ok=True)
    deck = work / "surface_tension.lmp"  # a snapshot of the deck as run
    shutil.copyfile(PATHS.inputs / "surface_tension.lmp", deck)
    with Timer() as t:
        try:
            run_deck(deck, work, variables=variables)
            status = "ok"
        except Exception as exc:  # a failed run is a result
            status = f"failed: {exc}"
    row["wall_s"] = t.seconds
    if status == "ok":
        try:
            res, rc, prof = analyze(work / "drop.dump", radius)
            row.update(res)
            if res["largest_cluster_fraction"] < 0.95:
                status = f"drop broke up (largest cluster {res['largest_cluster_fraction']:.2f} of the fluid)"
            with open(PATHS.results / "sigma_profiles.csv", "a", newline="", encoding="utf-8") as fh:
                w = csv.writer(fh)
                for r_, n_ in zip(rc, prof):
                    w.writerow([name, f"{r_:.3f}", f"{n_:.4f}"])
        except Exception as exc:
            status = f"analysis failed: {exc}"
    from pfsph.dumpio import open_dump

    try:
        row["particles"] = open_dump(work / "drop.dump").atoms.n_atoms
    except Exception:
        row["particles"] = ""
    row["status"] = status
    TABLE.append(row)
    print(name, {k: row[k] for k in row if k in ("sigma", "sigma_rv15", "dP", "wall_s", "status")}, flush=True)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--only", nargs="*", help="case names to run (default: all)")
    p.add_argument("--list", action="store_true")
    args = p.parse_args(argv)
    if args.list:
        for k, v in CASES.items():
            print(k, v, "done" if TABLE.done(k) else "")
        return 0
    for name in args.only or CASES:
        if TABLE.done(name):
            continue
        run_case(name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
