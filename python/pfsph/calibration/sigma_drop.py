"""Surface tension of free drops (paper section 3.1, Fig. 2): sigma vs R, r_v, start and cohesion.

The campaign ``sigma-drop``:

    pfsph campaign sigma-drop smoke|laptop

Each case runs ``inputs/surface_tension.lmp`` (serial, one core), measures the virial pressure of eq. 25
inside r_v = R - h and r_v = R - 1.5 h over the second half of the run, sigma = R dP / 2, the radial
number-density profile n(r) of the last frames and whether the drop held together: one row per case to
the size's table (laptop: ``results/calibration/sigma.csv``), the profile to the extra table ``profiles``
(``sigma_profiles.csv``) and, for the equilibrated drops of R >= 4 h, the virial pressure in concentric
shells to the extra table ``shells`` (``sigma_pressure_shells.csv``): the Laplace test (eq. 25) assumes
that the whole sphere r < r_v is at one pressure; the shells show whether it is.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from pfsph.calibration import copy_deck, inputs_var, write_csv
from pfsph.campaign import ResultsTable, Timer, cores
from pfsph.params import CALIBRATED, NUMBER_DENSITY, VDW_SCALE

SIZES = ("smoke", "laptop")
DECKS = ("surface_tension.lmp",)
EXTRA = ("profiles", "shells")
#: the drops whose interior pressure is measured in shells: equilibrated, R >= this, h
SHELLS_FROM_R = 4.0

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
#: CI: a lattice drop and a random (relaxed) start of R = 2 h at the calibrated s_ff, briefly (the chain, not sigma)
SMOKE = {
    "R2.0-shared-lattice-eq30-s0.078-smoke": (2.0, "shared", CALIBRATED.s_ff, "lattice", 400, 3.0,
                                             {"equil": 200, "mueq": 30.0}),
    "R2.0-shared-random-s0.078-smoke": (2.0, "shared", CALIBRATED.s_ff, "random", 400, 3.0),
}


def cases(size: str) -> dict:
    """``{name: setup}``: R, cohesion, s_ff, start, steps, mu and the deck's other variables."""
    out = {}
    for name, (radius, cohesion, s, start, steps, *rest) in (SMOKE if size == "smoke" else CASES).items():
        out[name] = {"R": radius, "cohesion": cohesion, "s_ff": s, "start": start, "steps": steps,
                     "mu": rest[0] if rest else 1.0, **(rest[1] if len(rest) > 1 else {})}
    return out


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


def shell_pressures(dump: Path, edges) -> list[tuple[float, float, float, int]]:
    """Virial pressure in shells about the main drop's centre of mass, over the second half of the frames.

    Parameters
    ----------
    dump : pathlib.Path
        Dump of ``inputs/surface_tension.lmp`` with the stress columns.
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


def run_case(size: str, name: str, work: Path, table: ResultsTable) -> None:
    """Run the case in ``work``: its row, its profile (``profiles.csv``) and its shells (``shells.csv``)."""
    from pfsph.run import run_deck

    c = cases(size)[name]
    radius, cohesion, s, start, steps, mu = (c[k] for k in ("R", "cohesion", "s_ff", "start", "steps", "mu"))
    extra = {k: v for k, v in c.items() if k not in ("R", "cohesion", "s_ff", "start", "steps", "mu")}
    t0 = time.perf_counter()  # the cost counts the relaxation of a random start
    data = "drop.data"
    if start == "random":
        data = str(relaxed_drop(work / "relax", radius).relative_to(work))
    every = 100
    variables = {"R": radius, "s": s, "cohesion": cohesion, "steps": steps, "every": every, "equil": 0,
                 "scale": VDW_SCALE, "dump": "drop.dump", "data": data, "start": "data" if start == "random" else "lattice",
                 "mu": mu, **extra, **inputs_var("surface_tension.lmp")}
    row = {"name": name, "R_set": radius, "cohesion": cohesion, "s_ff": s, "start": start, "steps": steps, "mu": mu,
           "every": every, "eos": extra.get("eos", "vdw"), "equil": extra.get("equil", 0), "mueq": extra.get("mueq", ""),
           "cores": cores()}
    deck = copy_deck("surface_tension.lmp", work)
    with Timer() as t:
        try:
            run_deck(deck, work, variables=variables)
            status = "ok"
        except Exception as exc:  # a failed run is a result
            status = f"failed: {exc}"
    row["wall_s"] = t.seconds + (t.t0 - t0)
    if status == "ok":
        try:
            res, rc, prof = analyze(work / "drop.dump", radius)
            row.update(res)
            if res["largest_cluster_fraction"] < 0.95:
                status = f"drop broke up (largest cluster {res['largest_cluster_fraction']:.2f} of the fluid)"
            write_csv(work / "profiles.csv", [{"name": name, "r": f"{r_:.3f}", "n": f"{n_:.4f}"}
                                              for r_, n_ in zip(rc, prof)])
        except Exception as exc:
            status = f"analysis failed: {exc}"
    if status == "ok" and radius >= SHELLS_FROM_R and float(extra.get("equil", 0)) > 0:
        r_drop = float(row["radius"])
        edges = [e for e in (0.0, 1.5, 2.5, 3.5) if e < r_drop - 1.6] + [r_drop - 1.5]  # literal: shells, h
        write_csv(work / "shells.csv", [{"name": name, "s_ff": s, "R": f"{r_drop:.3f}", "r_lo": f"{lo:.2f}",
                                         "r_hi": f"{hi:.2f}", "particles": n, "pressure": f"{p:.5f}"}
                                        for lo, hi, p, n in shell_pressures(work / "drop.dump", edges)])
    from pfsph.dumpio import open_dump

    try:
        row["particles"] = open_dump(work / "drop.dump").atoms.n_atoms
    except Exception:
        row["particles"] = ""
    row["status"] = status
    table.append(row)
    print(name, {k: row[k] for k in row if k in ("sigma", "sigma_rv15", "dP", "wall_s", "status")}, flush=True)
