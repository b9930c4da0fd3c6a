"""Sequences for the speed-against-accuracy report (docs/convergence.md): sessile drops landing at one s_sf.

    .venv/bin/python calibration/convergence.py SIZE [--only NAME ...] [--list]
    pfsph campaign run convergence SIZE [--list]

Each run makes the scene with the toolkit's command line (``calibration/contact_angle.py``'s
``make_scene``: a lattice drop of radius R on a 1 h constant-density wall of (4R + 4) x (4R + 4) h),
runs ``inputs/sessile_drop.lmp`` with a one-stage s_sf list (the drop lands at that s_sf and is held
to the stationarity test), measures the stage with ``analyze_stage`` (cap fit, sections, leaks,
drift), classifies the run from its log with :func:`pfsph.stability.classify_run`, and appends one
row, with its cost, to ``results/convergence/theta0_<SIZE>.csv``.  Runs already in the table are not
run again.  g follows R (the deck's Bo = 1), so a sequence in R changes the resolution only.

Sizes (the grids of :data:`SIZES`):

* ``smoke``: R = 1.5 and 2 h, short stages: proves the driver in about a minute, not the physics;
  ``pfsph plot convergence`` ignores ``*_smoke.csv``;
* ``landing``: R = 2 ... 5 h at s_sf = 0.01, 0.035, 0.06 (the calibrated 110, 80, 60 deg), held to the
  calibration's 0.002 h test: the resolution sequences of theta0 with four or more runs;
* ``hold``: R = 2 h, chunks of 250 ... 2000 steps: the hold-length sequence.

``--list`` prints the runs with the work of each (fluid particle-steps at most) and its cost at the
campaign throughput of ``config/config.yaml``.  Run folders go to ``runs/convergence/<SIZE>/<name>/``
(not committed).
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))  # contact_angle.py beside this driver

from contact_angle import analyze_stage, make_scene  # noqa: E402

from pfsph.campaign import CampaignPaths, ResultsTable, Timer, cores  # noqa: E402
from pfsph.dumpio import data_atom_count  # noqa: E402
from pfsph.errors import UsageError  # noqa: E402
from pfsph.params import CALIBRATED, S_SF_FOR_PAPER_THETA  # noqa: E402
from pfsph.run import LammpsRunError  # noqa: E402
from pfsph.stability import classify_run  # noqa: E402
from pfsph.workflow import fluid_particles, load_config, wall_particles  # noqa: E402

ROOT = CampaignPaths.beside(__file__).root
PATHS = CampaignPaths(root=ROOT, name="convergence")  # results/convergence/; runs under runs/convergence/
#: the calibrated model (s_ff for sigma = 0.25, g for Bo = 1), constant 1 h wall, as docs/calibration.md §4.5
MODEL = {"wall": "constant", "s": CALIBRATED.s_ff, "sigma": CALIBRATED.sigma, "mu": 1.0}
#: the s_sf of the paper's 110, 80 and 60 degrees in the calibrated set
PAPER_ANGLES_S_SF = tuple(sorted(S_SF_FOR_PAPER_THETA.values()))
HELD = {"eq": 300, "ramp": 1500, "settle": 1500, "tol": 0.002, "every": 100}
SIZES = {
    "smoke": {"radii": (1.5, 2.0), "s_sf": (0.06,), "holds": ((500, 1),),
              "vars": {"eq": 100, "ramp": 1000, "settle": 1000, "tol": 0.002, "every": 100}},
    "landing": {"radii": (2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0), "s_sf": PAPER_ANGLES_S_SF, "holds": ((1000, 12),),
                "vars": HELD},
    "hold": {"radii": (2.0,), "s_sf": PAPER_ANGLES_S_SF, "holds": ((250, 12), (500, 12), (1000, 12), (2000, 12)),
             "vars": HELD},
}
WALL_THICKNESS = 1.0


def box(radius: float) -> float:
    """Wall edge of the calibration's scenes: 12, 14, 16, 18, 20 h for R = 2, 2.5, 3, 3.5, 4 h."""
    return 4.0 * radius + 4.0


def runs(size: str) -> list:
    """(name, R, s_sf, hold, maxchunks) of the grid of ``size``."""
    if size not in SIZES:
        raise UsageError(f"unknown size {size!r}: choose one of {', '.join(SIZES)}")
    grid = SIZES[size]
    return [(f"R{r:g}-ssf{s:g}-hold{h}x{c}", r, s, h, c)
            for s in grid["s_sf"] for r in grid["radii"] for h, c in grid["holds"]]


def most_steps(size: str, hold: int, chunks: int) -> int:
    v = SIZES[size]["vars"]
    return int(v["eq"] + v["ramp"] + v["settle"] + hold * chunks)


def run_one(size: str, name: str, radius: float, s_sf: float, hold: int, chunks: int, table: ResultsTable) -> dict:
    from pfsph.run import run_deck

    work = ROOT / "runs" / "convergence" / size / name
    data = make_scene(work, radius, box(radius), WALL_THICKNESS)
    variables = {**MODEL, **SIZES[size]["vars"], "data": data.name, "slist": f"{s_sf:g}", "hold": hold,
                 "maxchunks": chunks}
    deck = work / "sessile_drop.lmp"  # a snapshot: LAMMPS re-reads the deck at every jump
    shutil.copyfile(PATHS.inputs / "sessile_drop.lmp", deck)
    exit_code, output = 0, ""
    with Timer() as t:
        try:
            output = run_deck(deck, work, variables=variables).output
        except LammpsRunError as exc:
            exit_code, output = 1, str(exc)
    particles = data_atom_count(data)
    steps = None
    for line in output.splitlines():
        if line.startswith("STAGE END"):  # "STAGE END s_sf = 0.06: step 9300, z_cm = ..."
            steps = int(line.split("step ")[1].split(",")[0])
    log = work / "log.lammps"
    verdict = classify_run([log] if log.is_file() else [], exit_code=exit_code, texts=[] if log.is_file() else [output])
    row = {"name": name, "size": size, "R": radius, "s_sf": s_sf, "hold": hold, "maxchunks": chunks,
           "tol": variables["tol"], "box": box(radius), "wall_thickness": WALL_THICKNESS, "wall": MODEL["wall"],
           "s_ff": MODEL["s"], "sigma_for_g": MODEL["sigma"], "mu": MODEL["mu"], "particles": particles,
           "fluid_particles": particles - wall_particles((box(radius), box(radius)), WALL_THICKNESS),
           "steps": steps, "wall_s": t.seconds, "cores": cores(),
           **verdict.row()}
    dump = work / f"sessile.s{s_sf:g}.dump"
    if exit_code or not dump.is_file():
        row["status"] = f"failed: {verdict.reason}"
    else:
        try:
            row.update(analyze_stage(dump))
            row["status"] = "ok"
        except Exception as exc:  # a failed measurement is a result (e.g. the drop spread into a film)
            row["status"] = f"analysis failed: {type(exc).__name__}: {exc}"
    table.append(row)
    return row


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("size", choices=sorted(SIZES), help="the grid (smoke, landing, hold)")
    p.add_argument("--only", nargs="*", help="run names to run (default: all of the size)")
    p.add_argument("--list", action="store_true", help="list the runs and their cost at most, run nothing")
    args = p.parse_args(argv)
    table = ResultsTable(PATHS.results / f"theta0_{args.size}.csv")
    grid = runs(args.size)
    if args.list:
        rate = float(load_config(ROOT / "config" / "config.yaml")["throughput"]["fluid"])
        total = 0.0
        for name, r, s, h, c in grid:
            work = fluid_particles(r) * most_steps(args.size, h, c)
            total += work / rate
            print(f"{name:<28} {work:10.3g} fluid particle-steps at most, {work / rate / 60:6.1f} core-min"
                  f"{'  done' if table.done(name) else ''}")
        print(f"{len(grid)} runs, {total / 3600:.2f} core-hours at most at {rate / 1e3:.0f} k fluid particle-steps/s")
        return 0
    names = {g[0] for g in grid}
    unknown = sorted(set(args.only or ()) - names)
    if unknown:
        raise SystemExit(f"error: no run {', '.join(unknown)} in size {args.size}: "
                         f"choose from {', '.join(sorted(names))}")
    for name, r, s, h, c in grid:
        if (args.only and name not in args.only) or table.done(name):
            continue
        row = run_one(args.size, name, r, s, h, c, table)
        print(name, {k: row.get(k) for k in ("theta_cap", "drift_cap", "leak_max", "steps", "wall_s", "stability",
                                             "status")}, flush=True)
        if not math.isfinite(float(row.get("theta_cap", "nan") or "nan")):
            print(f"  {row['stability']}: {row['stability_reason']}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
